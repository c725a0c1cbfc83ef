#include "jobs/synthesis.h"

#include "engine/core/check.h"
#include "engine/design/validate.h"
#include "engine/planners/mppi_synthesizer.h"
#include "engine/rl/msc_synthesizer.h"
#include "engine/rl/policy.h"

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

}  // namespace

const Synthesizer& SynthesizerFor(std::string_view kind) {
  std::string built;
  for (const Synthesizer* s : Synthesizers()) {
    if (s->kind() == kind) return *s;
    built += (built.empty() ? "" : ", ") + std::string(s->kind());
  }
  throw Error("no synthesizer of kind '" + std::string(kind) + "' is built (built: " + built + ")");
}

const Synthesizer& SynthesizerOf(const TaskEntry& task) { return SynthesizerFor(task.synthesizer); }

SynthesisResult SynthesizeDesign(const fs::path& design_file, const SynthesisOptions& options,
                                 const fs::path& out_dir) {
  const Design design = LoadAndValidate(design_file, Lookup);
  const TaskEntry& entry = GetTask(design.task);
  const std::unique_ptr<TaskEnv> env = entry.MakeEnv();
  return SynthesizerOf(entry).Synthesize(HandleOf(entry, *env), design, options, out_dir);
}

SynthesisResult SynthesizeOracle(std::string_view task, const fs::path& out_dir,
                                 const SynthesisOptions& options) {
  const TaskEntry& entry = GetTask(task);
  if (entry.synthesizer != kMscPpo) {
    throw Error("task '" + std::string(task) + "' has no trained oracle (its controllers are " +
                std::string(entry.synthesizer) + ")");
  }
  const std::unique_ptr<TaskEnv> env = entry.MakeEnv();
  SynthesisOptions o = options;
  o.oracle = true;
  return SynthesizerOf(entry).Synthesize(HandleOf(entry, *env), rl::OracleDesign(*entry.info), o,
                                         out_dir);
}

io::MetricsSummary EvaluateDesign(const fs::path& dir, const eval::EvaluationOptions& options) {
  eval::CheckEpisodes(options.episodes);
  if (!fs::exists(dir / "design.yaml")) {
    throw Error(dir.string() +
                ": no design.yaml (not a folder written by lemca synthesize or lemca oracle)");
  }
  const Validation v = ValidateDesignFile(dir / "design.yaml", Lookup);
  if (!v.ok()) throw Error(v.Message());
  const TaskEntry& entry = GetTask(v.design.task);
  // the artifact first (a checkpoint of another task is named before any runtime is built).
  LoadedController controller =
      SynthesizerOf(entry).Load({entry.info, nullptr, entry.dir()}, v.design, dir);
  const std::unique_ptr<TaskEnv> env = entry.MakeEnv();
  std::string wanted = options.monitor_input;
  if (wanted == "task") wanted = rl::MonitorInputName(env->monitor_input());
  if (!wanted.empty() && !controller.monitor_input.empty() && controller.monitor_input != wanted) {
    throw Error((dir / SynthesizerOf(entry).outputs().back()).string() +
                ": its monitors were trained on the " + controller.monitor_input +
                " input, but this evaluation asks for " + wanted + " monitors");
  }
  const TaskHandle handle = HandleOf(entry, *env);
  return eval::Evaluate(handle, &controller, dir, options,
                        eval::LoadOracleReference(entry.oracle_file()));
}

}  // namespace lemca::jobs
