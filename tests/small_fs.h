// A tiny tmpfs mounted for one test, so a full disk (or a read-only medium) can be
// reproduced: a filesystem of a few hundred KiB that fills up when a test writes past it.
// Needs root (CI runs as root).
#pragma once

#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace lemca::testing {

class SmallFs {
 public:
  // mounts a tmpfs of `kib` KiB on a fresh folder; throws when the mount fails.
  SmallFs(const std::string& name, int kib) {
    static int counter = 0;
    path_ = std::filesystem::temp_directory_path() /
            ("lemca_smallfs_" + name + "_" + std::to_string(::getpid()) + "_" +
             std::to_string(counter++));
    std::filesystem::create_directories(path_);
    options_ = "size=" + std::to_string(kib) + "k";
    if (::mount("tmpfs", path_.c_str(), "tmpfs", 0, options_.c_str()) != 0) {
      throw std::runtime_error("cannot mount a tmpfs on " + path_.string() + ": " +
                               std::strerror(errno) + " (the full-disk tests need root)");
    }
  }
  ~SmallFs() {
    ::umount2(path_.c_str(), MNT_DETACH);
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  SmallFs(const SmallFs&) = delete;
  SmallFs& operator=(const SmallFs&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

  // remounts it read-only (a run on a read-only medium; root ignores file modes) or back.
  void SetReadOnly(bool read_only) const {
    const unsigned long flags = MS_REMOUNT | (read_only ? MS_RDONLY : 0);
    if (::mount("tmpfs", path_.c_str(), "tmpfs", flags, options_.c_str()) != 0) {
      throw std::runtime_error("cannot remount " + path_.string() + ": " + std::strerror(errno));
    }
  }

  // writes a file of `bytes` zeros, to leave (almost) no space.
  void Fill(const std::string& name, size_t bytes) const {
    std::ofstream out(path_ / name, std::ios::binary);
    const std::string block(4096, '\0');
    for (size_t done = 0; done < bytes && out; done += block.size()) out.write(block.data(), 4096);
  }

 private:
  std::filesystem::path path_;
  std::string options_;
};

}  // namespace lemca::testing
