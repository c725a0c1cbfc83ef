// The filesystem behind an interface (ninja's DiskInterface): the scheduler, the fingerprint
// records and the text stages read and write through it, so scheduler tests run on an
// in-memory tree. Every write publishes atomically (temp, fsync, rename), so a reader never
// sees a half-written file under its final name.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace lemca::jobs {

namespace fs = std::filesystem;

class FileSystem {
 public:
  virtual ~FileSystem() = default;

  virtual bool Exists(const fs::path& path) const = 0;  // file or folder
  virtual bool IsFile(const fs::path& path) const = 0;
  // whole contents; throws lemca::Error naming the file when it cannot be read.
  virtual std::string Read(const fs::path& path) const = 0;
  // publishes `contents` at `path` atomically, creating parent folders.
  virtual void Write(const fs::path& path, std::string_view contents) = 0;
  // removes a file or a whole folder; a missing path is fine.
  virtual void Remove(const fs::path& path) = 0;
  virtual void MakeDirs(const fs::path& path) = 0;
  // moves a file or folder to `to` (same filesystem, replacing a file there); throws
  // lemca::EnvironmentError naming `to` when it cannot.
  virtual void Rename(const fs::path& from, const fs::path& to) = 0;
  // names of the entries of a folder, sorted; empty when it does not exist.
  virtual std::vector<std::string> List(const fs::path& dir) const = 0;
};

// The machine's filesystem (engine/core/atomic_file.h for writes).
class RealFileSystem : public FileSystem {
 public:
  bool Exists(const fs::path& path) const override;
  bool IsFile(const fs::path& path) const override;
  std::string Read(const fs::path& path) const override;
  void Write(const fs::path& path, std::string_view contents) override;
  void Remove(const fs::path& path) override;
  void MakeDirs(const fs::path& path) override;
  void Rename(const fs::path& from, const fs::path& to) override;
  std::vector<std::string> List(const fs::path& dir) const override;
};

// An in-memory tree for tests; counts writes per path so tests can assert what was redone.
class MemoryFileSystem : public FileSystem {
 public:
  bool Exists(const fs::path& path) const override;
  bool IsFile(const fs::path& path) const override;
  std::string Read(const fs::path& path) const override;
  void Write(const fs::path& path, std::string_view contents) override;
  void Remove(const fs::path& path) override;
  void MakeDirs(const fs::path& path) override;
  void Rename(const fs::path& from, const fs::path& to) override;
  std::vector<std::string> List(const fs::path& dir) const override;

  int writes(const fs::path& path) const;  // times `path` was written
  const std::map<std::string, std::string>& files() const { return files_; }

 private:
  static std::string Key(const fs::path& path);
  std::map<std::string, std::string> files_;  // normalised path -> contents
  std::set<std::string> dirs_;
  std::map<std::string, int> writes_;
  // the scheduler runs an in-process job on a worker thread beside its own reads
  mutable std::mutex mu_;
};

}  // namespace lemca::jobs
