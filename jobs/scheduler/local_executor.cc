#include <tbb/global_control.h>

#include <algorithm>
#include <map>

#include "jobs/scheduler/executor.h"

namespace lemca::jobs {

LocalExecutor::LocalExecutor(FileSystem* fs, int max_parallel, Progress* progress)
    : fs_(fs),
      // the cores this process may use: TBB's default (the CPUs its affinity mask allows, e.g.
      // a Slurm allocation) or the cap LEMCA_THREADS put on it (main.cc).
      cores_(std::max(1, static_cast<int>(tbb::global_control::active_value(
                             tbb::global_control::max_allowed_parallelism)))),
      max_parallel_(max_parallel),
      progress_(progress) {}

int LocalExecutor::Parallelism(int heavy_jobs) const {
  const int limit = max_parallel_ > 0 ? max_parallel_ : cores_;
  return std::max(1, std::min(limit, heavy_jobs));
}

int LocalExecutor::ThreadsPerJob(int heavy_jobs) const {
  return std::max(1, cores_ / Parallelism(heavy_jobs));
}

std::vector<std::string> LocalExecutor::Run(std::vector<Job> jobs) {
  int heavy = 0;
  for (const Job& j : jobs) heavy += j.heavy;
  std::map<int, std::string> labels;  // command id -> label, for relayed lines
  SubprocessRunner runner(Parallelism(heavy), [&](int id, const std::string& line) {
    // the child's own closing line ("<label>: ok") is reported by the scheduler instead.
    if (progress_ && line.rfind(labels[id] + ":", 0) != 0) progress_->Update(labels[id], line);
  });
  Scheduler scheduler(fs_, &runner);
  for (Job& j : jobs) {
    if (j.heavy) j.body = nullptr;  // training and evaluation run as children
    labels[static_cast<int>(scheduler.jobs().size())] = j.spec.Label();
    scheduler.Add(std::move(j));
  }
  scheduler.set_on_event([&](const Job& job, const JobResult& result, const std::string& event) {
    if (!progress_) return;
    const std::string label = job.spec.Label();
    if (event.rfind("start", 0) == 0) {
      if (job.heavy) {
        progress_->Started(label);
      } else {
        progress_->StartedQuietly(label);
      }
      return;
    }
    if (event == "fresh") {
      progress_->Fresh(job.heavy);
      return;
    }
    std::string what = event == "error"     ? "error: " + result.message
                       : event == "blocked" ? "blocked (a dependency errored)"
                                            : OutcomeName(result.outcome);
    if (event == "done" && !result.message.empty()) what += ": " + result.message.substr(0, 200);
    if (job.heavy || result.state != JobResult::State::kRan || result.outcome != Outcome::kOk) {
      progress_->Finished(label, what, job.heavy);
    } else {
      progress_->Dismiss(label);
    }
  });
  scheduler.Run();
  limit_reached_ = scheduler.StoppedOnLimit();
  return scheduler.Errors();
}

std::vector<std::string> StageArgs(const Job& job, const fs::path& run_dir) {
  std::vector<std::string> args = {"stage",   job.spec.stage,
                                   "--run",   run_dir.string(),
                                   "--gen",   std::to_string(job.spec.generation),
                                   "--as-job"};
  if (!job.spec.design.empty()) {
    args.push_back("--design");
    args.push_back(job.spec.design);
  }
  return args;
}

}  // namespace lemca::jobs
