// What each Slurm array task asks for (the run config's executor.slurm block, SlurmExecutor).
#pragma once

#include <string>
#include <vector>

namespace lemca::jobs {

struct SlurmParams {
  std::string partition;  // "" = the cluster's default
  int cpus_per_task = 2;
  std::string mem = "4G";  // --mem per task
  std::string time = "04:00:00";
  std::vector<std::string> extra;  // more sbatch options, e.g. "--account=x"
};

}  // namespace lemca::jobs
