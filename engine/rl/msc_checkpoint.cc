#include "engine/rl/msc_checkpoint.h"

#include "engine/core/check.h"
#include "engine/core/hash.h"
#include "engine/design/design_yaml.h"
#include "engine/design/task_info.h"

namespace lemca::rl {
namespace {

std::string Source(const io::Checkpoint& c) {
  return c.source.empty() ? std::string("checkpoint") : c.source;
}

std::vector<int64_t> LayerSizes(const nn::Mlp& net) {
  std::vector<int64_t> sizes = {net.config().in};
  for (int i = 0; i < net.config().depth; ++i) sizes.push_back(net.config().hidden);
  sizes.push_back(net.config().out);
  return sizes;
}

void PutNet(io::Checkpoint* c, const std::string& key, const nn::Mlp& net) {
  c->buffers[key].assign(net.params().begin(), net.params().end());
  c->int_lists[ckpt::LayerSizes(key)] = LayerSizes(net);
}

// "8-16-16-2 (452 parameters)".
std::string ShapeText(const std::vector<int64_t>& sizes, size_t params) {
  std::string text;
  for (size_t i = 0; i < sizes.size(); ++i) text += (i ? "-" : "") + std::to_string(sizes[i]);
  return text + " (" + std::to_string(params) + " parameters)";
}

void GetNet(const io::Checkpoint& c, const std::string& key, nn::Mlp* net) {
  const auto& sizes = c.IntList(ckpt::LayerSizes(key));
  const auto& params = c.Buffer(key);
  // say what differs: the layer sizes (which layer), or the parameter count of equal layers.
  const std::vector<int64_t> want = LayerSizes(*net);
  if (sizes != want) {
    std::string which;
    if (sizes.size() != want.size()) {
      which = std::to_string(sizes.size()) + " layer sizes where this network has " +
              std::to_string(want.size());
    } else {
      for (size_t i = 0; i < sizes.size(); ++i) {
        if (sizes[i] == want[i]) continue;
        const std::string name = i == 0                  ? "input"
                                 : i + 1 == sizes.size() ? "output"
                                                         : "hidden layer " + std::to_string(i);
        which += (which.empty() ? "" : ", ") + name + " " + std::to_string(sizes[i]) + " vs " +
                 std::to_string(want[i]);
      }
    }
    throw Error(Source(c) + ": " + key + " has layer sizes " + ShapeText(sizes, params.size()) +
                ", the network of this budget and design is " +
                ShapeText(want, static_cast<size_t>(net->num_params())) + " (" + which + ")");
  }
  if (static_cast<int64_t>(params.size()) != net->num_params()) {
    throw Error(Source(c) + ": " + key + " holds " + std::to_string(params.size()) +
                " values, its layer sizes need " +
                ShapeText(sizes, static_cast<size_t>(net->num_params())) +
                " (a damaged checkpoint)");
  }
  std::copy(params.begin(), params.end(), net->params().begin());
}

void PutNorm(io::Checkpoint* c, const std::string& mean, const std::string& var,
             const std::string& count, const nn::RunningNorm& norm) {
  c->double_buffers[mean].assign(norm.mean().begin(), norm.mean().end());
  c->double_buffers[var] = norm.var();
  c->numbers[count] = norm.count();
}

void GetNorm(const io::Checkpoint& c, const std::string& mean, const std::string& var,
             const std::string& count, nn::RunningNorm* norm) {
  const auto& m = c.DoubleBuffer(mean);
  const auto& v = c.DoubleBuffer(var);
  if (static_cast<int>(m.size()) != norm->dim() || static_cast<int>(v.size()) != norm->dim()) {
    throw Error(Source(c) + ": " + mean + " has " + std::to_string(m.size()) +
                " features, expected " + std::to_string(norm->dim()));
  }
  norm->Load(m, v, c.Number(count));
}

constexpr const char* kPerSeed[] = {"seed",      "J_mean",    "J_std", "R_per_step_mean",
                                    "best_iter", "best_stage"};

}  // namespace

std::string DesignFingerprint(const Design& design, const TaskInfo& task) {
  const std::string text =
      "lemca-design-v1\n" + std::string(task.name()) + "\n" + SaveDesign(design, &task);
  return HashHex(text);
}

io::Checkpoint ToCheckpoint(const MscPolicy& policy, const Design& design, const MscMeta& meta) {
  io::Checkpoint c;
  const PolicyShape& shape = policy.shape();
  c.strings[ckpt::kDesignYaml] = meta.design_yaml;
  c.strings[ckpt::kDesignFingerprint] = meta.fingerprint;
  c.strings[ckpt::kConfigYaml] = meta.budget.ToYaml();
  c.strings["/task"] = meta.task;
  c.strings["/budget"] = meta.budget.name;
  c.strings["/cost_structure"] = meta.cost_structure;
  c.integers[ckpt::kSeed] = meta.seed;
  c.integers["/base_seed"] = meta.base_seed;
  c.integers[ckpt::kStage] = meta.stage;
  c.integers[ckpt::kIteration] = meta.iteration;
  c.integers["/oracle"] = meta.oracle ? 1 : 0;
  c.integers["/rl_format_version"] = kRlFormatVersion;
  c.integers["/obs_dim"] = shape.obs_dim;
  c.integers["/act_dim"] = shape.act_dim;
  c.integers["/priv_dim"] = shape.priv_dim;
  c.integers["/num_modes"] = shape.num_modes;
  c.strings["/monitor_input"] = MonitorInputName(shape.monitor_input);
  c.numbers["/J_eval"] = meta.J_eval;

  // networks and statistics, by mode name.
  for (int m = 0; m < shape.num_modes; ++m) {
    const std::string& name = design.modes[m].name;
    PutNet(&c, ckpt::ActorParams(name), policy.actors()[m]);
    if (policy.has_monitors()) PutNet(&c, ckpt::MonitorParams(name), policy.monitors()[m]);
    PutNorm(&c, ckpt::NormalizerMean(name), ckpt::NormalizerVar(name), ckpt::NormalizerCount(name),
            policy.obs_norms()[m]);
  }
  PutNet(&c, ckpt::kCriticParams, policy.critic());
  PutNorm(&c, "/critic/norm_mean", "/critic/norm_var", "/critic/norm_count", policy.priv_norm());
  if (policy.privileged_monitors()) {
    PutNorm(&c, "/monitor_norm/mean", "/monitor_norm/var", "/monitor_norm/count",
            policy.monitor_norm());
  }

  // the per-seed table.
  std::vector<std::vector<double>> cols(6);
  for (const auto& s : meta.per_seed) {
    const io::SeedMetrics& m = s.metrics;
    const double row[6] = {static_cast<double>(m.seed),
                           m.J_mean,
                           m.J_std,
                           m.R_per_step_mean,
                           static_cast<double>(m.best_iter),
                           static_cast<double>(s.best_stage)};
    for (int k = 0; k < 6; ++k) cols[k].push_back(row[k]);
  }
  c.integers["/seeds"] = static_cast<int64_t>(meta.per_seed.size());
  if (!meta.per_seed.empty()) {
    for (int k = 0; k < 6; ++k) c.double_buffers[std::string("/per_seed/") + kPerSeed[k]] = cols[k];
  }
  return c;
}

LoadedMsc FromCheckpoint(const io::Checkpoint& c, const TaskInfo& task) {
  const std::string src = Source(c);
  const int64_t version = c.Integer("/rl_format_version");
  if (version != kRlFormatVersion) {
    throw Error(src + ": MSC layout version " + std::to_string(version) + " (expected " +
                std::to_string(kRlFormatVersion) + ")");
  }
  LoadedMsc out;
  MscMeta& meta = out.meta;
  meta.task = c.String("/task");
  if (meta.task != task.name()) {
    throw Error(src + ": checkpoint is for task '" + meta.task + "', not '" +
                std::string(task.name()) + "'");
  }
  meta.design_yaml = c.String(ckpt::kDesignYaml);
  meta.fingerprint = c.String(ckpt::kDesignFingerprint);
  meta.budget =
      ParseBudget(c.String(ckpt::kConfigYaml), src + ":/config_yaml", c.String("/budget"));
  meta.cost_structure = c.String("/cost_structure");
  meta.oracle = c.Integer("/oracle") != 0;
  meta.seed = c.Integer(ckpt::kSeed);
  meta.base_seed = c.Integer("/base_seed");
  meta.stage = c.Integer(ckpt::kStage);
  meta.iteration = c.Integer(ckpt::kIteration);
  meta.J_eval = c.Number("/J_eval");

  // the design it was trained for must be the one its fingerprint names.
  out.design = ParseDesign(meta.design_yaml, src + ":/design_yaml");
  if (DesignFingerprint(out.design, task) != meta.fingerprint) {
    throw Error(src + ": stored design does not match its fingerprint " + meta.fingerprint);
  }

  PolicyShape shape;
  shape.obs_dim = static_cast<int>(c.Integer("/obs_dim"));
  shape.act_dim = static_cast<int>(c.Integer("/act_dim"));
  shape.priv_dim = static_cast<int>(c.Integer("/priv_dim"));
  shape.num_modes = static_cast<int>(c.Integer("/num_modes"));
  // checkpoints written before monitor inputs were declared have observation monitors.
  const auto input = c.strings.find("/monitor_input");
  try {
    shape.monitor_input =
        input == c.strings.end() ? MonitorInput::kObservation : ParseMonitorInput(input->second);
  } catch (const Error& e) {
    throw Error(src + ": " + e.what());
  }
  if (shape.num_modes != static_cast<int>(out.design.modes.size()) || shape.obs_dim < 0 ||
      shape.act_dim < 1 || shape.priv_dim < 1) {
    throw Error(src + ": inconsistent controller shape (" + std::to_string(shape.num_modes) +
                " modes for a design with " + std::to_string(out.design.modes.size()) + ")");
  }
  out.policy = MscPolicy(shape, meta.budget, 0);
  for (int m = 0; m < shape.num_modes; ++m) {
    const std::string& name = out.design.modes[m].name;
    GetNet(c, ckpt::ActorParams(name), &out.policy.actors()[m]);
    if (out.policy.has_monitors()) {
      GetNet(c, ckpt::MonitorParams(name), &out.policy.monitors()[m]);
    }
    GetNorm(c, ckpt::NormalizerMean(name), ckpt::NormalizerVar(name), ckpt::NormalizerCount(name),
            &out.policy.obs_norms()[m]);
  }
  GetNet(c, ckpt::kCriticParams, &out.policy.critic());
  GetNorm(c, "/critic/norm_mean", "/critic/norm_var", "/critic/norm_count",
          &out.policy.priv_norm());
  if (out.policy.privileged_monitors()) {
    GetNorm(c, "/monitor_norm/mean", "/monitor_norm/var", "/monitor_norm/count",
            &out.policy.monitor_norm());
  }
  if (!out.policy.AllFinite()) throw Error(src + ": checkpoint holds non-finite parameters");

  const int64_t seeds = c.Integer("/seeds");
  if (seeds > 0) {
    std::vector<const std::vector<double>*> cols;
    for (const char* k : kPerSeed) {
      cols.push_back(&c.DoubleBuffer(std::string("/per_seed/") + k));
      if (static_cast<int64_t>(cols.back()->size()) != seeds) {
        throw Error(src + ": /per_seed/" + k + " has the wrong length");
      }
    }
    for (int64_t i = 0; i < seeds; ++i) {
      SeedSummary s;
      s.metrics.seed = static_cast<int64_t>((*cols[0])[i]);
      s.metrics.J_mean = (*cols[1])[i];
      s.metrics.J_std = (*cols[2])[i];
      s.metrics.R_per_step_mean = (*cols[3])[i];
      s.metrics.best_iter = static_cast<int64_t>((*cols[4])[i]);
      s.best_stage = static_cast<int64_t>((*cols[5])[i]);
      meta.per_seed.push_back(s);
    }
  }
  return out;
}

namespace {

std::string Component(std::string_view name, const char* what) {
  if (name.empty() || name.find('/') != std::string_view::npos || name == "." || name == "..") {
    throw Error("invalid " + std::string(what) + " name '" + std::string(name) +
                "' for a checkpoint path");
  }
  return std::string(name);
}

}  // namespace

namespace ckpt {

std::string ActorParams(std::string_view mode) {
  return "/modes/" + Component(mode, "mode") + "/actor/params";
}
std::string MonitorParams(std::string_view mode) {
  return "/modes/" + Component(mode, "mode") + "/monitor/params";
}
std::string LayerSizes(std::string_view params_key) {
  const size_t slash = params_key.rfind('/');
  if (slash == std::string_view::npos || slash == 0) {
    throw Error("invalid params key '" + std::string(params_key) + "'");
  }
  return std::string(params_key.substr(0, slash)) + "/layer_sizes";
}
std::string OptimM(std::string_view net) { return "/optim/" + Component(net, "net") + "/m"; }
std::string OptimV(std::string_view net) { return "/optim/" + Component(net, "net") + "/v"; }
std::string OptimStep(std::string_view net) { return "/optim/" + Component(net, "net") + "/step"; }
std::string NormalizerMean(std::string_view mode) {
  return "/normalizer/" + Component(mode, "mode") + "/mean";
}
std::string NormalizerVar(std::string_view mode) {
  return "/normalizer/" + Component(mode, "mode") + "/var";
}
std::string NormalizerCount(std::string_view mode) {
  return "/normalizer/" + Component(mode, "mode") + "/count";
}

}  // namespace ckpt

std::string DesignFingerprintOf(const io::Checkpoint& checkpoint) {
  const auto it = checkpoint.strings.find(ckpt::kDesignFingerprint);
  return it == checkpoint.strings.end() ? std::string() : it->second;
}

void RequireDesign(const io::Checkpoint& checkpoint, std::string_view fingerprint) {
  const std::string have = DesignFingerprintOf(checkpoint);
  if (have == fingerprint) return;
  throw Error((checkpoint.source.empty() ? std::string("checkpoint") : checkpoint.source) +
              ": checkpoint was trained for design " +
              (have.empty() ? std::string("(no fingerprint)") : have) + ", not " +
              std::string(fingerprint) +
              " (retrain it, or use it with the design it was trained for)");
}

}  // namespace lemca::rl
