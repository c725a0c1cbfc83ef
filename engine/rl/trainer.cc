#include "engine/rl/trainer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/core/check.h"
#include "engine/core/clock.h"
#include "engine/rl/label_smoothing.h"
#include "engine/rl/learner.h"
#include "engine/rl/monitor_data.h"
#include "engine/rl/msc_controller.h"
#include "engine/rl/rollout.h"
#include "engine/sim/batch_env.h"

namespace lemca::rl {
namespace {

// stream coordinates under the run's seed.
constexpr uint64_t kTrainEnvStream = 0x7EA1;
constexpr uint64_t kEvalEnvStream = 0xE7A1;
constexpr uint64_t kUpdateStream = 0x0DD5;
constexpr uint64_t kRolloutStream = 0x5011;

// label smoothing of the paper's table: kernel width 7, scale 0.9.
constexpr int kKernelWidth = 7;
constexpr double kKernelScale = 0.9;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const char* StageName(int stage) { return stage == 1 ? "I" : stage == 2 ? "II" : "III"; }

std::string Where(int stage, int iter) {
  return std::string("stage ") + StageName(stage) + " at iteration " + std::to_string(iter);
}

// stage II: the first quarter of the batches is switched by δ, the rest by the monitors; the
// dataset keeps the labelled rows of the last kAggregateBatches batches.
int DeltaBatches(int total) { return (total + 3) / 4; }
constexpr int64_t kAggregateBatches = 8;

// total-variation distance between two occupancy vectors.
double Drift(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return kNaN;
  double d = 0.0;
  for (size_t m = 0; m < a.size(); ++m) d += std::abs(a[m] - b[m]);
  return 0.5 * d;
}

class SeedTrainer {
 public:
  SeedTrainer(const TrainContext& ctx, uint64_t seed)
      : ctx_(ctx),
        b_(ctx.budget),
        seed_(seed),
        collector_(*ctx.task_env, *ctx.info, *ctx.design, EnvConfig(b_.envs, kTrainEnvStream, true),
                   StreamKey(seed, kRolloutStream)),
        eval_env_(*ctx.task_env, *ctx.info, *ctx.design,
                  EnvConfig(b_.eval_episodes, kEvalEnvStream, false)),
        policy_(std::make_unique<MscPolicy>(
            PolicyShape{eval_env_.num_modes(), eval_env_.obs_dim(), eval_env_.act_dim(),
                        eval_env_.priv_dim(), ctx.monitor_input},
            b_, seed)),
        learner_(policy_.get(), b_),
        update_rng_(seed, kUpdateStream) {}

  SeedResult Run() {
    result_.seed = seed_;
    result_.monitor_acc = -1.0;
    StageOne();
    if (eval_env_.num_modes() > 1) StageTwo();
    StageThree();
    result_.env_steps = collector_.env_steps();
    return std::move(result_);
  }

 private:
  BatchConfig EnvConfig(int envs, uint64_t stream, bool training) const {
    BatchConfig c;
    c.num_envs = envs;
    c.seed = StreamKey(seed_, stream);
    c.training = training;
    c.cost_structure = ctx_.cost_structure;
    c.full_state_obs = ctx_.oracle;
    return c;
  }

  std::string Label(int stage) const {
    std::string s = std::string("stage ") + StageName(stage);
    if (ctx_.num_seeds > 1) {
      s = "seed " + std::to_string(ctx_.seed_index + 1) + "/" + std::to_string(ctx_.num_seeds) +
          " " + s;
    }
    return s;
  }

  double Seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - ctx_.start).count();
  }

  io::TrainRow Row(int stage, int iter) const {
    io::TrainRow row;
    row.seed = static_cast<int64_t>(seed_);
    row.stage = stage;
    row.iter = iter;
    row.env_steps = collector_.env_steps();
    row.wall_s = Seconds();
    row.cpu_s = ProcessCpuSeconds() - ctx_.cpu_start_s;
    return row;
  }

  void FillBatch(const Rollout& b, io::TrainRow* row) const {
    row->R_per_step = b.rows() > 0 ? b.cost_sum / b.rows() : kNaN;
    row->occupancy.resize(b.mode_steps.size());
    for (size_t m = 0; m < b.mode_steps.size(); ++m) row->occupancy[m] = b.mode_steps[m] / b.rows();
  }

  // the lock on what seeds trained side by side share (a no-op for a lone seed).
  std::unique_lock<std::mutex> Shared() const {
    return ctx_.shared != nullptr ? std::unique_lock<std::mutex>(*ctx_.shared)
                                  : std::unique_lock<std::mutex>();
  }

  void Log(const io::TrainRow& row) {
    const auto lock = Shared();
    if (ctx_.log != nullptr) ctx_.log->push_back(row);
  }

  void OnEval() {
    const auto lock = Shared();
    if (ctx_.on_eval) ctx_.on_eval();
  }

  void Tick(int stage, int iter, int total) {
    if (ctx_.cancel != nullptr && ctx_.cancel->load()) {
      throw SeedCancelled("cancelled in " + Where(stage, iter) + ": another seed failed");
    }
    const auto lock = Shared();
    if (ctx_.done_batches != nullptr) ++*ctx_.done_batches;
    if (ctx_.progress != nullptr) {
      // the last batch of a stage always prints, so a log shows every stage end.
      ctx_.progress->Update(Label(stage), iter, total, collector_.env_steps(), last_j_,
                            ctx_.done_batches ? *ctx_.done_batches : 0, iter == total);
    }
  }

  void CheckFinite(const UpdateStats& s, int stage, int iter) const {
    if (!s.finite) throw Error("NaN in " + Where(stage, iter) + " (" + s.bad + ")");
    if (!policy_->AllFinite()) throw Error("NaN in " + Where(stage, iter) + " (parameters)");
  }

  // evaluates the live policy; keeps it when it beats `best_score` (stage I by J, stage III
  // by the design objective when the target is known).
  void Evaluate(int stage, int iter, bool monitors, Score* best_score,
                std::unique_ptr<MscPolicy>* best, io::TrainRow* row) {
    const std::string where = Where(stage, iter) + " evaluation";
    MscController controller(*policy_, monitors);
    const eval::EpisodeStats stats = eval::RunEpisodes(&eval_env_, &controller, where.c_str());
    const Score score{stats.J_mean(), stats.R_per_step_mean()};
    last_j_ = score.J;
    row->J_eval = score.J;
    row->R_eval = score.R;
    const std::vector<double> occupancy = stats.occupancy();
    if (stage == 3) row->occ_drift = Drift(occupancy, delta_occupancy_);
    const std::optional<double> target = stage == 3 ? ctx_.J_target : std::nullopt;
    if (!*best || Better(score, *best_score, target)) {
      *best_score = score;
      *best = std::make_unique<MscPolicy>(*policy_);
      if (stage == 1) delta_occupancy_ = occupancy;
      if (stage == 3) {
        result_.best_score = score;
        result_.best_stats = stats;
        result_.best_stage = 3;
        result_.best_iter = iter;
      }
      const auto lock = Shared();
      if (ctx_.on_best) ctx_.on_best(**best, stage, iter, score);
    }
  }

  bool EvalDue(int iter, int total) const { return iter % b_.eval_every == 0 || iter == total; }

  RolloutOptions PpoOptions(bool monitors) const {
    RolloutOptions o;
    o.monitors = monitors;
    o.values = true;
    o.gamma = b_.gamma;
    o.gae_lambda = b_.gae_lambda;
    o.shaping_k = b_.shaping_k;
    return o;
  }

  // stages I and III share the loop; stage I updates the observation statistics too.
  // stage I with a plateau rule: true when the best evaluation of the last `segment`
  // batches beats the best before them by min_gain and the cap leaves room.
  bool StillImproving(const std::vector<std::pair<int, double>>& evals, int iter) const {
    if (b_.plateau_max_stage1 <= iter) return false;
    double before = -std::numeric_limits<double>::infinity(), recent = before;
    for (const auto& [at, j] : evals) {
      double& slot = at > iter - b_.plateau_segment ? recent : before;
      slot = std::max(slot, j);
    }
    return recent - before >= b_.plateau_min_gain;
  }

  void PpoStage(int stage) {
    // stage I may grow by plateau segments, each with its own schedule.
    int total = stage == 1 ? b_.stage1_batches : b_.stage3_batches;
    const bool monitors = stage == 3;
    const int64_t rows = b_.envs * static_cast<int64_t>(b_.rollout_steps);
    learner_.BeginStage(rows, 1, total);
    Score best_score;
    std::unique_ptr<MscPolicy> best;
    std::vector<std::pair<int, double>> evals;  // (iteration, J) of this stage

    // iteration 0: the starting weights are a candidate too.
    io::TrainRow row0 = Row(stage, 0);
    Evaluate(stage, 0, monitors, &best_score, &best, &row0);
    evals.emplace_back(0, row0.J_eval);
    Log(row0);
    OnEval();

    for (int iter = 1; iter <= total; ++iter) {
      collector_.Collect(*policy_, b_.rollout_steps, PpoOptions(monitors), Where(stage, iter),
                         &batch_);
      const UpdateStats s = learner_.UpdatePpo(batch_, &update_rng_);
      CheckFinite(s, stage, iter);
      if (stage == 1) {
        policy_->UpdateObsStats(batch_.raw_obs.data(), batch_.modes.data(),
                                static_cast<int>(batch_.rows()));
      }
      policy_->UpdatePrivStats(batch_.raw_priv.data(), static_cast<int>(batch_.rows()));

      io::TrainRow row = Row(stage, iter);
      FillBatch(batch_, &row);
      row.value_loss = s.value_loss;
      row.policy_loss = s.policy_loss;
      row.entropy = s.entropy;
      row.approx_kl = s.approx_kl;
      row.clip_frac = s.clip_frac;
      const bool eval = EvalDue(iter, total);
      if (eval) {
        Evaluate(stage, iter, monitors, &best_score, &best, &row);
        evals.emplace_back(iter, row.J_eval);
      }
      Log(row);
      if (eval) OnEval();
      Tick(stage, iter, total);
      if (stage == 1 && iter == total && StillImproving(evals, iter)) {
        const int more = std::min(b_.plateau_segment, b_.plateau_max_stage1 - total);
        learner_.BeginStage(rows, 1, more);
        total += more;
      }
    }
    // carry the best weights forward.
    policy_->CopyWeightsFrom(*best);
    if (stage == 3) result_.best = std::move(best);
  }

  void StageOne() { PpoStage(1); }

  void StageTwo() {
    const int total = b_.stage2_batches;
    const int64_t batch_rows = b_.envs * static_cast<int64_t>(b_.distill_steps);
    // privileged monitors read the critic's statistics as they stand after stage I, frozen.
    policy_->FreezeMonitorNorm();
    learner_.BeginStage(1, batch_rows, total);
    const std::vector<double> kernel = GaussianKernel(kKernelWidth, kKernelScale);
    MonitorData data;
    std::vector<float> targets;
    std::vector<uint8_t> ends;
    for (int iter = 1; iter <= total; ++iter) {
      // switched by δ first, then by the monitors learned so far (labels stay δ's).
      RolloutOptions o;
      o.monitors = iter > DeltaBatches(total);
      o.values = false;
      collector_.Collect(*policy_, b_.distill_steps, o, Where(2, iter), &batch_);

      // targets: the δ next modes, smoothed along each env's time axis.
      ends.resize(batch_.rows());
      for (int64_t i = 0; i < batch_.rows(); ++i) {
        ends[i] = batch_.terminated[i] || batch_.truncated[i];
      }
      SmoothingInputs in;
      in.steps = batch_.steps;
      in.envs = batch_.envs;
      in.num_modes = eval_env_.num_modes();
      in.labels = batch_.delta_next.data();
      in.episode_end = ends.data();
      targets.assign(batch_.rows() * eval_env_.num_modes(), 0.0f);
      SmoothModeLabels(in, kernel, targets.data());

      // switching quality on the fresh batch before learning from it.
      const SwitchQuality q = MeasureSwitching(*policy_, batch_);
      data.Append(*policy_, batch_, targets);
      data.KeepLast(kAggregateBatches * batch_rows);
      const std::vector<int32_t> sample = DrawMonitorRows(data, batch_rows, &update_rng_);
      const UpdateStats s = learner_.UpdateMonitors(data, sample, &update_rng_);
      CheckFinite(s, 2, iter);
      result_.monitor_acc = q.accuracy;

      io::TrainRow row = Row(2, iter);
      FillBatch(batch_, &row);
      row.monitor_loss = s.monitor_loss;
      row.monitor_acc = q.accuracy;
      row.monitor_recall = q.min_recall();
      row.monitor_precision = q.min_precision();
      Log(row);
      Tick(2, iter, total);
    }
  }

  void StageThree() { PpoStage(3); }

  const TrainContext& ctx_;
  const Budget& b_;
  uint64_t seed_;
  RolloutCollector collector_;
  BatchEnv eval_env_;
  std::unique_ptr<MscPolicy> policy_;
  Learner learner_;
  Rng update_rng_;
  Rollout batch_;
  SeedResult result_;
  std::vector<double> delta_occupancy_;  // of the best stage-I evaluation (under δ)
  double last_j_ = kNaN;
};

}  // namespace

SeedResult TrainSeed(const TrainContext& context, uint64_t seed) {
  SeedTrainer trainer(context, seed);
  return trainer.Run();
}

}  // namespace lemca::rl
