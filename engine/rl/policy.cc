#include "engine/rl/policy.h"

#include <algorithm>
#include <cmath>

#include "engine/core/check.h"
#include "engine/nn/parallel.h"
#include "engine/nn/softmax.h"

namespace lemca::rl {
namespace {

// stream coordinates of the initial weights: (seed, kInitStream, net kind, mode).
constexpr uint64_t kInitStream = 0x1417;
enum NetKind : uint64_t { kActorNet = 1, kMonitorNet = 2, kCriticNet = 3 };

nn::MlpConfig NetConfig(int in, int out, const NetShape& shape) {
  nn::MlpConfig c;
  c.in = in;
  c.out = out;
  c.hidden = shape.width;
  c.depth = shape.depth;
  return c;
}

bool Finite(std::span<const float> x) {
  for (float v : x) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

}  // namespace

void GroupByMode(const int32_t* modes, int rows, int num_modes,
                 std::vector<std::vector<int32_t>>* groups) {
  groups->resize(num_modes);
  for (auto& g : *groups) g.clear();
  for (int i = 0; i < rows; ++i) {
    const int m = modes[i];
    LEMCA_CHECK(m >= 0 && m < num_modes, "mode index out of range");
    (*groups)[m].push_back(i);
  }
}

MscPolicy::MscPolicy(const PolicyShape& shape, const Budget& budget, uint64_t seed)
    : shape_(shape),
      net_obs_dim_(std::max(shape.obs_dim, 1)),
      two_hot_(budget.value_bins, budget.value_support),
      aux_dim_(budget.aux_state > 0.0 ? shape.priv_dim : 0) {
  LEMCA_CHECK(shape.num_modes >= 1 && shape.act_dim >= 1 && shape.priv_dim >= 1,
              "bad policy shape");
  head_.action_dim = shape.act_dim;
  const int n = shape.num_modes;
  for (int m = 0; m < n; ++m) {
    Rng rng(seed, kInitStream, kActorNet, m);
    actors_.emplace_back(NetConfig(net_obs_dim_, actor_out_dim(), budget.actor), &rng);
    // the log-std half of the output bias starts at kInitialLogStd.
    nn::Mlp& actor = actors_.back();
    const auto& bias = actor.output_bias();
    for (int j = 0; j < shape.act_dim; ++j) {
      actor.params()[bias.offset + shape.act_dim + j] =
          static_cast<float>(head_.RawForLogStd(kInitialLogStd));
    }
    obs_norms_.emplace_back(std::max(shape.obs_dim, 1), nn::RunningNorm::kClip, budget.obs_winsor);
  }
  if (n > 1) {
    for (int m = 0; m < n; ++m) {
      Rng rng(seed, kInitStream, kMonitorNet, m);
      monitors_.emplace_back(NetConfig(monitor_in_dim(), n, budget.monitor), &rng);
    }
  }
  Rng rng(seed, kInitStream, kCriticNet, 0);
  critic_ = nn::Mlp(NetConfig(shape.priv_dim, two_hot_.bins(), budget.critic), &rng);
  priv_norm_ = nn::RunningNorm(shape.priv_dim);
  monitor_norm_ = nn::RunningNorm(shape.priv_dim);
}

const char* MonitorInputName(MonitorInput input) {
  return input == MonitorInput::kPrivileged ? "privileged" : "observation";
}

MonitorInput ParseMonitorInput(std::string_view name) {
  if (name == "observation") return MonitorInput::kObservation;
  if (name == "privileged") return MonitorInput::kPrivileged;
  throw Error("unknown monitor input '" + std::string(name) + "'; known: observation, privileged");
}

int MscPolicy::monitor_in_dim() const {
  return privileged_monitors() ? shape_.priv_dim : net_obs_dim_ + shape_.act_dim;
}

void MscPolicy::NormalizeMonitorPriv(const float* priv, int rows, float* out) const {
  monitor_norm_.Normalize(priv, rows, out);
}

void MscPolicy::MonitorRow(const float* obs, const float* action, const float* mpriv,
                           float* row) const {
  if (privileged_monitors()) {
    std::copy_n(mpriv, shape_.priv_dim, row);
    return;
  }
  std::copy_n(obs, net_obs_dim_, row);
  std::copy_n(action, shape_.act_dim, row + net_obs_dim_);
}

void MscPolicy::NormalizeObs(const float* obs, const int32_t* modes, int rows, float* out) const {
  const int w = shape_.obs_dim, d = net_obs_dim_;
  if (w == 0) {
    std::fill(out, out + static_cast<size_t>(rows) * d, 0.0f);
    return;
  }
  for (int i = 0; i < rows; ++i) {
    obs_norms_[modes[i]].Normalize(obs + static_cast<size_t>(i) * w, 1,
                                   out + static_cast<size_t>(i) * d);
  }
}

void MscPolicy::NormalizePriv(const float* priv, int rows, float* out) const {
  priv_norm_.Normalize(priv, rows, out);
}

void MscPolicy::UpdateObsStats(const float* obs, const int32_t* modes, int rows) {
  const int w = shape_.obs_dim;
  if (w == 0) return;
  std::vector<std::vector<int32_t>> groups;
  GroupByMode(modes, rows, shape_.num_modes, &groups);
  std::vector<float> x;
  for (int m = 0; m < shape_.num_modes; ++m) {
    const auto& g = groups[m];
    if (g.empty()) continue;
    x.resize(g.size() * w);
    for (size_t i = 0; i < g.size(); ++i) {
      std::copy_n(obs + static_cast<size_t>(g[i]) * w, w, x.data() + i * w);
    }
    obs_norms_[m].Update(x.data(), static_cast<int>(g.size()));
  }
}

void MscPolicy::UpdatePrivStats(const float* priv, int rows) { priv_norm_.Update(priv, rows); }

void MscPolicy::Act(const float* obs, const int32_t* modes, int rows, Rng* rngs, float* u, float* a,
                    float* logp, float* mean_a) const {
  const int d = net_obs_dim_, na = shape_.act_dim, nout = actor_out_dim();
  std::vector<std::vector<int32_t>> groups;
  GroupByMode(modes, rows, shape_.num_modes, &groups);
  for (int m = 0; m < shape_.num_modes; ++m) {
    const auto& g = groups[m];
    const int n = static_cast<int>(g.size());
    if (n == 0) continue;
    nn::ForEachChunk(n, nn::kChunkRows, [&](int, int begin, int end) {
      std::vector<float> x(static_cast<size_t>(end - begin) * d);
      std::vector<float> out(static_cast<size_t>(end - begin) * nout);
      for (int i = begin; i < end; ++i) {
        std::copy_n(obs + static_cast<size_t>(g[i]) * d, d, x.data() + (i - begin) * d);
      }
      actors_[m].Forward(x.data(), end - begin, out.data(), nullptr);
      for (int i = begin; i < end; ++i) {
        const size_t r = g[i];
        const float* row = out.data() + static_cast<size_t>(i - begin) * nout;
        if (rngs != nullptr) {
          logp[r] = nn::SampleRow(head_, row, &rngs[r], u + r * na, a + r * na);
          if (mean_a != nullptr) nn::DeterministicAction(head_, row, 1, mean_a + r * na);
        } else {
          nn::DeterministicAction(head_, row, 1, a + r * na);
        }
      }
    });
  }
}

void MscPolicy::Values(const float* priv, int rows, float* values) const {
  const int p = shape_.priv_dim, bins = two_hot_.bins();
  nn::ForEachChunk(rows, nn::kChunkRows, [&](int, int begin, int end) {
    std::vector<float> logits(static_cast<size_t>(end - begin) * bins);
    critic_.Forward(priv + static_cast<size_t>(begin) * p, end - begin, logits.data(), nullptr);
    two_hot_.Decode(logits.data(), end - begin, values + begin);
  });
}

void MscPolicy::NextModes(const float* obs, const float* actions, const float* mpriv,
                          const int32_t* modes, int rows, int32_t* next) const {
  if (monitors_.empty()) {
    std::fill(next, next + rows, 0);
    return;
  }
  const int d = net_obs_dim_, na = shape_.act_dim, p = shape_.priv_dim, nm = shape_.num_modes;
  const int in = monitor_in_dim();
  std::vector<std::vector<int32_t>> groups;
  GroupByMode(modes, rows, nm, &groups);
  for (int m = 0; m < nm; ++m) {
    const auto& g = groups[m];
    const int n = static_cast<int>(g.size());
    if (n == 0) continue;
    nn::ForEachChunk(n, nn::kChunkRows, [&](int, int begin, int end) {
      const int k = end - begin;
      std::vector<float> x(static_cast<size_t>(k) * in), logits(static_cast<size_t>(k) * nm);
      for (int i = begin; i < end; ++i) {
        const size_t r = g[i];
        MonitorRow(obs + r * d, actions == nullptr ? nullptr : actions + r * na,
                   mpriv == nullptr ? nullptr : mpriv + r * p,
                   x.data() + static_cast<size_t>(i - begin) * in);
      }
      monitors_[m].Forward(x.data(), k, logits.data(), nullptr);
      std::vector<int> best(k);
      nn::Argmax(logits.data(), k, nm, best.data());
      for (int i = begin; i < end; ++i) next[g[i]] = best[i - begin];
    });
  }
}

void MscPolicy::CopyWeightsFrom(const MscPolicy& other) {
  LEMCA_CHECK(other.actors_.size() == actors_.size() && other.monitors_.size() == monitors_.size(),
              "policy shapes differ");
  auto copy = [](const nn::Mlp& from, nn::Mlp* to) {
    LEMCA_CHECK(from.num_params() == to->num_params(), "network sizes differ");
    std::copy(from.params().begin(), from.params().end(), to->params().begin());
  };
  for (size_t m = 0; m < actors_.size(); ++m) copy(other.actors_[m], &actors_[m]);
  for (size_t m = 0; m < monitors_.size(); ++m) copy(other.monitors_[m], &monitors_[m]);
  copy(other.critic_, &critic_);
  obs_norms_ = other.obs_norms_;
  priv_norm_ = other.priv_norm_;
  monitor_norm_ = other.monitor_norm_;
}

bool MscPolicy::AllFinite() const {
  for (const auto& n : actors_) {
    if (!Finite(n.params())) return false;
  }
  for (const auto& n : monitors_) {
    if (!Finite(n.params())) return false;
  }
  if (!Finite(critic_.params())) return false;
  auto finite_norm = [](const nn::RunningNorm& norm) {
    for (double v : norm.mean()) {
      if (!std::isfinite(v)) return false;
    }
    for (double v : norm.var()) {
      if (!std::isfinite(v)) return false;
    }
    return true;
  };
  for (const auto& n : obs_norms_) {
    if (!finite_norm(n)) return false;
  }
  return finite_norm(priv_norm_) && finite_norm(monitor_norm_);
}

}  // namespace lemca::rl
