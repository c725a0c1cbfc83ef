// BO-MSC runs (`lemca bo`): BayesOpt over a template's free parameters, every candidate a
// design of the run trained and evaluated by the same stages, budget and executor as the
// GA's (jobs/stages, jobs/scheduler). A BO run is a run folder whose generation g is BO
// round g: gen_NNN/plan.yaml lists the round's candidates (objective `bo`),
// gen_NNN/bo_state.yaml holds what the optimiser saw and chose, gen_NNN/designs/<id>/ the
// usual design artifacts. The settings are frozen in bo.yaml and the template's text in
// bo_template.yaml at the first use; a killed run resumes where it stopped (jobs are
// fingerprinted as in a generation).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "jobs/bo/optimizer.h"
#include "jobs/bo/template.h"
#include "jobs/generation.h"
#include "jobs/scheduler/job.h"
#include "jobs/stages/stage.h"

namespace lemca::jobs::bo {

struct BoSettings {
  std::string template_name;  // T1 (or the template file as given)
  int rounds = 20;
  int per_round = 3;
};

// the files of a BO run
inline fs::path SettingsFile(const RunTree& tree) { return tree.run() / "bo.yaml"; }
inline fs::path TemplateCopy(const RunTree& tree) { return tree.run() / "bo_template.yaml"; }
inline fs::path StateFile(const RunTree& tree, int round) {
  return tree.gen(round) / "bo_state.yaml";
}
bool IsBoRun(const FileSystem& fs, const RunTree& tree);

std::string SaveSettings(const BoSettings& s);
BoSettings ParseSettings(const std::string& text, const std::string& file);

// What a round's state file holds.
struct RoundState {
  std::string template_name;
  std::string template_hash;
  double target = 0.0;
  int round = 0;
  std::vector<Observation> observations;  // every candidate of the earlier rounds
  RoundPlan plan;
};
std::string SaveState(const RoundState& s, const Template& t);
// Strict; a state from another template (name or text) is an error naming both.
RoundState ParseState(const std::string& text, const std::string& file, const Template& expected);

// The select stage of a BO run: plans round c.generation (plan.yaml + bo_state.yaml) from
// every earlier round's results. Its inputs: the template copy, the settings, every earlier
// candidate's design, validation and metrics.
JobSpec RoundSpec(const StageContext& c);
BodyResult PlanRound(const StageContext& c);

// The propose stage of a BO run: design.yaml of candidate c.design from the round's state.
void ProposeCandidate(const StageContext& c, std::vector<fs::path>* inputs);  // Spec inputs
BodyResult WriteCandidate(const StageContext& c);

// The select and propose steps above as the round planner of a BO run's StageContext.
const RoundPlanner& Planner();

struct BoOptions {
  fs::path run_dir;
  std::string template_name;  // T1..T4 or a file
  double target = 300.0;
  int rounds = 20;
  int per_round = 3;
  std::string budget;                   // "" = the config's
  std::optional<fs::path> config_file;  // the base run config (default.yaml)
  std::string executor;                 // "" = the config's
  fs::path lemca_binary;
  bool progress = true;
};

// Runs rounds 0..rounds-1 as needed (done ones are skipped) through the driver loop
// (jobs/generation.h, RunRounds; round r is generation r of the run); throws lemca::Error
// listing the jobs that did not finish.
std::vector<GenerationOutcome> RunBo(const BoOptions& options);

// best feasible R after each evaluation, in evaluation order (round, then plan order); a
// non-finite value while nothing is feasible.
std::vector<double> BestFeasibleCurve(const std::vector<DesignResult>& designs, double target);

}  // namespace lemca::jobs::bo
