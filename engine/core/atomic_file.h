// Publishing files atomically: write to a temp file beside the target, fsync, rename.
// A reader never sees a half-written file under the final name.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

namespace lemca {

// Writes `contents` to `path` by temp + fsync + rename (creating parent folders).
void WriteFileAtomic(const std::filesystem::path& path, std::string_view contents);

// Runs `write(tmp_path)` to produce the file at a temp path, then fsyncs and renames it onto
// `path`. On an exception the temp file is removed and `path` is left untouched.
void PublishAtomic(const std::filesystem::path& path,
                   const std::function<void(const std::filesystem::path& tmp)>& write);

// Reads a whole file; throws lemca::Error naming the file when it cannot be read.
std::string ReadFile(const std::filesystem::path& path);

}  // namespace lemca
