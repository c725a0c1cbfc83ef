// The job graph of a generation and the loop that runs it (ninja's Plan + Builder): a job is
// ready when its dependencies finished; a ready job that is fresh is skipped; otherwise it
// runs in this process (text stages, an LLM call) or as a child command (training,
// evaluation), at most `parallelism` children at once. An in-process job runs on a worker
// thread, one at a time, while the loop keeps reaping and starting children: a training that
// finishes during an LLM call is followed by the next at once. A child records its own result; the
// scheduler judges it by the artifacts (record + outputs), never by the exit code alone.
#pragma once

#include <functional>
#include <future>
#include <optional>
#include <string>
#include <vector>

#include "jobs/scheduler/command_runner.h"
#include "jobs/scheduler/file_system.h"
#include "jobs/scheduler/job.h"

namespace lemca::jobs {

struct Job {
  JobSpec spec;
  std::vector<int> deps;             // indices of jobs that must finish first
  JobBody body;                      // run in this process, or ...
  std::vector<std::string> command;  // ... run as a child (it runs and records the job)
  std::vector<std::pair<std::string, std::string>> env;  // extra child environment
  fs::path log;                                          // child output (command jobs)
  bool heavy = false;  // training/evaluation: a child (local) or a Slurm task
  // jobs to wait for, known only once `deps` have finished (asked once, when they have); one
  // that errors does not block this job. A design's synthesize waits for an earlier
  // identical design's (jobs/generation.cc).
  std::function<std::vector<int>()> late_deps;
};

struct JobResult {
  enum class State { kPending, kFresh, kRan, kError, kBlocked };
  State state = State::kPending;
  Outcome outcome = Outcome::kOk;  // kFresh / kRan: the recorded outcome
  std::string message;             // outcome message, or the error
  bool limit_reached = false;      // kError: the body threw LimitReached
};

struct SchedulerOptions {
  bool force = false;  // rerun every job even when fresh
};

class Scheduler {
 public:
  // Called when a job starts (event "start: <why>"), finishes or is skipped.
  using EventCallback =
      std::function<void(const Job& job, const JobResult& result, const std::string& event)>;

  Scheduler(FileSystem* fs, CommandRunner* runner, SchedulerOptions options = {});

  int Add(Job job);  // returns the job's index
  // Runs every job that can run. Returns false when some job errored (its dependents are
  // blocked; independent jobs still run).
  bool Run();

  const std::vector<Job>& jobs() const { return jobs_; }
  const std::vector<JobResult>& results() const { return results_; }
  // "gen 1 g001_o0 synthesize: killed by signal 9 (Killed); log: ..." per errored job.
  std::vector<std::string> Errors() const;
  // Whether some job stopped on a run-wide limit (LimitReached).
  bool StoppedOnLimit() const;
  void set_on_event(EventCallback callback) { on_event_ = std::move(callback); }

 private:
  bool Ready(int i);
  bool DepsOk(int i) const;
  void Finish(int i, JobResult result, const std::string& event);
  void StartOrSkip(int i);
  // the in-process job on the worker thread, and its result and event once it is done
  struct InProcess {
    int index = -1;
    std::future<std::pair<JobResult, std::string>> done;
  };
  void Judge(int i, const CommandResult& result);

  FileSystem* fs_;
  CommandRunner* runner_;
  SchedulerOptions options_;
  std::vector<Job> jobs_;
  std::vector<JobResult> results_;
  std::vector<bool> started_;
  std::vector<std::vector<int>> waits_;  // each job's late dependencies, once asked
  std::optional<InProcess> in_process_;
  EventCallback on_event_;
};

}  // namespace lemca::jobs
