// An exclusive advisory lock on a file (flock), held for the object's lifetime and released
// by the kernel when the process dies, so a killed job never leaves a stale lock. Keeps two
// drivers off one run, and two processes off one design.
#pragma once

#include <filesystem>
#include <string>

namespace lemca::jobs {

class FileLock {
 public:
  // Takes the lock, waiting up to `wait_s` for a holder that is exiting, or throws
  // lemca::Error "<what> is busy: another lemca process holds <path>".
  FileLock(const std::filesystem::path& path, const std::string& what, double wait_s);
  ~FileLock();
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace lemca::jobs
