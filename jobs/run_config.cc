#include "jobs/run_config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <map>

#include "engine/core/atomic_file.h"
#include "engine/core/check.h"
#include "engine/core/spellcheck.h"
#include "engine/core/yaml_io.h"
#include "engine/design/limits.h"
#include "jobs/synthesis.h"
#include "tasks/task_registry.h"

namespace lemca::jobs {

const std::vector<std::string> kVariants = {"ga+log", "ga", "refine-best+log", "refine-latest+log",
                                            "single-chat"};
const std::vector<std::string> kDesigners = {"auto", "offline", "llm"};

namespace {

namespace fs = std::filesystem;

// "" when `file`, relative to the task folder `dir`, stays inside it with symlinks followed;
// else why not (a seed is copied into the run and shown in its report: never a file from
// elsewhere).
std::string LeavesTaskDir(const fs::path& dir, const fs::path& file) {
  if (file.is_absolute()) return "is an absolute path; name a file inside the task folder";
  for (const fs::path& part : file) {
    if (part == "..") return "leaves the task folder ('..'); name a file inside it";
  }
  std::error_code ec;
  const fs::path root = fs::weakly_canonical(dir, ec);
  const fs::path target = fs::weakly_canonical(dir / file, ec);
  if (ec) return "cannot be resolved (" + ec.message() + ")";
  const auto [end, _] = std::mismatch(root.begin(), root.end(), target.begin(), target.end());
  if (end != root.end()) return "is a symlink that leads out of the task folder";
  return "";
}

// a string key that must be one of `known`.
std::string ReadChoice(const YAML::Node& node, const std::string& file, std::string_view what,
                       const std::vector<std::string>& known) {
  const std::string value = ReadString(node, file, what);
  if (std::find(known.begin(), known.end(), value) == known.end()) {
    FailAt(file, node, std::string(what) + ": " + UnknownName("value", value, known));
  }
  return value;
}

int ReadIntIn(const YAML::Node& node, const std::string& file, std::string_view what, int64_t lo,
              int64_t hi) {
  return static_cast<int>(ReadInt(node, file, what, lo, hi));
}

void ParseGa(const YAML::Node& node, const std::string& file, GaParams* ga) {
  CheckKeys(
      node, file, {},
      {"population", "offspring", "tournament", "inspirations", "explore", "validation_retries"},
      "ga");
  if (node["population"])
    ga->population = ReadIntIn(node["population"], file, "ga.population", 1, 10000);
  if (node["offspring"])
    ga->offspring = ReadIntIn(node["offspring"], file, "ga.offspring", 1, 1000);
  if (node["tournament"])
    ga->tournament = ReadIntIn(node["tournament"], file, "ga.tournament", 1, 10000);
  if (node["inspirations"]) {
    ga->inspirations = ReadIntIn(node["inspirations"], file, "ga.inspirations", 0, 100);
  }
  if (node["explore"]) ga->explore = ReadDouble(node["explore"], file, "ga.explore", 0.0, 1.0);
  if (node["validation_retries"]) {
    ga->validation_retries =
        ReadIntIn(node["validation_retries"], file, "ga.validation_retries", 0, 10);
  }
  if (ga->offspring > ga->population) {
    FailAt(file, node["offspring"],
           "ga.offspring (" + std::to_string(ga->offspring) + ") must not exceed ga.population (" +
               std::to_string(ga->population) + ")");
  }
}

void ParseExecutor(const YAML::Node& node, const std::string& file, ExecutorParams* ex) {
  CheckKeys(node, file, {}, {"kind", "max_parallel", "slurm"}, "executor");
  if (node["kind"]) ex->kind = ReadChoice(node["kind"], file, "executor.kind", {"local", "slurm"});
  if (node["max_parallel"]) {
    ex->max_parallel = ReadIntIn(node["max_parallel"], file, "executor.max_parallel", 0, 4096);
  }
  if (const YAML::Node s = node["slurm"]) {
    CheckKeys(s, file, {}, {"partition", "cpus_per_task", "mem", "time", "extra"},
              "executor.slurm");
    if (s["partition"])
      ex->slurm.partition = ReadString(s["partition"], file, "executor.slurm.partition");
    if (s["cpus_per_task"]) {
      ex->slurm.cpus_per_task =
          ReadIntIn(s["cpus_per_task"], file, "executor.slurm.cpus_per_task", 1, 1024);
    }
    if (s["mem"]) ex->slurm.mem = ReadString(s["mem"], file, "executor.slurm.mem");
    if (s["time"]) ex->slurm.time = ReadString(s["time"], file, "executor.slurm.time");
    if (const YAML::Node extra = s["extra"]) {
      RequireSequence(extra, file, "executor.slurm.extra");
      for (const auto& e : extra)
        ex->slurm.extra.push_back(ReadString(e, file, "executor.slurm.extra"));
    }
  }
}

std::string Quote(const std::string& s) { return YAML::Dump(YAML::Node(s)); }

}  // namespace

RunConfig ParseRunConfig(std::string_view text, const std::string& path) {
  const YAML::Node root = ParseYaml(text, path, YamlLimits{1 << 16, 8, 2000});
  if (!root.IsDefined() || root.IsNull()) throw Error(path + ": empty run config");
  // after the synthesizer blocks, budget and synthesis: msc-ppo's settings as spelled before
  // its block (msc_options.h).
  std::vector<std::string> optional = {"cost_structure", "designer", "variant"};
  for (const std::string& kind : SynthesizerKinds()) optional.push_back(kind);
  for (const char* key :
       {"generations", "seed", "ga", "evaluation", "seeds", "executor", "budget", "synthesis"}) {
    optional.emplace_back(key);
  }
  CheckKeys(root, path, {"task", "target"}, optional);
  RunConfig c;
  c.source = path;

  // task and the names that depend on it.
  c.task = ReadString(root["task"], path, "task");
  const TaskInfo* task = FindTaskInfo(c.task);
  if (!task) FailAt(path, root["task"], "task: " + UnknownName("task", c.task, TaskNames()));
  const std::vector<std::string> structures = task->cost_structures();
  c.cost_structure = root["cost_structure"]
                         ? ReadChoice(root["cost_structure"], path, "cost_structure", structures)
                         : structures.front();
  c.target = ReadDouble(root["target"], path, "target", 0.0, 1e12);
  if (root["designer"]) c.designer = ReadChoice(root["designer"], path, "designer", kDesigners);
  if (root["variant"]) c.variant = ReadChoice(root["variant"], path, "variant", kVariants);
  // the synthesizer's own block, parsed by its kind (which also reads its older spelling at
  // the top level: msc-ppo's `budget:` and `synthesis:`); another kind's block is an error.
  const std::string kind(GetTask(c.task).synthesizer);
  for (const std::string& other : SynthesizerKinds()) {
    if (other != kind && root[other]) {
      FailAt(path, root[other],
             other + ": task " + c.task + " is synthesized by " + kind +
                 ", whose options block is `" + kind + ":`");
    }
  }
  c.synthesizer =
      SynthesizerOf(GetTask(c.task)).ParseOptions(root[kind], root, path, GetTask(c.task).Handle());
  if (root["generations"])
    c.generations = ReadIntIn(root["generations"], path, "generations", 0, 999);
  if (root["seed"]) c.seed = static_cast<uint64_t>(ReadInt(root["seed"], path, "seed", 0));
  if (root["ga"]) ParseGa(root["ga"], path, &c.ga);
  if (const YAML::Node e = root["evaluation"]) {
    CheckKeys(e, path, {}, {"episodes", "seed", "stop_early"}, "evaluation");
    if (e["episodes"]) {
      // the evaluation limits of engine/design/limits.h, checked now: an evaluation past them
      // would fail every design, a fault of the config recorded as verdicts on the designs.
      c.eval_episodes = ReadIntIn(e["episodes"], path, "evaluation.episodes", 1, kMaxEvalEpisodes);
      const int64_t steps = int64_t{c.eval_episodes} * task->horizon();
      if (steps > kMaxEvalSteps) {
        FailAt(path, e["episodes"],
               "evaluation.episodes: " + std::to_string(c.eval_episodes) + " episodes of " +
                   std::to_string(task->horizon()) + " steps (task " + c.task + ") are " +
                   std::to_string(steps) + " steps, more than the limit of " +
                   std::to_string(kMaxEvalSteps) + " per evaluation; use at most " +
                   std::to_string(kMaxEvalSteps / task->horizon()) + " episodes");
      }
    }
    if (e["seed"])
      c.eval_seed = static_cast<uint64_t>(ReadInt(e["seed"], path, "evaluation.seed", 0));
    if (const YAML::Node s = e["stop_early"]) {
      CheckKeys(s, path, {"confidence", "look"}, {}, "evaluation.stop_early");
      eval::StopRule rule;
      rule.confidence = ReadDouble(s["confidence"], path, "evaluation.stop_early.confidence",
                                   eval::kMinConfidence, eval::kMaxConfidence);
      rule.look = ReadIntIn(s["look"], path, "evaluation.stop_early.look", 1, c.eval_episodes);
      c.stop_early = rule;
    }
  }
  if (const YAML::Node seeds = root["seeds"]) {
    RequireSequence(seeds, path, "seeds");
    for (const auto& s : seeds) {
      const std::string file = ReadString(s, path, "seeds");
      if (const std::string why = LeavesTaskDir(TaskDir(c.task), file); !why.empty()) {
        FailAt(path, s, "seeds: '" + file + "' " + why);
      }
      if (!std::filesystem::is_regular_file(std::filesystem::path(TaskDir(c.task)) / file)) {
        FailAt(path, s, "seeds: no seed design '" + file + "' in " + TaskDir(c.task));
      }
      c.seeds.push_back(file);
    }
  }
  if (root["executor"]) ParseExecutor(root["executor"], path, &c.executor);
  return c;
}

RunConfig LoadRunConfig(const std::filesystem::path& path) {
  return ParseRunConfig(ReadFile(path), path.string());
}

std::string StopEarlyText(const RunConfig& c) {
  if (!c.stop_early) return "off";
  return "{confidence: " + FormatNumber(c.stop_early->confidence) +
         ", look: " + std::to_string(c.stop_early->look) + "}";
}

std::vector<std::pair<std::string, std::string>> FlattenRunConfig(const RunConfig& c,
                                                                  bool with_executor) {
  auto num = [](double v) { return FormatNumber(v); };
  std::vector<std::pair<std::string, std::string>> out = {
      {"task", c.task},          {"cost_structure", c.cost_structure},
      {"target", num(c.target)}, {"designer", c.designer},
      {"variant", c.variant},
  };
  const std::string kind(GetTask(c.task).synthesizer);
  for (const auto& [key, value] : SynthesizerOptionsOf(c)->Entries()) {
    out.emplace_back(kind + "." + key, value);
  }
  const std::vector<std::pair<std::string, std::string>> rest = {
      {"generations", std::to_string(c.generations)},
      {"seed", std::to_string(c.seed)},
      {"ga.population", std::to_string(c.ga.population)},
      {"ga.offspring", std::to_string(c.ga.offspring)},
      {"ga.tournament", std::to_string(c.ga.tournament)},
      {"ga.inspirations", std::to_string(c.ga.inspirations)},
      {"ga.explore", num(c.ga.explore)},
      {"ga.validation_retries", std::to_string(c.ga.validation_retries)},
      {"evaluation.episodes", std::to_string(c.eval_episodes)},
      {"evaluation.seed", std::to_string(c.eval_seed)},
      {"evaluation.stop_early", StopEarlyText(c)},
  };
  out.insert(out.end(), rest.begin(), rest.end());
  std::string seeds = "[";
  for (size_t i = 0; i < c.seeds.size(); ++i) seeds += (i ? ", " : "") + c.seeds[i];
  out.emplace_back("seeds", seeds + "]");
  if (with_executor) {
    out.emplace_back("executor.kind", c.executor.kind);
    out.emplace_back("executor.max_parallel", std::to_string(c.executor.max_parallel));
  }
  return out;
}

std::string SaveRunConfig(const RunConfig& c) {
  std::string y;
  y += "# frozen run config: the settings every stage of this run was computed with.\n";
  y += "task: " + c.task + "\n";
  y += "cost_structure: " + c.cost_structure + "\n";
  y += "target: " + FormatNumber(c.target) + "\n";
  y += "designer: " + c.designer + "\n";
  y += "variant: " + Quote(c.variant) + "\n";
  y += std::string(GetTask(c.task).synthesizer) + ": {";
  const auto entries = SynthesizerOptionsOf(c)->Entries();
  for (size_t i = 0; i < entries.size(); ++i) {
    y += (i ? ", " : "") + entries[i].first + ": " + entries[i].second;
  }
  y += "}\n";
  y += "generations: " + std::to_string(c.generations) + "\n";
  y += "seed: " + std::to_string(c.seed) + "\n";
  y += "ga: {population: " + std::to_string(c.ga.population) +
       ", offspring: " + std::to_string(c.ga.offspring) +
       ", tournament: " + std::to_string(c.ga.tournament) +
       ", inspirations: " + std::to_string(c.ga.inspirations) +
       ", explore: " + FormatNumber(c.ga.explore) +
       ", validation_retries: " + std::to_string(c.ga.validation_retries) + "}\n";
  y += "evaluation: {episodes: " + std::to_string(c.eval_episodes) +
       ", seed: " + std::to_string(c.eval_seed);
  if (c.stop_early) y += ", stop_early: " + StopEarlyText(c);
  y += "}\n";
  y += "seeds: [";
  for (size_t i = 0; i < c.seeds.size(); ++i) y += (i ? ", " : "") + Quote(c.seeds[i]);
  y += "]\n";
  y += "executor:\n  kind: " + c.executor.kind +
       "\n  max_parallel: " + std::to_string(c.executor.max_parallel) + "\n  slurm:\n";
  y += "    partition: " + Quote(c.executor.slurm.partition) + "\n";
  y += "    cpus_per_task: " + std::to_string(c.executor.slurm.cpus_per_task) + "\n";
  y += "    mem: " + Quote(c.executor.slurm.mem) + "\n";
  y += "    time: " + Quote(c.executor.slurm.time) + "\n";
  y += "    extra: [";
  for (size_t i = 0; i < c.executor.slurm.extra.size(); ++i) {
    y += (i ? ", " : "") + Quote(c.executor.slurm.extra[i]);
  }
  y += "]\n";
  return y;
}

std::vector<std::string> DiffRunConfigs(const RunConfig& frozen, const RunConfig& given) {
  const auto a = FlattenRunConfig(frozen, false);
  const auto b = FlattenRunConfig(given, false);
  std::vector<std::string> diffs;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].second != b[i].second) {
      diffs.push_back(a[i].first + ": " + a[i].second + " (frozen) != " + b[i].second + " (given)");
    }
  }
  return diffs;
}

std::vector<std::filesystem::path> SeedFiles(const RunConfig& c) {
  const std::filesystem::path dir = TaskDir(c.task);
  std::vector<std::filesystem::path> files;
  if (!c.seeds.empty()) {
    for (const auto& s : c.seeds) files.push_back(dir / s);
    return files;
  }
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir / "seeds", ec)) {
    if (e.path().extension() != ".yaml") continue;
    const fs::path rel = fs::path("seeds") / e.path().filename();
    if (const std::string why = LeavesTaskDir(dir, rel); !why.empty()) {
      throw Error(e.path().string() + ": seed design " + why);
    }
    files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty())
    throw Error("task " + c.task + " has no seed designs in " + (dir / "seeds").string());
  return files;
}

std::shared_ptr<const SynthesizerOptions> SynthesizerOptionsOf(const RunConfig& c) {
  if (c.synthesizer) return c.synthesizer;
  const TaskEntry& task = GetTask(c.task);
  return SynthesizerOf(task).ParseOptions(YAML::Node(), YAML::Node(), c.source, task.Handle());
}

std::optional<std::string> SynthesizerSetting(const RunConfig& c, const std::string& key) {
  for (const auto& [k, value] : SynthesizerOptionsOf(c)->Entries()) {
    if (k == key) return value;
  }
  return std::nullopt;
}

void SetSynthesizerSetting(RunConfig* c, const std::string& key, const std::string& value,
                           const std::string& origin) {
  YAML::Node block(YAML::NodeType::Map);
  for (const auto& [k, v] : SynthesizerOptionsOf(*c)->Entries()) block[k] = YAML::Load(v);
  block[key] = value;
  // the block as text, so that the kind's messages name a line of it.
  const YAML::Node parsed = ParseYaml(YAML::Dump(block), origin);
  const TaskEntry& task = GetTask(c->task);
  c->synthesizer = SynthesizerOf(task).ParseOptions(parsed, YAML::Node(), origin, task.Handle());
}

}  // namespace lemca::jobs
