#include "engine/core/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

#include "engine/core/check.h"
#include "engine/core/environment_error.h"
#include "engine/core/temp_files.h"

namespace lemca {
namespace {

std::filesystem::path TempPathFor(const std::filesystem::path& path) {
  static thread_local std::mt19937_64 gen(std::random_device{}());
  return path.parent_path() /
         ("." + path.filename().string() + ".tmp." + std::to_string(::getpid()) + "." +
          std::to_string(gen() % 1000000000ULL));
}

void FsyncPath(const std::filesystem::path& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

void PublishAtomic(const std::filesystem::path& path,
                   const std::function<void(const std::filesystem::path& tmp)>& write) {
  const auto parent = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  std::error_code ec;
  std::filesystem::create_directories(parent, ec);
  if (ec) throw EnvironmentError(path.string(), ec.value(), "cannot create its folder");
  const auto tmp = TempPathFor(path);
  const TempFileGuard guard(tmp);  // removed if a stopping signal arrives while it exists
  try {
    write(tmp);
    FsyncPath(tmp, false);
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw EnvironmentError(path.string(), ec.value(), "cannot publish");
    FsyncPath(parent, true);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw;
  }
}

void WriteBytes(const std::filesystem::path& tmp, std::string_view bytes,
                const std::filesystem::path& name) {
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw EnvironmentError(name.string(), errno, "cannot create " + tmp.string());
  // write everything, retrying short writes; then fsync and close, each of which can fail.
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : ENOSPC;
      ::close(fd);
      throw EnvironmentError(name.string(), err, "cannot write");
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    throw EnvironmentError(name.string(), err, "cannot write (fsync)");
  }
  if (::close(fd) != 0) throw EnvironmentError(name.string(), errno, "cannot write (close)");
}

void WriteFileAtomic(const std::filesystem::path& path, std::string_view contents) {
  PublishAtomic(path, [&](const std::filesystem::path& tmp) { WriteBytes(tmp, contents, path); });
}

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": cannot open: " + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace lemca
