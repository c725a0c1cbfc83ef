#include "jobs/scheduler/file_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "engine/core/check.h"

namespace lemca::jobs {

FileLock::FileLock(const std::filesystem::path& path, const std::string& what, double wait_s) {
  std::error_code ec;
  std::filesystem::create_directories(path.parent_path(), ec);
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw Error(path.string() + ": cannot open lock file: " + std::strerror(errno));
  // a killed holder's lock goes with its process; wait a little for one that is exiting.
  bool locked = false;
  for (int i = 0; !locked; ++i) {
    locked = ::flock(fd_, LOCK_EX | LOCK_NB) == 0;
    if (locked || i >= wait_s * 10) break;
    ::usleep(100000);
  }
  if (!locked) {
    ::close(fd_);
    fd_ = -1;
    throw Error(what + " is busy: another lemca process holds " + path.string());
  }
}

FileLock::~FileLock() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace lemca::jobs
