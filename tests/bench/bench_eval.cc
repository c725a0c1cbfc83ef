// eval benchmarks: the designers' feedback (engine/eval/feedback.h) of 1000 episodes x 500
// steps with 4 predicate variables (point-to-disk's default evaluation), against one plain
// pass over the same per-step buffers (the memory's own speed), and what the recorded
// variables and δ modes add to rollouts.h5.
#include <unistd.h>

#include <filesystem>

#include "engine/core/rng.h"
#include "engine/eval/feedback.h"
#include "engine/io/artifacts.h"
#include "tests/bench/bench.h"

namespace lemca::bench {
namespace {

std::vector<Result> Feedback() {
  const int64_t num_episodes = 1000, steps = 500, num_vars = 4;
  io::RolloutsInfo info;
  info.task = "point-to-disk";
  info.mode_names = {"approach", "inside"};
  info.variable_names = {"x", "y", "r", "theta"};
  info.action_dim = 2;
  info.privileged_dim = 3;
  Rng rng(2, 0);
  std::vector<io::EpisodeRecord> episodes(num_episodes);
  for (int64_t i = 0; i < num_episodes; ++i) {
    io::EpisodeRecord& e = episodes[static_cast<size_t>(i)];
    e.index = i;
    for (int64_t t = 0; t < steps; ++t) {
      for (int k = 0; k < 2; ++k) e.actions.push_back(static_cast<float>(rng.Normal()));
      for (int k = 0; k < 3; ++k) e.privileged.push_back(static_cast<float>(rng.Uniform()));
      for (int k = 0; k < num_vars; ++k) e.variables.push_back(static_cast<float>(rng.Normal()));
      const int mode = t < 300 + static_cast<int64_t>(rng.Below(100)) ? 0 : 1;
      e.modes.push_back(mode);
      e.delta_modes.push_back(t + 1 < steps ? mode : -1);
      e.rewards.push_back(mode == 1 ? 1.0f : 0.0f);
      e.costs.push_back(mode == 0 ? 0.0804f : 0.0f);
    }
    e.truncated = true;
  }

  io::Feedback f;
  const double feedback_s = BestSeconds(3, [&] { f = eval::ComputeFeedback(info, episodes); });
  double sum = 0.0;
  const double pass_s = BestSeconds(3, [&] {
    for (const io::EpisodeRecord& e : episodes) {
      for (int64_t t = 0; t < steps; ++t) {
        sum += e.rewards[t] + e.costs[t] + e.modes[t] + e.delta_modes[t];
        for (int64_t v = 0; v < num_vars; ++v) sum += e.variables[t * num_vars + v];
      }
    }
  });

  // rollouts.h5 with and without the recorded variables and δ modes.
  const auto dir =
      std::filesystem::temp_directory_path() / ("lemca_bench_eval_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  io::WriteRollouts(dir / "with.h5", info, episodes);
  for (io::EpisodeRecord& e : episodes) {
    e.variables.clear();
    e.delta_modes.clear();
  }
  io::WriteRollouts(dir / "without.h5", info, episodes);
  const double with_mb = static_cast<double>(std::filesystem::file_size(dir / "with.h5")) / 1e6;
  const double without_mb =
      static_cast<double>(std::filesystem::file_size(dir / "without.h5")) / 1e6;
  std::filesystem::remove_all(dir);

  Result r;
  r.metrics["episodes"] = static_cast<double>(num_episodes);
  r.metrics["steps"] = static_cast<double>(steps);
  r.metrics["feedback_s"] = feedback_s;
  r.metrics["one_pass_s"] = pass_s;
  r.metrics["ratio_feedback_vs_one_pass"] = feedback_s / pass_s;
  r.metrics["rollouts_mb_with_variables"] = with_mb;
  r.metrics["rollouts_mb_without"] = without_mb;
  r.notes["checksum"] = std::to_string(sum + f.modes[0].occupancy);
  r.notes["what"] = "ComputeFeedback of 1000x500 steps, V=4, vs one pass over the buffers";
  return {r};
}

BenchRegistrar feedback("eval/feedback_1000x500", Feedback);

}  // namespace
}  // namespace lemca::bench
