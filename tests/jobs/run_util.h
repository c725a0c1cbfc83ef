// Helpers for the end-to-end job tests: the built `lemca` binary, child processes with a
// captured output, and a snapshot of a tree's files (mtime + inode) to prove what was not
// touched by a rerun.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace lemca::jobs::testing {

namespace fs = std::filesystem;

inline fs::path LemcaBinary() { return fs::path(LEMCA_BINARY_DIR) / "lemca"; }
inline fs::path SourceDir() { return fs::path(LEMCA_SOURCE_DIR); }
inline fs::path SmokeConfig() {
  return SourceDir() / "tasks" / "point-to-disk" / "runs" / "smoke.yaml";
}

// a fresh scratch folder per test and process.
inline fs::path ScratchDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("lemca_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

struct Child {
  pid_t pid = -1;
  fs::path output;  // stdout + stderr
};

inline Child Spawn(const std::vector<std::string>& args, const fs::path& output) {
  Child c;
  c.output = output;
  c.pid = ::fork();
  if (c.pid == 0) {
    const int fd = ::open(output.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return c;
}

inline int Wait(const Child& c) {
  int status = 0;
  ::waitpid(c.pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

inline std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct RunResult {
  int rc = -1;
  std::string output;
  double wall_s = 0.0;
};

// runs `lemca args...` to completion.
inline RunResult Lemca(const std::vector<std::string>& args, const fs::path& output) {
  std::vector<std::string> argv = {LemcaBinary().string()};
  argv.insert(argv.end(), args.begin(), args.end());
  const auto start = std::chrono::steady_clock::now();
  const Child c = Spawn(argv, output);
  RunResult r;
  r.rc = Wait(c);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.output = Slurp(output);
  return r;
}

// runs `/usr/bin/python3 args...` in `dir` (h5py, pandas: scripts/install-deps.sh).
inline RunResult Python(const std::vector<std::string>& args, const fs::path& dir,
                        const fs::path& log) {
  const std::string script = "cd '" + dir.string() + "' && exec /usr/bin/python3 \"$@\"";
  std::vector<std::string> argv = {"/bin/sh", "-c", script, "sh"};
  argv.insert(argv.end(), args.begin(), args.end());
  const Child c = Spawn(argv, log);
  RunResult r;
  r.rc = Wait(c);
  r.output = Slurp(log);
  return r;
}

// file -> (mtime ns, inode) of every regular file under `root`, skipping `except` folders.
using Snapshot = std::map<std::string, std::pair<long long, unsigned long>>;
inline Snapshot Snap(const fs::path& root, const std::vector<std::string>& except = {}) {
  Snapshot s;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), root).generic_string();
    bool skip = false;
    for (const auto& x : except) skip = skip || rel.rfind(x, 0) == 0;
    if (skip) continue;
    struct stat st {};
    ::stat(e.path().c_str(), &st);
    s[rel] = {st.st_mtim.tv_sec * 1000000000LL + st.st_mtim.tv_nsec, st.st_ino};
  }
  return s;
}

}  // namespace lemca::jobs::testing
