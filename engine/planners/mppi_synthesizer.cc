#include "engine/planners/mppi_synthesizer.h"

#include <yaml-cpp/yaml.h>

#include <chrono>

#include "engine/core/atomic_file.h"
#include "engine/core/check.h"
#include "engine/core/yaml_io.h"
#include "engine/planners/mppi_controller.h"

namespace lemca::planners {
namespace {

constexpr const char* kFormat = "lemca-mppi-controller";
constexpr int kVersion = 2;  // 2: C_ctrl a mean over knots, reaching ends a rollout

const MppiTask& PlannerTask(const TaskHandle& task) {
  LEMCA_CHECK(task.info != nullptr && task.env != nullptr, "mppi synthesizer without a runtime");
  const auto* planner = dynamic_cast<const MppiTask*>(task.env);
  if (planner == nullptr) {
    throw Error("task '" + std::string(task.info->name()) +
                "' has no MPPI planning model; the mppi synthesizer drives clutter-nav");
  }
  return *planner;
}

double Planner(const Mode& mode, const char* name) { return mode.planner->numbers.at(name); }

// MPPI has no settings of its own yet: every planner setting is a mode's, in the design.
class MppiOptions : public SynthesizerOptions {
 public:
  std::vector<std::pair<std::string, std::string>> Entries() const override { return {}; }
  std::vector<std::pair<std::string, std::string>> JobConfig(std::optional<double>) const override {
    return {};
  }
};

}  // namespace

std::vector<MppiSettings> DesignSettings(const TaskInfo& info, const Design& design) {
  std::vector<MppiSettings> settings;
  for (const Mode& mode : design.modes) {
    LEMCA_CHECK(mode.planner.has_value(), "validated mode without a planner");
    MppiSettings s;
    s.n_samples = static_cast<int>(Planner(mode, "n_samples"));
    s.n_iters = static_cast<int>(Planner(mode, "n_iters"));
    s.horizon = Planner(mode, "horizon");
    s.period = static_cast<int>(Planner(mode, "period"));
    settings.push_back(s);
  }
  return settings;
}

std::shared_ptr<const SynthesizerOptions> MppiSynthesizer::ParseOptions(
    const YAML::Node& block, const YAML::Node& root, const std::string& file,
    const TaskHandle& task) const {
  // the block is there for settings to come; none is known yet, so any key is refused.
  if (!task.synthesizer_defaults.empty()) {
    const std::string where = "mppi defaults of task " + std::string(task.info->name());
    CheckKeys(ParseYaml(task.synthesizer_defaults, where), where, {}, {}, "mppi");
  }
  if (block.IsDefined() && !block.IsNull()) CheckKeys(block, file, {}, {}, "mppi");
  return std::make_shared<MppiOptions>();
}

SynthesisResult MppiSynthesizer::Synthesize(const TaskHandle& task, const Design& design,
                                            const SynthesisOptions& options,
                                            const std::filesystem::path& out_dir) const {
  const auto start = std::chrono::steady_clock::now();
  PlannerTask(task);
  const std::vector<MppiSettings> settings = DesignSettings(*task.info, design);

  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "format" << YAML::Value << kFormat;
  out << YAML::Key << "version" << YAML::Value << kVersion;
  out << YAML::Key << "task" << YAML::Value << std::string(task.info->name());
  const std::vector<std::string> known = task.info->cost_structures();
  const std::string cost_structure = !options.cost_structure.empty() ? options.cost_structure
                                     : known.empty()                 ? std::string()
                                                                     : known.front();
  out << YAML::Key << "cost_structure" << YAML::Value << cost_structure;
  out << YAML::Key << "seed" << YAML::Value << options.seed;
  out << YAML::Key << "modes" << YAML::Value << YAML::BeginSeq;
  for (size_t m = 0; m < settings.size(); ++m) {
    const MppiSettings& s = settings[m];
    out << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "name" << YAML::Value << design.modes[m].name;
    out << YAML::Key << "n_samples" << YAML::Value << s.n_samples;
    out << YAML::Key << "n_iters" << YAML::Value << s.n_iters;
    out << YAML::Key << "horizon" << YAML::Value << FormatNumber(s.horizon);
    out << YAML::Key << "period" << YAML::Value << s.period;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "constants" << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "knots" << YAML::Value << kKnots;
  out << YAML::Key << "sigma_start" << YAML::Value << kSigmaStart;
  out << YAML::Key << "sigma_end" << YAML::Value << kSigmaEnd;
  out << YAML::Key << "lambda" << YAML::Value << kLambda;
  out << YAML::Key << "w_hit" << YAML::Value << kWeightHit;
  out << YAML::Key << "w_soft" << YAML::Value << kWeightSoft;
  out << YAML::Key << "w_goal" << YAML::Value << kWeightGoal;
  out << YAML::Key << "w_prog" << YAML::Value << kWeightProgress;
  out << YAML::Key << "w_ctrl" << YAML::Value << kWeightControl;
  out << YAML::Key << "ctrl" << YAML::Value << "mean over knots";
  out << YAML::Key << "reach_ends_rollout" << YAML::Value << true;
  out << YAML::Key << "eta" << YAML::Value << kSoftEta;
  out << YAML::EndMap;
  out << YAML::EndMap;

  std::filesystem::create_directories(out_dir);
  WriteFileAtomic(out_dir / kControllerFile, std::string(out.c_str()) + "\n");
  SynthesisResult result;
  result.out = out_dir;
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

LoadedController MppiSynthesizer::Load(const TaskHandle& task, const Design& design,
                                       const std::filesystem::path& dir,
                                       const SynthesizerOptions*) const {
  // the runtime may not be built yet (the artifact is checked first): the controller then
  // binds to the BatchEnv's task at its first Reset.
  if (task.env != nullptr) PlannerTask(task);
  const std::filesystem::path path = dir / kControllerFile;
  const std::string file = path.string();
  if (!std::filesystem::exists(path)) {
    throw Error(file + ": missing (synthesize the design first)");
  }
  const YAML::Node root = LoadYamlFile(path);
  CheckKeys(root, file, {"format", "version", "task", "cost_structure", "seed", "modes"},
            {"constants"});
  if (ReadString(root["format"], file, "format") != kFormat) {
    FailAt(file, root["format"], std::string("format: not a ") + kFormat + " file");
  }
  ReadInt(root["version"], file, "version", kVersion, kVersion);
  if (ReadString(root["task"], file, "task") != task.info->name()) {
    FailAt(file, root["task"],
           "task: written for another task than '" + std::string(task.info->name()) + "'");
  }
  const std::string cost_structure = ReadString(root["cost_structure"], file, "cost_structure");
  const uint64_t seed = static_cast<uint64_t>(ReadInt(root["seed"], file, "seed", 0));
  const YAML::Node modes = root["modes"];
  RequireSequence(modes, file, "modes");

  // the controller must be the one of design.yaml, mode by mode.
  const std::vector<MppiSettings> expected = DesignSettings(*task.info, design);
  if (modes.size() != expected.size()) {
    FailAt(file, modes,
           "modes: " + std::to_string(modes.size()) + " modes, design.yaml has " +
               std::to_string(expected.size()) + "; synthesize again");
  }
  std::vector<MppiSettings> settings;
  for (size_t m = 0; m < modes.size(); ++m) {
    const YAML::Node node = modes[m];
    const std::string what = "modes[" + std::to_string(m) + "]";
    CheckKeys(node, file, {"name", "n_samples", "n_iters", "horizon", "period"}, {}, what);
    MppiSettings s;
    const std::string name = ReadString(node["name"], file, what + ".name");
    s.n_samples = static_cast<int>(ReadInt(node["n_samples"], file, what + ".n_samples", 1));
    s.n_iters = static_cast<int>(ReadInt(node["n_iters"], file, what + ".n_iters", 1));
    s.horizon = ReadDouble(node["horizon"], file, what + ".horizon", 1e-9);
    s.period = static_cast<int>(ReadInt(node["period"], file, what + ".period", 1));
    const MppiSettings& e = expected[m];
    if (name != design.modes[m].name || s.n_samples != e.n_samples || s.n_iters != e.n_iters ||
        s.horizon != e.horizon || s.period != e.period) {
      FailAt(file, node,
             what + ": mode '" + name + "' differs from mode '" + design.modes[m].name +
                 "' of design.yaml; synthesize again");
    }
    settings.push_back(s);
  }
  LoadedController loaded;
  loaded.design = design;
  loaded.cost_structure = cost_structure;
  loaded.controller = std::make_unique<MppiController>(design, settings, seed);
  return loaded;
}

}  // namespace lemca::planners
