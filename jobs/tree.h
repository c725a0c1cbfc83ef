// The artifacts tree of one run (SPEC §7) and what the pipeline knows about each design:
// paths in one place, and the per-design result read back from its files.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/io/metrics.h"
#include "jobs/scheduler/file_system.h"

namespace lemca::jobs {

class RunTree {
 public:
  explicit RunTree(fs::path run_dir) : run_(std::move(run_dir)) {}

  const fs::path& run() const { return run_; }
  fs::path run_yaml() const { return run_ / "run.yaml"; }
  fs::path archive() const { return run_ / "archive.h5"; }
  fs::path report_dir() const { return run_ / "report"; }
  fs::path gen(int g) const { return run_ / GenName(g); }
  fs::path plan(int g) const { return gen(g) / "plan.yaml"; }
  fs::path population(int g) const { return gen(g) / "population.yaml"; }
  fs::path design_log(int g) const { return gen(g) / "design_log.md"; }
  fs::path designs(int g) const { return gen(g) / "designs"; }
  fs::path design(int g, const std::string& id) const { return designs(g) / id; }
  fs::path logs(int g) const { return gen(g) / "logs"; }
  // job records: <dir>/.lemca/<stage>.json
  static fs::path Record(const fs::path& dir, const std::string& stage) {
    return dir / ".lemca" / (stage + ".json");
  }

  static std::string GenName(int g);  // "gen_000"

 private:
  fs::path run_;
};

// io::MetricsDigest of a metrics.h5 (what a stage fingerprint hashes: the file's bytes also
// hold when it was written); throws lemca::Error naming the file when it is not one.
std::string MetricsDigest(const fs::path& metrics_h5);

// A design of the run and how far it got.
struct DesignResult {
  std::string id;
  int generation = 0;
  std::string parent;  // "" for seeds
  int parent_generation = -1;
  std::string status = "pending";  // ok | invalid | failed | pending
  std::string reason;              // why invalid/failed
  std::string note;                // ok: what its synthesize said ("trained once: ...")
  std::string name;                // from the design file
  std::string rationale;
  std::optional<io::MetricsSummary> metrics;  // metrics.h5, when status is ok
  double wall_s = 0.0;                        // synthesize + evaluate time, second
};

}  // namespace lemca::jobs
