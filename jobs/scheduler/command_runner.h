// Running jobs as child processes behind an interface (ninja's CommandRunner): the local
// executor starts `lemca stage ...` children through it, and scheduler tests use a fake.
#pragma once

#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace lemca::jobs {

struct Command {
  int id = 0;                                            // the caller's job index
  std::vector<std::string> argv;                         // argv[0] = executable path
  std::vector<std::pair<std::string, std::string>> env;  // added to the parent environment
  std::filesystem::path log;                             // stdout + stderr appended here
};

struct CommandResult {
  int id = 0;
  int exit_code = 0;  // valid when signal == 0
  int signal = 0;     // the signal that killed the child, or 0
  bool ok() const { return signal == 0 && exit_code == 0; }
  std::string Describe() const;  // "exit code 2" / "killed by signal 9 (Killed)"
};

class CommandRunner {
 public:
  virtual ~CommandRunner() = default;
  virtual int CanRunMore() const = 0;  // how many more may start now
  virtual void Start(const Command& command) = 0;
  // blocks until one started command finishes; nullopt when none is running.
  virtual std::optional<CommandResult> Wait() = 0;
  // as Wait, for at most `timeout_s` seconds: nullopt when none finished in that time. (A
  // runner whose commands are done as soon as they start may just Wait.)
  virtual std::optional<CommandResult> WaitFor(double timeout_s) { return Wait(); }
  virtual void Abort() = 0;  // kills what is running
};

// Real children (fork + exec). Output goes to each command's log; `on_line` sees every line
// (split at '\n' or '\r', so progress bars relay) as it arrives.
class SubprocessRunner : public CommandRunner {
 public:
  using LineCallback = std::function<void(int id, const std::string& line)>;
  explicit SubprocessRunner(int parallelism, LineCallback on_line = nullptr);
  ~SubprocessRunner() override;

  int CanRunMore() const override;
  void Start(const Command& command) override;
  std::optional<CommandResult> Wait() override;
  std::optional<CommandResult> WaitFor(double timeout_s) override;
  void Abort() override;

 private:
  std::optional<CommandResult> WaitUntil(std::optional<std::chrono::steady_clock::time_point> end);
  struct Child {
    int id = 0;
    int pid = -1;
    int out_fd = -1;  // read end of the child's stdout+stderr pipe
    int log_fd = -1;
    std::string partial;  // bytes after the last line break
  };
  bool Pump(Child* child);  // reads available output; false at end of file
  int parallelism_;
  LineCallback on_line_;
  std::map<int, Child> running_;  // pid -> child
};

// Runs a short command (sbatch, squeue, a plot script) to completion, looking argv[0] up on
// PATH; stdout and stderr are captured together, and the command is killed when this process
// dies. Throws when it cannot be started.
struct Captured {
  CommandResult result;
  std::string output;
};
Captured RunAndCapture(const std::vector<std::string>& argv);

}  // namespace lemca::jobs
