// Temp files that must not outlive a stopped process. PublishAtomic registers each temp file
// while it is written; a process that installed RemoveTempFilesOnSignal (the lemca CLI does)
// and is stopped by SIGTERM, SIGINT or SIGHUP removes every registered temp file and then
// dies by the same signal, so its exit status still says it was stopped. SIGKILL cannot be
// caught: the scheduler removes a killed job's temp files before it reruns the job.
#pragma once

#include <filesystem>

namespace lemca {

// Registers `path` for removal on a stopping signal for the lifetime of the guard. At most
// kMaxTempFiles files at once (more are not registered, and only a rerun removes them).
class TempFileGuard {
 public:
  explicit TempFileGuard(const std::filesystem::path& path);
  ~TempFileGuard();
  TempFileGuard(const TempFileGuard&) = delete;
  TempFileGuard& operator=(const TempFileGuard&) = delete;

 private:
  int slot_ = -1;  // -1: not registered
};

inline constexpr int kMaxTempFiles = 256;

// Installs the SIGTERM, SIGINT and SIGHUP handlers (idempotent).
void RemoveTempFilesOnSignal();

// Number of temp files registered now (for tests).
int RegisteredTempFiles();

}  // namespace lemca
