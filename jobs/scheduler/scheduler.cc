#include "jobs/scheduler/scheduler.h"

#include <algorithm>
#include <chrono>

#include "engine/core/check.h"

namespace lemca::jobs {

Scheduler::Scheduler(FileSystem* fs, CommandRunner* runner, SchedulerOptions options)
    : fs_(fs), runner_(runner), options_(options) {}

int Scheduler::Add(Job job) {
  for (int dep : job.deps) {
    LEMCA_CHECK(dep >= 0 && dep < static_cast<int>(jobs_.size()), "dependency on a later job");
  }
  LEMCA_CHECK(job.body || !job.command.empty(), job.spec.Label() + " has nothing to run");
  jobs_.push_back(std::move(job));
  results_.emplace_back();
  started_.push_back(false);
  waits_.emplace_back();
  return static_cast<int>(jobs_.size()) - 1;
}

bool Scheduler::Ready(int i) {
  if (started_[i]) return false;
  for (int dep : jobs_[i].deps) {
    const auto state = results_[dep].state;
    if (state == JobResult::State::kPending) return false;
  }
  // late dependencies are waited for, but do not block the job when they error.
  if (jobs_[i].late_deps) {
    waits_[i] = jobs_[i].late_deps();
    jobs_[i].late_deps = nullptr;
    for (int dep : waits_[i]) LEMCA_CHECK(dep >= 0 && dep < i, "a late dependency on a later job");
  }
  for (int dep : waits_[i]) {
    if (results_[dep].state == JobResult::State::kPending) return false;
  }
  return true;
}

bool Scheduler::DepsOk(int i) const {
  for (int dep : jobs_[i].deps) {
    const auto state = results_[dep].state;
    if (state == JobResult::State::kError || state == JobResult::State::kBlocked) return false;
  }
  return true;
}

void Scheduler::Finish(int i, JobResult result, const std::string& event) {
  results_[i] = std::move(result);
  if (on_event_) on_event_(jobs_[i], results_[i], event);
}

// a ready job: blocked by an errored dependency, skipped when fresh, else run or started.
void Scheduler::StartOrSkip(int i) {
  started_[i] = true;
  const Job& job = jobs_[i];
  if (!DepsOk(i)) {
    Finish(i, {JobResult::State::kBlocked, Outcome::kOk, "a dependency errored"}, "blocked");
    return;
  }
  const Freshness freshness = CheckJob(*fs_, job.spec);
  if (freshness.fresh && !options_.force) {
    auto record = ReadRecord(*fs_, job.spec.record);
    Finish(i, {JobResult::State::kFresh, record->outcome, record->message}, "fresh");
    return;
  }
  const std::string why = options_.force ? "forced" : freshness.reason;
  // a child whose upstream did not succeed only records "skipped": no process for that.
  bool upstream_ok = true;
  if (!job.body && job.spec.needs_ok_upstream) {
    for (const auto& up : job.spec.upstream) {
      auto r = ReadRecord(*fs_, up);
      if (r && r->outcome != Outcome::kOk) upstream_ok = false;
    }
  }
  if (job.body || !upstream_ok) {
    if (on_event_) on_event_(job, results_[i], "start: " + why);
    const JobBody unreachable = []() -> BodyResult {
      throw Error("a skipped job's body was called");
    };
    auto run = [this, spec = job.spec, body = job.body ? job.body : unreachable]() {
      using Done = std::pair<JobResult, std::string>;
      try {
        const JobRun done = RunJob(fs_, spec, body, /*force=*/true);
        return Done({JobResult::State::kRan, done.record.outcome, done.record.message}, "done");
      } catch (const LimitReached& e) {
        return Done({JobResult::State::kError, Outcome::kOk, e.what(), /*limit_reached=*/true},
                    "error");
      } catch (const Error& e) {
        return Done({JobResult::State::kError, Outcome::kOk, e.what()}, "error");
      }
    };
    if (!job.body) {  // recording "skipped" takes no time
      auto [result, event] = run();
      Finish(i, std::move(result), event);
      return;
    }
    in_process_ = InProcess{i, std::async(std::launch::async, run)};
    return;
  }
  if (on_event_) on_event_(job, results_[i], "start: " + why);
  Command command;
  command.id = i;
  command.argv = job.command;
  command.env = job.env;
  command.log = job.log;
  runner_->Start(command);
}

namespace {

// the last "lemca: ..." line of a child's log (its error: the file and errno of a full disk),
// or "" when there is none.
std::string LastErrorLine(const FileSystem& fs, const fs::path& log) {
  if (log.empty() || !fs.IsFile(log)) return "";
  const std::string text = fs.Read(log);
  size_t start = text.rfind("\nlemca: ");
  if (start != std::string::npos) {
    ++start;
  } else if (text.rfind("lemca: ", 0) == 0) {
    start = 0;
  } else {
    return "";
  }
  const size_t end = std::min(text.find('\n', start), text.size());
  return text.substr(start + 7, std::min<size_t>(end - start - 7, 500));
}

}  // namespace

// a finished child is judged by what it left: a fresh record (and outputs) or nothing.
void Scheduler::Judge(int i, const CommandResult& result) {
  const Job& job = jobs_[i];
  const std::string log = job.log.empty() ? "" : "; log: " + job.log.string();
  if (!result.ok()) {
    const std::string cause = LastErrorLine(*fs_, job.log);
    Finish(i,
           {JobResult::State::kError, Outcome::kOk,
            result.Describe() + (cause.empty() ? "" : ": " + cause) + log},
           "error");
    return;
  }
  const Freshness freshness = CheckJob(*fs_, job.spec);
  if (!freshness.fresh) {
    Finish(i,
           {JobResult::State::kError, Outcome::kOk,
            "finished but its artifacts are incomplete (" + freshness.reason + ")" + log},
           "error");
    return;
  }
  auto record = ReadRecord(*fs_, job.spec.record);
  Finish(i, {JobResult::State::kRan, record->outcome, record->message}, "done");
}

bool Scheduler::Run() {
  const int n = static_cast<int>(jobs_.size());
  int running = 0;
  while (true) {
    // start what is ready, in order: an in-process job on the worker, children while slots last.
    bool progressed = true;
    while (progressed) {
      progressed = false;
      for (int i = 0; i < n; ++i) {
        if (!Ready(i)) continue;
        const bool child = !jobs_[i].body && DepsOk(i);  // (an upstream-skipped child too)
        if (child && runner_->CanRunMore() <= 0) continue;
        if (!child && in_process_) continue;  // one in-process job at a time
        StartOrSkip(i);
        if (child && results_[i].state == JobResult::State::kPending) ++running;
        progressed = true;
      }
    }
    if (in_process_) {
      // the worker's job and the children, whichever finishes first.
      if (running > 0) {
        if (auto finished = runner_->WaitFor(0.05)) {
          --running;
          Judge(finished->id, *finished);
        }
      }
      const auto wait = running > 0 ? std::chrono::milliseconds(0) : std::chrono::milliseconds(50);
      if (in_process_->done.wait_for(wait) == std::future_status::ready) {
        auto [result, event] = in_process_->done.get();
        const int i = in_process_->index;
        in_process_.reset();
        Finish(i, std::move(result), event);
      }
      continue;
    }
    if (running == 0) break;
    auto finished = runner_->Wait();
    LEMCA_CHECK(finished.has_value(), "the command runner lost a running job");
    --running;
    Judge(finished->id, *finished);
  }
  bool ok = true;
  for (const auto& r : results_) {
    if (r.state == JobResult::State::kError || r.state == JobResult::State::kBlocked) ok = false;
  }
  return ok;
}

std::vector<std::string> Scheduler::Errors() const {
  std::vector<std::string> errors;
  for (size_t i = 0; i < jobs_.size(); ++i) {
    if (results_[i].state == JobResult::State::kError) {
      errors.push_back(jobs_[i].spec.Label() + ": " + results_[i].message);
    }
  }
  return errors;
}

bool Scheduler::StoppedOnLimit() const {
  for (const JobResult& r : results_) {
    if (r.state == JobResult::State::kError && r.limit_reached) return true;
  }
  return false;
}

}  // namespace lemca::jobs
