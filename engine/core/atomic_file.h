// Publishing files atomically: write to a temp file beside the target, fsync, rename.
// A reader never sees a half-written file under the final name.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

namespace lemca {

// Writes `contents` to `path` by temp + fsync + rename (creating parent folders). A failed
// write, fsync or rename (ENOSPC, EIO, ...) is an EnvironmentError naming `path`.
void WriteFileAtomic(const std::filesystem::path& path, std::string_view contents);

// Writes `bytes` to a new file at `tmp` and fsyncs it; every failure is an EnvironmentError
// naming `name` (the file being published) and errno. For PublishAtomic callbacks.
void WriteBytes(const std::filesystem::path& tmp, std::string_view bytes,
                const std::filesystem::path& name);

// Runs `write(tmp_path)` to produce the file at a temp path, then fsyncs and renames it onto
// `path`. On an exception the temp file is removed and `path` is left untouched; failing to
// create the folder or to rename is an EnvironmentError.
void PublishAtomic(const std::filesystem::path& path,
                   const std::function<void(const std::filesystem::path& tmp)>& write);

// Reads a whole file; throws lemca::Error naming the file when it cannot be read.
std::string ReadFile(const std::filesystem::path& path);

}  // namespace lemca
