#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "engine/core/check.h"
#include "engine/core/text.h"
#include "jobs/scheduler/executor.h"

namespace lemca::jobs {
namespace {

std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

using text::Join;

// the last non-empty line of a log (progress bars end lines with '\r').
std::string LastLine(const fs::path& log) {
  std::ifstream in(log, std::ios::binary | std::ios::ate);
  if (!in) return "";
  const std::streamoff size = in.tellg();
  const std::streamoff start = size > 4096 ? size - 4096 : 0;
  in.seekg(start);
  std::string tail((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (char& ch : tail) {
    if (ch == '\r') ch = '\n';
  }
  std::istringstream lines(tail);
  std::string line, last;
  while (std::getline(lines, line)) {
    if (!line.empty()) last = line;
  }
  return last;
}

// squeue's view of some jobs: id -> state, for those still pending or running.
// `last_error` keeps squeue's output when it failed (for the message after repeated failures).
std::map<std::string, std::string> Queue(const std::vector<std::string>& ids, bool* ok,
                                         std::string* last_error = nullptr) {
  std::map<std::string, std::string> states;
  const Captured c = RunAndCapture({"squeue", "-h", "-r", "-j", Join(ids, ","), "-o", "%i %T"});
  *ok = c.result.ok() || c.output.find("Invalid job id") != std::string::npos;
  if (!*ok && last_error) *last_error = c.result.Describe() + ": " + text::Trim(c.output);
  if (!c.result.ok()) return states;
  std::istringstream lines(c.output);
  std::string id, state;
  while (lines >> id >> state) states[id] = state;
  return states;
}

// how slurm saw the tasks of an array job, from `scontrol -o show job` (kept for MinJobAge
// after the end; no accounting needed): index -> state, reason, exit code.
struct TaskState {
  std::string state;   // COMPLETED, FAILED, CANCELLED, TIMEOUT, ...
  std::string reason;  // e.g. DependencyNeverSatisfied
  std::string exit_code;
};
std::map<int, TaskState> TaskStates(const std::string& array_id) {
  std::map<int, TaskState> states;
  const Captured c = RunAndCapture({"scontrol", "-o", "show", "job", array_id});
  if (!c.result.ok()) return states;
  std::istringstream lines(c.output);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream tokens(line);
    std::string token;
    int index = -1;
    TaskState t;
    while (tokens >> token) {
      const size_t eq = token.find('=');
      if (eq == std::string::npos) continue;
      const std::string key = token.substr(0, eq), value = token.substr(eq + 1);
      if (key == "ArrayTaskId") index = std::atoi(value.c_str());
      if (key == "JobState") t.state = value;
      if (key == "Reason") t.reason = value;
      if (key == "ExitCode") t.exit_code = value;
    }
    if (index >= 0) states[index] = t;
  }
  return states;
}

}  // namespace

SlurmExecutor::SlurmExecutor(FileSystem* fs, SlurmParams params, fs::path work_dir,
                             Progress* progress)
    : fs_(fs), params_(std::move(params)), work_dir_(std::move(work_dir)), progress_(progress) {}

std::string SlurmExecutor::Submit(const std::string& stage, const std::vector<const Job*>& group,
                                  const std::string& after, std::vector<fs::path>* logs) {
  // the task file maps array index -> the stage command of one design.
  const fs::path tasks = work_dir_ / (stage + ".tasks");
  const fs::path script = work_dir_ / (stage + ".sh");
  std::string lines;
  for (const Job* job : group) {
    std::vector<std::string> quoted;
    for (const auto& a : job->command) quoted.push_back(ShellQuote(a));
    lines += Join(quoted, " ") + "\n";
  }
  fs_->Write(tasks, lines);
  fs_->Write(script,
             "#!/bin/bash\n"
             "# lemca: one array task per line of the task file (written before submission).\n"
             "set -euo pipefail\n"
             "line=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" " +
                 ShellQuote(fs::absolute(tasks).string()) +
                 ")\n"
                 "echo \"lemca slurm task ${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID} on "
                 "$(hostname): $line\"\n"
                 "eval \"exec $line\"\n");

  std::vector<std::string> argv = {
      "sbatch",
      "--parsable",
      "--job-name=lemca-" + work_dir_.parent_path().parent_path().filename().string() + "-" + stage,
      "--array=0-" + std::to_string(group.size() - 1),
      "--cpus-per-task=" + std::to_string(params_.cpus_per_task),
      "--mem=" + params_.mem,
      "--time=" + params_.time,
      "--output=" + fs::absolute(work_dir_ / (stage + "_%A_%a.log")).string(),
      "--export=ALL,LEMCA_THREADS=" + std::to_string(params_.cpus_per_task)};
  if (!params_.partition.empty()) argv.push_back("--partition=" + params_.partition);
  for (const auto& e : params_.extra) argv.push_back(e);
  if (!after.empty()) {
    argv.push_back("--dependency=afterok:" + after);
    argv.push_back("--kill-on-invalid-dep=yes");
  }
  argv.push_back(fs::absolute(script).string());
  const Captured c = RunAndCapture(argv);
  if (!c.result.ok()) {
    throw Error("sbatch failed (" + c.result.Describe() + "): " + c.output);
  }
  const std::string id = c.output.substr(0, c.output.find_first_of(";\n"));
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    throw Error("sbatch gave no job id: " + c.output);
  }
  for (size_t i = 0; i < group.size(); ++i) {
    logs->push_back(work_dir_ / (stage + "_" + id + "_" + std::to_string(i) + ".log"));
  }
  return id;
}

void SlurmExecutor::WaitFor(const std::vector<std::string>& ids) {
  int failures = 0;
  while (true) {
    bool ok = false;
    const auto states = Queue(ids, &ok);
    if (!ok) {
      if (++failures >= 5) throw Error("squeue keeps failing; is slurm (SLURM_CONF) reachable?");
    } else {
      failures = 0;
      if (states.empty()) return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
}

std::vector<std::string> SlurmExecutor::Run(std::vector<Job> jobs) {
  const int n = static_cast<int>(jobs.size());
  fs_->MakeDirs(work_dir_);
  const fs::path submitted = work_dir_ / "submitted.json";

  // jobs an earlier driver submitted may still run: wait for them before judging anything.
  if (fs_->IsFile(submitted)) {
    std::vector<std::string> ids;
    try {
      ids = nlohmann::json::parse(fs_->Read(submitted)).get<std::vector<std::string>>();
    } catch (const std::exception&) {
    }
    if (!ids.empty()) {
      bool ok = false;
      if (!Queue(ids, &ok).empty()) {
        if (progress_)
          progress_->Note("waiting for slurm jobs of an earlier run: " + Join(ids, ","));
        WaitFor(ids);
      }
    }
    fs_->Remove(submitted);
  }

  // phase 1, here: the text stages that need no training (select, propose, validate).
  std::vector<bool> remote(n, false);
  for (int i = 0; i < n; ++i) {
    remote[i] = jobs[i].heavy;
    for (int d : jobs[i].deps) remote[i] = remote[i] || remote[d];
  }
  {
    SubprocessRunner unused(1);
    Scheduler local(fs_, &unused);
    std::map<int, int> index;
    for (int i = 0; i < n; ++i) {
      if (remote[i]) continue;
      Job j = jobs[i];
      for (int& d : j.deps) d = index.at(d);
      index[i] = local.Add(std::move(j));
    }
    local.Run();
    limit_reached_ = local.StoppedOnLimit();
    if (auto errors = local.Errors(); !errors.empty()) return errors;
  }

  // phase 2, on slurm: what is not done yet (and everything after it), one array per stage.
  std::vector<bool> included(n, false);
  std::vector<std::string> order;
  std::map<std::string, std::vector<const Job*>> groups;
  std::map<const Job*, int> position;
  for (int i = 0; i < n; ++i) {
    if (!remote[i]) continue;
    bool dep_included = false;
    for (int d : jobs[i].deps) dep_included = dep_included || included[d];
    included[i] = dep_included || !CheckJob(*fs_, jobs[i].spec).fresh;
    if (!included[i]) {
      if (progress_) progress_->Fresh(jobs[i].heavy);
      continue;
    }
    if (!groups.count(jobs[i].spec.stage)) order.push_back(jobs[i].spec.stage);
    position[&jobs[i]] = static_cast<int>(groups[jobs[i].spec.stage].size());
    groups[jobs[i].spec.stage].push_back(&jobs[i]);
  }
  if (order.empty()) return {};

  std::vector<std::string> ids;
  std::map<const Job*, fs::path> log_of;
  std::map<const Job*, std::pair<std::string, int>> task_of;  // job -> (array id, index)
  std::string after;
  for (const std::string& stage : order) {
    std::vector<fs::path> logs;
    after = Submit(stage, groups[stage], after, &logs);
    ids.push_back(after);
    for (size_t k = 0; k < logs.size(); ++k) {
      log_of[groups[stage][k]] = logs[k];
      task_of[groups[stage][k]] = {after, static_cast<int>(k)};
    }
    if (progress_) {
      progress_->Note("slurm: submitted " + stage + " as job array " + after + " (" +
                      std::to_string(groups[stage].size()) + " tasks)");
    }
  }
  fs_->Write(submitted, nlohmann::json(ids).dump() + "\n");

  // wait, relaying each running task's latest log line.
  std::map<const Job*, bool> seen;
  int failures = 0;
  std::string squeue_error;
  while (true) {
    bool ok = false;
    const auto states = Queue(ids, &ok, &squeue_error);
    if (!ok && ++failures >= 5) {
      throw Error("squeue keeps failing (" + squeue_error + "); is slurm (SLURM_CONF) reachable?");
    }
    if (ok) failures = 0;
    for (auto& [job, log] : log_of) {
      if (!progress_ || !fs_->IsFile(log)) continue;
      const std::string label = job->spec.Label();
      if (!seen[job]) {
        seen[job] = true;
        progress_->Started(label);
      }
      const std::string line = LastLine(log);
      if (!line.empty()) progress_->Update(label, line);
    }
    if (ok && states.empty()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  fs_->Remove(submitted);

  // judge by the artifacts; slurm's view of a task only explains a failure.
  std::vector<std::string> errors;
  std::map<std::string, std::map<int, TaskState>> states;
  for (const auto& [job, log] : log_of) {
    const Freshness f = CheckJob(*fs_, job->spec);
    const std::string label = job->spec.Label();
    if (f.fresh) {
      const auto record = ReadRecord(*fs_, job->spec.record);
      if (progress_ && seen[job]) {
        progress_->Finished(label, OutcomeName(record->outcome), job->heavy);
      }
      continue;
    }
    const auto& [array_id, index] = task_of[job];
    if (!states.count(array_id)) states[array_id] = TaskStates(array_id);
    const auto it = states[array_id].find(index);
    const bool known = it != states[array_id].end();
    const std::string task = "slurm task " + array_id + "_" + std::to_string(index);
    std::string why;
    if ((known && it->second.reason == "DependencyNeverSatisfied") ||
        (!known && !fs_->IsFile(log))) {
      why = "not run by slurm (an earlier job of the chain failed)";
    } else if (known && it->second.state != "COMPLETED") {
      why = task + " ended " + it->second.state + " (exit code " + it->second.exit_code +
            "); log: " + log.string();
    } else {
      why = task + " did not complete its artifacts (" + f.reason + "); log: " + log.string();
    }
    if (progress_ && seen[job]) progress_->Finished(label, "error", job->heavy);
    errors.push_back(label + ": " + why);
  }
  std::sort(errors.begin(), errors.end());
  return errors;
}

}  // namespace lemca::jobs
