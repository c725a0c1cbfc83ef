#include "jobs/scheduler/command_runner.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <thread>

#include "engine/core/check.h"

extern char** environ;

namespace lemca::jobs {

std::string CommandResult::Describe() const {
  if (signal != 0) {
    return "killed by signal " + std::to_string(signal) + " (" + strsignal(signal) + ")";
  }
  return "exit code " + std::to_string(exit_code);
}

SubprocessRunner::SubprocessRunner(int parallelism, LineCallback on_line)
    : parallelism_(parallelism < 1 ? 1 : parallelism), on_line_(std::move(on_line)) {}

SubprocessRunner::~SubprocessRunner() { Abort(); }

int SubprocessRunner::CanRunMore() const {
  return parallelism_ - static_cast<int>(running_.size());
}

void SubprocessRunner::Start(const Command& command) {
  LEMCA_CHECK(!command.argv.empty(), "empty command");
  std::filesystem::create_directories(command.log.parent_path());
  const int log_fd = ::open(command.log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (log_fd < 0) throw Error(command.log.string() + ": cannot open log: " + std::strerror(errno));
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    ::close(log_fd);
    throw Error(std::string("cannot create a pipe: ") + std::strerror(errno));
  }

  // everything the child needs is built before fork (no allocation after it).
  std::vector<std::string> env_strings;
  for (char** e = environ; *e; ++e) {
    std::string entry(*e);
    bool replaced = false;
    for (const auto& [key, value] : command.env) {
      if (entry.compare(0, key.size() + 1, key + "=") == 0) replaced = true;
    }
    if (!replaced) env_strings.push_back(entry);
  }
  for (const auto& [key, value] : command.env) env_strings.push_back(key + "=" + value);
  std::vector<char*> argv, envp;
  for (const auto& a : command.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  for (auto& e : env_strings) envp.push_back(e.data());
  envp.push_back(nullptr);

  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    ::close(log_fd);
    throw Error(std::string("cannot fork: ") + std::strerror(errno));
  }
  if (pid == 0) {
    // child: dies with the driver (a killed driver leaves no orphan writing into the run),
    // has its own process group (so Abort reaches its children), writes into the pipe.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    ::setpgid(0, 0);
    ::dup2(fds[1], 1);
    ::dup2(fds[1], 2);
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) ::dup2(devnull, 0);
    ::execve(argv[0], argv.data(), envp.data());
    const char* msg = "lemca: cannot execute the stage command\n";
    (void)!::write(2, msg, std::strlen(msg));
    ::_exit(127);
  }
  ::close(fds[1]);
  Child child;
  child.id = command.id;
  child.pid = pid;
  child.out_fd = fds[0];
  child.log_fd = log_fd;
  running_[pid] = child;
}

bool SubprocessRunner::Pump(Child* child) {
  char buf[4096];
  const ssize_t n = ::read(child->out_fd, buf, sizeof(buf));
  if (n < 0 && (errno == EINTR || errno == EAGAIN)) return true;
  if (n <= 0) {
    if (!child->partial.empty() && on_line_) on_line_(child->id, child->partial);
    child->partial.clear();
    return false;
  }
  (void)!::write(child->log_fd, buf, static_cast<size_t>(n));
  for (ssize_t i = 0; i < n; ++i) {
    if (buf[i] == '\n' || buf[i] == '\r') {
      if (!child->partial.empty() && on_line_) on_line_(child->id, child->partial);
      child->partial.clear();
    } else {
      child->partial.push_back(buf[i]);
    }
  }
  return true;
}

// poll every child's pipe; a child is finished once its pipe closed and it was reaped.
std::optional<CommandResult> SubprocessRunner::Wait() { return WaitUntil(std::nullopt); }

std::optional<CommandResult> SubprocessRunner::WaitFor(double timeout_s) {
  return WaitUntil(std::chrono::steady_clock::now() +
                   std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                       std::chrono::duration<double>(timeout_s)));
}

std::optional<CommandResult> SubprocessRunner::WaitUntil(
    std::optional<std::chrono::steady_clock::time_point> end) {
  if (running_.empty()) return std::nullopt;
  while (true) {
    if (end && std::chrono::steady_clock::now() >= *end) return std::nullopt;
    // the poll waits at most until the deadline (200 ms without one).
    int wait_ms = 200;
    if (end) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                            *end - std::chrono::steady_clock::now())
                            .count();
      wait_ms = static_cast<int>(std::clamp<long long>(left, 0, 200));
    }
    std::vector<pollfd> fds;
    std::vector<int> pids;
    for (auto& [pid, child] : running_) {
      if (child.out_fd >= 0) {
        fds.push_back({child.out_fd, POLLIN, 0});
        pids.push_back(pid);
      }
    }
    if (!fds.empty()) {
      const int n = ::poll(fds.data(), fds.size(), wait_ms);
      if (n < 0 && errno != EINTR) throw Error(std::string("poll failed: ") + std::strerror(errno));
      for (size_t i = 0; i < fds.size(); ++i) {
        if (!(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
        Child& child = running_[pids[i]];
        if (!Pump(&child)) {
          ::close(child.out_fd);
          child.out_fd = -1;
        }
      }
    }
    for (auto it = running_.begin(); it != running_.end(); ++it) {
      Child& child = it->second;
      if (child.out_fd >= 0) continue;
      int status = 0;
      const pid_t r = ::waitpid(child.pid, &status, fds.empty() && !end ? 0 : WNOHANG);
      if (r != child.pid) continue;
      CommandResult result;
      result.id = child.id;
      if (WIFSIGNALED(status)) {
        result.signal = WTERMSIG(status);
      } else {
        result.exit_code = WEXITSTATUS(status);
      }
      ::close(child.log_fd);
      running_.erase(it);
      return result;
    }
    // every child has closed its output but not exited yet: no poll waits for it.
    if (fds.empty() && end) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

void SubprocessRunner::Abort() {
  for (auto& [pid, child] : running_) {
    ::kill(-pid, SIGTERM);
  }
  for (auto& [pid, child] : running_) {
    int status = 0;
    ::waitpid(pid, &status, 0);
    if (child.out_fd >= 0) ::close(child.out_fd);
    ::close(child.log_fd);
  }
  running_.clear();
}

Captured RunAndCapture(const std::vector<std::string>& argv) {
  LEMCA_CHECK(!argv.empty(), "empty command");
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    throw Error(std::string("cannot create a pipe: ") + std::strerror(errno));
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw Error(std::string("cannot fork: ") + std::strerror(errno));
  if (pid == 0) {
    // the command dies with this process (SIGKILL or a stopping signal included): a killed
    // `lemca report` leaves no plot script drawing into its folder.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    ::dup2(fds[1], 1);
    ::dup2(fds[1], 2);
    ::execvp(args[0], args.data());
    ::_exit(127);
  }
  ::close(fds[1]);
  Captured c;
  char buf[4096];
  ssize_t n;
  while ((n = ::read(fds[0], buf, sizeof(buf))) != 0) {
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    c.output.append(buf, static_cast<size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status)) {
    c.result.signal = WTERMSIG(status);
  } else {
    c.result.exit_code = WEXITSTATUS(status);
  }
  if (c.result.exit_code == 127 && c.output.empty()) {
    throw Error("cannot run '" + argv[0] + "' (is it installed and on PATH?)");
  }
  return c;
}

}  // namespace lemca::jobs
