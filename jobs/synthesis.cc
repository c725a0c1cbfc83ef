#include "jobs/synthesis.h"

#include <yaml-cpp/yaml.h>

#include "engine/core/atomic_file.h"
#include "engine/core/check.h"
#include "engine/design/design_yaml.h"
#include "engine/design/validate.h"
#include "engine/planners/mppi_synthesizer.h"
#include "engine/rl/msc_synthesizer.h"

namespace lemca::jobs {
namespace {

namespace fs = std::filesystem;

const TaskInfo& Lookup(std::string_view name) { return GetTaskInfo(name); }

// every synthesizer kind built, in registry-kind order.
const std::vector<const Synthesizer*>& Synthesizers() {
  static const rl::MscSynthesizer msc;
  static const planners::MppiSynthesizer mppi;
  static const std::vector<const Synthesizer*> all = {&msc, &mppi};
  return all;
}

// the canonical design beside its results.
void WriteDesignCopy(const Design& design, const fs::path& out_dir) {
  fs::create_directories(out_dir);
  WriteFileAtomic(out_dir / "design.yaml", SaveDesign(design, &GetTaskInfo(design.task)));
}

}  // namespace

const Synthesizer& SynthesizerFor(std::string_view kind) {
  for (const Synthesizer* s : Synthesizers()) {
    if (s->kind() == kind) return *s;
  }
  std::string built;
  for (const std::string& k : SynthesizerKinds()) built += (built.empty() ? "" : ", ") + k;
  throw Error("no synthesizer of kind '" + std::string(kind) + "' is built (built: " + built + ")");
}

const Synthesizer& SynthesizerOf(const TaskEntry& task) { return SynthesizerFor(task.synthesizer); }

std::vector<std::string> SynthesizerKinds() {
  std::vector<std::string> kinds;
  for (const Synthesizer* s : Synthesizers()) kinds.emplace_back(s->kind());
  return kinds;
}

std::shared_ptr<const SynthesizerOptions> CommandLineOptions(std::string_view task,
                                                             const YAML::Node& block,
                                                             const std::string& origin) {
  const TaskEntry& entry = GetTask(task);
  return SynthesizerOf(entry).ParseOptions(block, YAML::Node(), origin, entry.Handle());
}

SynthesisResult Synthesize(const Design& design, const SynthesisOptions& options,
                           const fs::path& out_dir) {
  const TaskEntry& entry = GetTask(design.task);
  const std::unique_ptr<TaskEnv> env = entry.MakeEnv();
  return SynthesizerOf(entry).Synthesize(HandleOf(entry, *env), design, options, out_dir);
}

SynthesisResult SynthesizeDesign(const fs::path& design_file, const SynthesisOptions& options,
                                 const fs::path& out_dir) {
  const Design design = LoadAndValidate(design_file, Lookup);
  WriteDesignCopy(design, out_dir);
  return Synthesize(design, options, out_dir);
}

SynthesisResult SynthesizeOracle(std::string_view task, const fs::path& out_dir,
                                 const SynthesisOptions& options) {
  const TaskEntry& entry = GetTask(task);
  const Synthesizer& synthesizer = SynthesizerOf(entry);
  const std::optional<Design> design = synthesizer.OracleDesign(*entry.info);
  if (!design) {
    throw Error("task '" + std::string(task) + "' has no trained oracle (its controllers are " +
                std::string(entry.synthesizer) + ")");
  }
  const std::unique_ptr<TaskEnv> env = entry.MakeEnv();
  SynthesisOptions o = options;
  o.oracle = true;
  WriteDesignCopy(*design, out_dir);
  return synthesizer.Synthesize(HandleOf(entry, *env), *design, o, out_dir);
}

LoadedDesign LoadDesign(const fs::path& dir, const eval::EvaluationOptions& options,
                        const SynthesizerOptions* expected) {
  eval::CheckEpisodes(options.episodes);
  if (!fs::exists(dir / "design.yaml")) {
    throw Error(dir.string() +
                ": no design.yaml (not a folder written by lemca synthesize or lemca oracle)");
  }
  const Validation v = ValidateDesignFile(dir / "design.yaml", Lookup);
  if (!v.ok()) throw Error(v.Message());
  LoadedDesign loaded;
  loaded.entry = &GetTask(v.design.task);
  const TaskEntry& entry = *loaded.entry;
  // the artifact first (a checkpoint of another task is named before any runtime is built).
  loaded.controller = SynthesizerOf(entry).Load(entry.Handle(), v.design, dir, expected);
  loaded.env = entry.MakeEnv();
  return loaded;
}

io::MetricsSummary EvaluateDesign(const fs::path& dir, const eval::EvaluationOptions& options,
                                  const SynthesizerOptions* expected) {
  LoadedDesign loaded = LoadDesign(dir, options, expected);
  return eval::Evaluate(loaded.handle(), &loaded.controller, dir, options,
                        eval::LoadOracleReference(loaded.entry->oracle_file()));
}

}  // namespace lemca::jobs
