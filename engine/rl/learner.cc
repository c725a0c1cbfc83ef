#include "engine/rl/learner.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "engine/core/check.h"
#include "engine/nn/parallel.h"
#include "engine/nn/softmax.h"
#include "engine/rl/minibatch.h"

namespace lemca::rl {
namespace {

nn::AdamConfig AdamFor(const Budget& b) {
  nn::AdamConfig c;
  c.lr = b.lr;
  c.beta1 = b.beta1;
  c.beta2 = b.beta2;
  c.weight_decay = b.weight_decay;
  c.max_grad_norm = b.grad_clip;
  c.nesterov = true;
  return c;
}

// one optimizer step; false when the gradient is not finite (the optimizer refuses it and
// leaves the parameters as they were).
bool SafeStep(StagedOptimizer* opt, int64_t tick) {
  try {
    const nn::AdamStats s = opt->Step(tick);
    return std::isfinite(s.grad_norm);
  } catch (const Error&) {
    return false;
  }
}

// row indices of one minibatch.
std::span<const int32_t> Slice(const std::vector<int32_t>& perm, int mb, int m) {
  return std::span<const int32_t>(perm.data() + static_cast<size_t>(mb) * m, m);
}

}  // namespace

Learner::Learner(MscPolicy* policy, const Budget& budget) : policy_(policy), budget_(budget) {
  const nn::AdamConfig adam = AdamFor(budget);
  for (auto& actor : policy->actors()) {
    actor_opt_.emplace_back(adam, budget.actor_warmup, budget.actor_cooldown, actor.block());
  }
  for (auto& monitor : policy->monitors()) {
    monitor_opt_.emplace_back(adam, budget.monitor_warmup, 0, monitor.block());
  }
  critic_opt_ = StagedOptimizer(adam, budget.critic_warmup, 0, policy->critic().block());
}

void Learner::BeginStage(int64_t rows, int64_t monitor_rows, int batches) {
  const int m = budget_.minibatch;
  const int64_t mb = NumMinibatches(static_cast<int>(rows), std::min<int64_t>(m, rows));
  const int64_t mmb =
      NumMinibatches(static_cast<int>(monitor_rows), std::min<int64_t>(m, monitor_rows));
  critic_opt_.BeginStage(mb * budget_.critic_epochs * batches);
  for (auto& o : actor_opt_) o.BeginStage(mb * budget_.actor_epochs * batches);
  for (auto& o : monitor_opt_) o.BeginStage(mmb * budget_.monitor_epochs * batches);
  critic_tick_ = actor_tick_ = monitor_tick_ = 0;
}

namespace {

// Forward, loss and backward of `net` on rows [0, n) of x (n, in) in fixed chunks; `loss`
// gets (chunk, begin, end, outputs, doutputs) and returns its share of the loss. Gradients
// land in net.grads() (zeroed first); returns the summed loss.
double ChunkedGrad(nn::Mlp& net, const float* x, int n,
                   const std::function<double(int, int, int, const float*, float*)>& loss,
                   std::vector<nn::MlpCache<float>>* caches, std::vector<std::vector<float>>* out,
                   std::vector<std::vector<float>>* dout) {
  const int in = net.config().in, nout = net.config().out;
  const int chunks = nn::NumChunks(n, nn::kChunkRows);
  if (static_cast<int>(caches->size()) < chunks) {
    caches->resize(chunks);
    out->resize(chunks);
    dout->resize(chunks);
  }
  std::vector<double> losses(chunks, 0.0);
  nn::GradShards<float> shards;
  shards.Reset(net.num_params(), chunks);
  const nn::Mlp& cnet = net;
  nn::ForEachChunk(n, nn::kChunkRows, [&](int c, int begin, int end) {
    const int k = end - begin;
    auto& o = (*out)[c];
    auto& d = (*dout)[c];
    o.resize(static_cast<size_t>(k) * nout);
    d.resize(static_cast<size_t>(k) * nout);
    cnet.Forward(x + static_cast<size_t>(begin) * in, k, o.data(), &(*caches)[c]);
    losses[c] = loss(c, begin, end, o.data(), d.data());
    cnet.Backward(&(*caches)[c], d.data(), nullptr, shards.shard(c));
  });
  net.ZeroGrad();
  shards.SumInto(net.grads());
  double total = 0.0;
  for (double l : losses) total += l;
  return total;
}

// the PPO loss on the head's first nh columns of out (k, nh + naux), plus aux_weight times the
// mean squared error of the last naux columns against target (k, naux); dout (k, nh + naux).
// The statistics' loss is the sum, what the gradient is of.
nn::PpoLossStats ActorLoss(const nn::TanhGaussian& head, const nn::PpoLossConfig& cfg,
                           const float* out, const float* u, const float* old_logp,
                           const float* adv, const float* target, int k, int nh, int naux,
                           float norm, float aux_weight, float* dout) {
  const int nout = nh + naux;
  nn::PpoLossStats s = nn::PpoActorLoss(head, cfg, out, u, old_logp, adv, k, norm, dout, nout);
  if (naux == 0) return s;
  double aux = 0.0;
  const float scale = aux_weight * norm / static_cast<float>(naux);
  for (int i = 0; i < k; ++i) {
    const float* row = out + static_cast<size_t>(i) * nout + nh;
    const float* t = target + static_cast<size_t>(i) * naux;
    float* drow = dout + static_cast<size_t>(i) * nout + nh;
    for (int j = 0; j < naux; ++j) {
      const float e = row[j] - t[j];
      aux += static_cast<double>(scale) * e * e;
      drow[j] = 2.0f * scale * e;
    }
  }
  s.loss += aux;
  return s;
}

}  // namespace

void Learner::UpdateCritic(const Rollout& b, Rng* rng, UpdateStats* stats) {
  const int rows = static_cast<int>(b.rows());
  const int m = std::min(budget_.minibatch, rows);
  const int mbs = NumMinibatches(rows, m);
  const int p = b.priv_dim;
  nn::Mlp& critic = policy_->critic();
  std::vector<int32_t> perm;
  std::vector<float> x(static_cast<size_t>(m) * p), target(m);
  double loss_sum = 0.0;
  int count = 0;
  for (int epoch = 0; epoch < budget_.critic_epochs; ++epoch) {
    Permutation(rows, rng, &perm);
    for (int mb = 0; mb < mbs; ++mb) {
      const auto idx = Slice(perm, mb, m);
      for (int i = 0; i < m; ++i) {
        std::copy_n(b.priv.data() + static_cast<size_t>(idx[i]) * p, p,
                    x.data() + static_cast<size_t>(i) * p);
        target[i] = b.returns[idx[i]];
      }
      const float norm = 1.0f / m;
      const double loss = ChunkedGrad(
          critic, x.data(), m,
          [&](int, int begin, int end, const float* logits, float* dlogits) {
            return policy_->two_hot().Loss(logits, target.data() + begin, end - begin, norm,
                                           dlogits);
          },
          &caches_, &out_, &dout_);
      if (!std::isfinite(loss)) {
        stats->finite = false;
        stats->bad = "critic loss";
        return;
      }
      if (!SafeStep(&critic_opt_, critic_tick_++)) {
        stats->finite = false;
        stats->bad = "critic gradient";
        return;
      }
      loss_sum += loss;
      ++count;
    }
  }
  stats->value_loss = count > 0 ? loss_sum / count : 0.0;
}

void Learner::UpdateActors(const Rollout& b, Rng* rng, UpdateStats* stats) {
  const int rows = static_cast<int>(b.rows());
  const int m = std::min(budget_.minibatch, rows);
  const int mbs = NumMinibatches(rows, m);
  const int d = b.obs_dim, na = b.act_dim, nm = policy_->shape().num_modes;
  const nn::PpoLossConfig cfg{budget_.clip, budget_.entropy};
  std::vector<int32_t> perm, mb_modes(m);
  std::vector<std::vector<int32_t>> groups;
  std::vector<float> adv(m), x, u, old_logp, gadv, aux_target;
  const int nh = policy_->head().out_dim(), naux = policy_->aux_dim();
  const int p = b.priv_dim;
  const float aux_weight = static_cast<float>(budget_.aux_state);
  nn::PpoLossStats total;
  int count = 0;
  bool stop = false;
  for (int epoch = 0; epoch < budget_.actor_epochs; ++epoch) {
    Permutation(rows, rng, &perm);
    for (int mb = 0; mb < mbs; ++mb) {
      const auto idx = Slice(perm, mb, m);

      // advantages normalised over the whole minibatch.
      double mean = 0.0, sq = 0.0;
      for (int i = 0; i < m; ++i) mean += b.advantages[idx[i]];
      mean /= m;
      for (int i = 0; i < m; ++i) {
        const double z = b.advantages[idx[i]] - mean;
        sq += z * z;
      }
      const double inv_std = 1.0 / (std::sqrt(sq / m) + 1e-8);
      for (int i = 0; i < m; ++i) {
        adv[i] = static_cast<float>((b.advantages[idx[i]] - mean) * inv_std);
        mb_modes[i] = b.modes[idx[i]];
      }

      // each mode's rows go to its actor: every actor's gradient first (they share no
      // parameters), so the minibatch's KL can veto the step before any actor moves.
      GroupByMode(mb_modes.data(), m, nm, &groups);
      const float norm = 1.0f / m;
      nn::PpoLossStats mb_total;
      for (int mode = 0; mode < nm; ++mode) {
        const auto& g = groups[mode];
        const int n = static_cast<int>(g.size());
        if (n == 0) continue;
        x.resize(static_cast<size_t>(n) * d);
        u.resize(static_cast<size_t>(n) * na);
        old_logp.resize(n);
        gadv.resize(n);
        for (int j = 0; j < n; ++j) {
          const size_t r = idx[g[j]];
          std::copy_n(b.obs.data() + r * d, d, x.data() + static_cast<size_t>(j) * d);
          std::copy_n(b.u.data() + r * na, na, u.data() + static_cast<size_t>(j) * na);
          old_logp[j] = b.logp[r];
          gadv[j] = adv[g[j]];
        }
        if (naux > 0) {
          aux_target.resize(static_cast<size_t>(n) * p);
          for (int j = 0; j < n; ++j) {
            std::copy_n(b.priv.data() + static_cast<size_t>(idx[g[j]]) * p, p,
                        aux_target.data() + static_cast<size_t>(j) * p);
          }
        }
        std::vector<nn::PpoLossStats> parts(nn::NumChunks(n, nn::kChunkRows));
        ChunkedGrad(
            policy_->actors()[mode], x.data(), n,
            [&](int c, int begin, int end, const float* out, float* dout) {
              parts[c] =
                  ActorLoss(policy_->head(), cfg, out, u.data() + static_cast<size_t>(begin) * na,
                            old_logp.data() + begin, gadv.data() + begin,
                            naux > 0 ? aux_target.data() + static_cast<size_t>(begin) * p : nullptr,
                            end - begin, nh, naux, norm, aux_weight, dout);
              return parts[c].loss;
            },
            &caches_, &out_, &dout_);
        for (const auto& part : parts) mb_total += part;
      }
      if (!std::isfinite(mb_total.loss)) {
        stats->finite = false;
        stats->bad = "actor loss";
        return;
      }

      // a policy already past 1.5x the KL target ends this batch's actor epochs; the
      // schedule's tick still advances over the skipped steps, so the stage ends on time.
      if (budget_.target_kl > 0.0 && mb_total.approx_kl > 1.5 * budget_.target_kl) {
        actor_tick_ += static_cast<int64_t>(budget_.actor_epochs - epoch) * mbs - mb;
        stop = true;
        break;
      }
      for (int mode = 0; mode < nm; ++mode) {
        if (groups[mode].empty()) continue;
        if (!SafeStep(&actor_opt_[mode], actor_tick_)) {
          stats->finite = false;
          stats->bad = "actor gradient";
          return;
        }
      }
      total += mb_total;
      ++actor_tick_;
      ++count;
    }
    if (stop) break;
  }
  if (count > 0) {
    stats->policy_loss = total.policy_loss / count;
    stats->entropy = total.entropy / count;
    stats->approx_kl = total.approx_kl / count;
    stats->clip_frac = total.clip_frac / count;
  }
}

UpdateStats Learner::UpdatePpo(const Rollout& batch, Rng* rng) {
  UpdateStats stats;
  UpdateCritic(batch, rng, &stats);
  if (!stats.finite) return stats;
  UpdateActors(batch, rng, &stats);
  return stats;
}

UpdateStats Learner::UpdateMonitors(const MonitorData& data, const std::vector<int32_t>& sample,
                                    Rng* rng) {
  UpdateStats stats;
  if (monitor_opt_.empty()) return stats;
  const int nm = policy_->shape().num_modes;
  const int in = policy_->monitor_in_dim();
  LEMCA_CHECK(data.rows() == 0 || (data.in_dim == in && data.num_modes == nm),
              "monitor data does not match the policy");
  const int rows = static_cast<int>(sample.size());
  if (rows == 0) return stats;
  const int m = std::min(budget_.minibatch, rows);
  const int mbs = NumMinibatches(rows, m);
  std::vector<int32_t> perm, mb_modes(m);
  std::vector<std::vector<int32_t>> groups;
  std::vector<float> x, y;
  double loss_sum = 0.0;
  int count = 0;
  for (int epoch = 0; epoch < budget_.monitor_epochs; ++epoch) {
    Permutation(rows, rng, &perm);
    for (int mb = 0; mb < mbs; ++mb) {
      const auto idx = Slice(perm, mb, m);
      for (int i = 0; i < m; ++i) mb_modes[i] = data.modes[sample[idx[i]]];
      GroupByMode(mb_modes.data(), m, nm, &groups);
      const float norm = 1.0f / m;
      double mb_loss = 0.0;
      for (int mode = 0; mode < nm; ++mode) {
        const auto& g = groups[mode];
        const int n = static_cast<int>(g.size());
        if (n == 0) continue;
        x.resize(static_cast<size_t>(n) * in);
        y.resize(static_cast<size_t>(n) * nm);
        for (int j = 0; j < n; ++j) {
          const size_t r = sample[idx[g[j]]];
          std::copy_n(data.x.data() + r * in, in, x.data() + static_cast<size_t>(j) * in);
          std::copy_n(data.targets.data() + r * nm, nm, y.data() + static_cast<size_t>(j) * nm);
        }
        mb_loss += ChunkedGrad(
            policy_->monitors()[mode], x.data(), n,
            [&](int, int begin, int end, const float* logits, float* dlogits) {
              return nn::SoftmaxCrossEntropy(logits, y.data() + static_cast<size_t>(begin) * nm,
                                             end - begin, nm, norm, dlogits);
            },
            &caches_, &out_, &dout_);
        if (!std::isfinite(mb_loss)) {
          stats.finite = false;
          stats.bad = "monitor loss";
          return stats;
        }
        if (!SafeStep(&monitor_opt_[mode], monitor_tick_)) {
          stats.finite = false;
          stats.bad = "monitor gradient";
          return stats;
        }
      }
      ++monitor_tick_;
      loss_sum += mb_loss;
      ++count;
    }
  }
  stats.monitor_loss = count > 0 ? loss_sum / count : 0.0;
  return stats;
}

}  // namespace lemca::rl
