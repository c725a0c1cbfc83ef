// Where a generation's jobs run. Local: cheap text stages in this process, training and
// evaluation as `lemca stage` children, at most `parallelism` at once, TBB threads split
// among them (LEMCA_THREADS). Slurm: the text stages up to the first training job here,
// then one sbatch job array per stage (task id -> design via a file written before
// submission), each depending on the previous with afterok and --kill-on-invalid-dep=yes;
// the driver waits (squeue) and judges every job by its artifacts.
#pragma once

#include <string>
#include <vector>

#include "jobs/scheduler/file_system.h"
#include "jobs/scheduler/progress.h"
#include "jobs/scheduler/scheduler.h"
#include "jobs/scheduler/slurm_params.h"

namespace lemca::jobs {

class Executor {
 public:
  virtual ~Executor() = default;
  // Runs a generation's jobs (in dependency order, deps point backwards). Returns one line
  // per job that errored ("gen 1 g001_o0 synthesize: killed by signal 9; log: ..."); empty
  // when every job is done.
  virtual std::vector<std::string> Run(std::vector<Job> jobs) = 0;
  // TBB threads each training child gets (LEMCA_THREADS).
  virtual int ThreadsPerJob(int heavy_jobs) const = 0;
  virtual int Parallelism(int heavy_jobs) const = 0;
  // After Run: whether a job stopped on a run-wide limit (LimitReached, the LLM budget).
  bool limit_reached() const { return limit_reached_; }

 protected:
  bool limit_reached_ = false;
};

class LocalExecutor : public Executor {
 public:
  // `max_parallel` 0 = the cores this process may use (its CPU affinity, or LEMCA_THREADS
  // when the command runs under one); children split those cores between them.
  LocalExecutor(FileSystem* fs, int max_parallel, Progress* progress);
  std::vector<std::string> Run(std::vector<Job> jobs) override;
  int ThreadsPerJob(int heavy_jobs) const override;
  int Parallelism(int heavy_jobs) const override;

 private:
  FileSystem* fs_;
  int cores_;
  int max_parallel_;
  Progress* progress_;
};

class SlurmExecutor : public Executor {
 public:
  // Scripts, task files and array logs go under `work_dir` (gen_<g>/logs/slurm).
  SlurmExecutor(FileSystem* fs, SlurmParams params, fs::path work_dir, Progress* progress);
  std::vector<std::string> Run(std::vector<Job> jobs) override;
  int ThreadsPerJob(int heavy_jobs) const override { return params_.cpus_per_task; }
  int Parallelism(int heavy_jobs) const override { return heavy_jobs; }

 private:
  std::string Submit(const std::string& stage, const std::vector<const Job*>& group,
                     const std::string& after, std::vector<fs::path>* logs);
  void WaitFor(const std::vector<std::string>& ids);

  FileSystem* fs_;
  SlurmParams params_;
  fs::path work_dir_;
  Progress* progress_;
};

// The job's `lemca stage` argument list after the executable: stage NAME --run R --gen G
// [--design ID].
std::vector<std::string> StageArgs(const Job& job, const fs::path& run_dir);

}  // namespace lemca::jobs
