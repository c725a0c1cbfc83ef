// Shared pieces of the LLM designer tests: the LEMCA_LLM_* environment of one test pointed
// at a LocalChatServer, a parent design with measured metrics in a run tree, the scripted
// replies, and a scan for the api key on disk.
#pragma once

#include <stdlib.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/core/atomic_file.h"
#include "engine/design/validate.h"
#include "engine/io/artifacts.h"
#include "jobs/scheduler/job.h"
#include "jobs/search/designer.h"
#include "jobs/search/plan_io.h"
#include "tasks/task_registry.h"

namespace lemca::jobs::llm_testing {

namespace fs = std::filesystem;

inline constexpr const char* kKey = "sk-lemca-test-9f3b7c21d0e4";

inline const TaskInfo& Lookup(std::string_view n) { return GetTaskInfo(n); }

inline fs::path Scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("lemca_llmd_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// LEMCA_LLM_* for one test (plus `extra` name=value pairs), undone at scope exit.
struct Endpoint {
  explicit Endpoint(const std::string& url,
                    std::vector<std::pair<std::string, std::string>> extra = {})
      : extra_(std::move(extra)) {
    ::setenv("LEMCA_LLM_BASE_URL", url.c_str(), 1);
    ::setenv("LEMCA_LLM_MODEL", "local-model", 1);
    ::setenv("LEMCA_LLM_API_KEY", kKey, 1);
    ::setenv("LEMCA_LLM_BACKOFF_BASE_S", "0.01", 1);
    ::setenv("LEMCA_LLM_TIMEOUT_S", "20", 1);
    for (const auto& [k, v] : extra_) ::setenv(k.c_str(), v.c_str(), 1);
  }
  ~Endpoint() {
    for (const char* v : {"LEMCA_LLM_BASE_URL", "LEMCA_LLM_MODEL", "LEMCA_LLM_API_KEY",
                          "LEMCA_LLM_BACKOFF_BASE_S", "LEMCA_LLM_TIMEOUT_S"}) {
      ::unsetenv(v);
    }
    for (const auto& [k, v] : extra_) ::unsetenv(k.c_str());
  }
  Endpoint(const Endpoint&) = delete;
  Endpoint& operator=(const Endpoint&) = delete;

 private:
  std::vector<std::pair<std::string, std::string>> extra_;
};

inline RunConfig Config() {
  RunConfig c;
  c.task = "point-to-disk";
  c.cost_structure = "CostlyGPS";
  c.target = 300;
  c.designer = "llm";
  return c;
}

// design `id` of generation g from a seed file, with a metrics.h5 of distinctive numbers
// (J = j_mean), read back like the propose stage does.
// one-mode point-to-disk metrics of a 500-step task (R per episode = 500 R per step).
inline io::MetricsSummary OneModeMetrics(double j, double j_std, double r, double r_std,
                                         int episodes) {
  io::MetricsSummary m;
  m.task = "point-to-disk";
  m.cost_structure = "CostlyGPS";
  m.J_mean = j;
  m.J_std = j_std;
  m.R_per_step_mean = r;
  m.R_per_step_std = r_std;
  m.R_per_episode_mean = 500.0 * r;
  m.episodes = episodes;
  m.mode_names = {"monolith"};
  m.mode_occupancy = {1.0};
  return m;
}

inline DesignerInput WriteDesign(const fs::path& run, int g, const std::string& id,
                                 double j_mean = 287.125,
                                 const std::string& seed = "sector5_sigma0.2.yaml") {
  DesignerInput in;
  in.id = id;
  in.generation = g;
  in.dir = run / RunTree::GenName(g) / "designs" / id;
  fs::create_directories(in.dir);
  in.yaml = ReadFile(fs::path(TaskDir("point-to-disk")) / "seeds" / seed);
  WriteFileAtomic(in.dir / "design.yaml", in.yaml);
  const Validation v = ValidateDesignText(in.yaml, "design.yaml", Lookup);
  REQUIRE(v.ok());
  in.design = v.design;
  io::WriteMetrics(in.dir / "metrics.h5", OneModeMetrics(j_mean, 41.5, 0.0731, 0.0042, 1000));
  in.metrics = io::ReadMetrics(in.dir / "metrics.h5");
  in.feasible = false;
  return in;
}

inline Candidate CandidateOf(const DesignerInput& in) {
  return {in.id, in.generation, in.metrics.J_mean, in.metrics.R_per_step_mean, std::nullopt};
}

// plan.yaml of generation g with a select record, as the select stage leaves them.
inline void WritePlan(FileSystem* fs, const RunTree& tree, const GenerationPlan& plan) {
  fs->Write(tree.plan(plan.generation), SavePlan(plan));
  JobRecord select;
  select.stage = "select";
  select.fingerprint = "0000000000000000";
  WriteRecord(fs, RunTree::Record(tree.gen(plan.generation), "select"), select);
}

// a plan of generation g whose offspring ids all refine `parent`.
inline GenerationPlan PlanOf(int g, const std::string& variant, const Candidate& parent,
                             const std::vector<std::string>& ids) {
  GenerationPlan plan;
  plan.generation = g;
  plan.variant = variant;
  plan.seed = 7;
  for (const std::string& id : ids) {
    PlanEntry e;
    e.id = id;
    e.parent = parent;
    e.objective = "improve";
    plan.designs.push_back(e);
  }
  return plan;
}

inline const std::string kGood =
    "NAME: sector7 monolith\n"
    "DESCRIPTION: seven sectors resolve the bearing better\n"
    "<<<<<<< SEARCH\n"
    "      - {type: SectorRadar, sectors: 5,\n"
    "=======\n"
    "      - {type: SectorRadar, sectors: 7,\n"
    ">>>>>>> REPLACE\n";

inline const std::string kMisses =
    "NAME: sector9\nDESCRIPTION: more sectors\n"
    "<<<<<<< SEARCH\n      sectors: 99\n=======\n      sectors: 9\n>>>>>>> REPLACE\n";

inline const std::string kInvalid =
    "NAME: negative\nDESCRIPTION: broken\n"
    "<<<<<<< SEARCH\nsectors: 5\n=======\nsectors: -3\n>>>>>>> REPLACE\n";

// every regular file under `dir` that contains `needle`.
inline std::vector<fs::path> FilesContaining(const fs::path& dir, const std::string& needle) {
  std::vector<fs::path> hits;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file() && ReadFile(e.path()).find(needle) != std::string::npos) {
      hits.push_back(e.path());
    }
  }
  return hits;
}

}  // namespace lemca::jobs::llm_testing
