#include "jobs/scheduler/file_system.h"

#include <algorithm>
#include <cerrno>
#include <optional>
#include <system_error>

#include "engine/core/atomic_file.h"
#include "engine/core/check.h"
#include "engine/core/environment_error.h"

namespace lemca::jobs {

bool RealFileSystem::Exists(const fs::path& path) const {
  std::error_code ec;
  return fs::exists(path, ec);
}

bool RealFileSystem::IsFile(const fs::path& path) const {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

std::string RealFileSystem::Read(const fs::path& path) const { return ReadFile(path); }

void RealFileSystem::Write(const fs::path& path, std::string_view contents) {
  WriteFileAtomic(path, contents);
}

void RealFileSystem::Remove(const fs::path& path) {
  std::error_code ec;
  fs::remove_all(path, ec);
  if (ec) throw Error(path.string() + ": cannot remove: " + ec.message());
}

void RealFileSystem::MakeDirs(const fs::path& path) {
  std::error_code ec;
  fs::create_directories(path, ec);
  if (ec) throw Error(path.string() + ": cannot create folder: " + ec.message());
}

void RealFileSystem::Rename(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::rename(from, to, ec);
  if (ec) throw EnvironmentError(to.string(), ec.value(), "cannot move " + from.string() + " here");
}

std::vector<std::string> RealFileSystem::List(const fs::path& dir) const {
  std::vector<std::string> names;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return names;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

// in-memory tree: paths are normalised lexically, folders are implied by their files.
std::string MemoryFileSystem::Key(const fs::path& path) {
  std::string key = path.lexically_normal().generic_string();
  while (key.size() > 1 && key.back() == '/') key.pop_back();
  return key;
}

bool MemoryFileSystem::Exists(const fs::path& path) const {
  const std::lock_guard<std::mutex> lock(mu_);
  const std::string key = Key(path);
  if (files_.count(key) || dirs_.count(key)) return true;
  const std::string prefix = key + "/";
  auto it = files_.lower_bound(prefix);
  return it != files_.end() && it->first.compare(0, prefix.size(), prefix) == 0;
}

bool MemoryFileSystem::IsFile(const fs::path& path) const {
  const std::lock_guard<std::mutex> lock(mu_);
  return files_.count(Key(path)) > 0;
}

std::string MemoryFileSystem::Read(const fs::path& path) const {
  const std::lock_guard<std::mutex> lock(mu_);
  auto it = files_.find(Key(path));
  if (it == files_.end()) throw Error(path.string() + ": cannot open: No such file or directory");
  return it->second;
}

void MemoryFileSystem::Write(const fs::path& path, std::string_view contents) {
  const std::lock_guard<std::mutex> lock(mu_);
  const std::string key = Key(path);
  files_[key] = std::string(contents);
  ++writes_[key];
}

void MemoryFileSystem::Remove(const fs::path& path) {
  const std::lock_guard<std::mutex> lock(mu_);
  const std::string key = Key(path);
  files_.erase(key);
  dirs_.erase(key);
  const std::string prefix = key + "/";
  for (auto it = files_.lower_bound(prefix);
       it != files_.end() && it->first.compare(0, prefix.size(), prefix) == 0;) {
    it = files_.erase(it);
  }
  for (auto it = dirs_.lower_bound(prefix);
       it != dirs_.end() && it->compare(0, prefix.size(), prefix) == 0;) {
    it = dirs_.erase(it);
  }
}

void MemoryFileSystem::MakeDirs(const fs::path& path) {
  const std::lock_guard<std::mutex> lock(mu_);
  dirs_.insert(Key(path));
}

// a file or a folder's whole subtree moves; like rename(2), the source must exist.
void MemoryFileSystem::Rename(const fs::path& from, const fs::path& to) {
  const std::string src = Key(from), dst = Key(to);
  if (!Exists(from)) throw EnvironmentError(to.string(), ENOENT, "cannot move " + src + " here");
  auto moved = [&](const std::string& key) -> std::optional<std::string> {
    if (key == src) return dst;
    if (key.compare(0, src.size() + 1, src + "/") == 0) return dst + key.substr(src.size());
    return std::nullopt;
  };
  std::map<std::string, std::string> files;
  for (auto& [key, contents] : files_) files[moved(key).value_or(key)] = std::move(contents);
  std::set<std::string> dirs;
  for (const std::string& key : dirs_) dirs.insert(moved(key).value_or(key));
  files_ = std::move(files);
  dirs_ = std::move(dirs);
}

std::vector<std::string> MemoryFileSystem::List(const fs::path& dir) const {
  const std::lock_guard<std::mutex> lock(mu_);
  const std::string prefix = Key(dir) + "/";
  std::set<std::string> names;
  auto collect = [&](const std::string& key) {
    if (key.compare(0, prefix.size(), prefix) != 0) return;
    const std::string rest = key.substr(prefix.size());
    names.insert(rest.substr(0, rest.find('/')));
  };
  for (const auto& [key, contents] : files_) collect(key);
  for (const auto& key : dirs_) collect(key);
  return {names.begin(), names.end()};
}

int MemoryFileSystem::writes(const fs::path& path) const {
  const std::lock_guard<std::mutex> lock(mu_);
  auto it = writes_.find(Key(path));
  return it == writes_.end() ? 0 : it->second;
}

}  // namespace lemca::jobs
