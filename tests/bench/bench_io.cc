// io benchmarks: rollouts.h5 of 1000 episodes x 500 steps (the default evaluation), written
// and read back, against writing the same bytes as one flat file (the disk's own speed).
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "engine/core/atomic_file.h"
#include "engine/core/rng.h"
#include "engine/io/artifacts.h"
#include "tests/bench/bench.h"

namespace lemca::bench {
namespace {

std::vector<Result> Rollouts() {
  const int64_t num_episodes = 1000, steps = 500;
  io::RolloutsInfo info;
  info.task = "point-to-disk";
  info.mode_names = {"approach", "inside"};
  info.action_dim = 2;
  info.privileged_dim = 3;
  info.obs_width = 8;
  Rng rng(1, 0);
  std::vector<io::EpisodeRecord> episodes(num_episodes);
  size_t bytes = 0;
  for (int64_t i = 0; i < num_episodes; ++i) {
    io::EpisodeRecord& e = episodes[static_cast<size_t>(i)];
    e.index = i;
    for (int64_t t = 0; t < steps; ++t) {
      for (int k = 0; k < 2; ++k) e.actions.push_back(static_cast<float>(rng.Normal()));
      for (int k = 0; k < 3; ++k) e.privileged.push_back(static_cast<float>(rng.Uniform()));
      if (i < 10) {
        for (int k = 0; k < 8; ++k) e.observations.push_back(static_cast<float>(rng.Uniform()));
      }
      e.modes.push_back(t < 400 ? 0 : 1);
      e.rewards.push_back(t < 400 ? 0.0f : 1.0f);
      e.costs.push_back(t < 400 ? 0.0804f : 0.0f);
    }
    e.truncated = true;
    bytes += 4 * (e.actions.size() + e.privileged.size() + e.observations.size() + e.modes.size() +
                  e.rewards.size() + e.costs.size()) +
             2 * static_cast<size_t>(steps);
  }
  const auto dir =
      std::filesystem::temp_directory_path() / ("lemca_bench_io_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / "rollouts.h5";

  const double write_s = BestSeconds(3, [&] { io::WriteRollouts(path, info, episodes); });
  double checksum = 0;
  const double read_s = BestSeconds(3, [&] {
    const io::RolloutsReader reader(path);
    for (const int64_t i : reader.indices()) checksum += reader.Read(i).rewards.back();
  });
  const double file_mb = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
  // the same bytes as one flat file, published the same way (temp, fsync, rename).
  const std::string flat(bytes, 'x');
  const double flat_s = BestSeconds(3, [&] { WriteFileAtomic(dir / "flat.bin", flat); });
  std::filesystem::remove_all(dir);

  Result r;
  r.metrics["episodes"] = static_cast<double>(num_episodes);
  r.metrics["steps"] = static_cast<double>(steps);
  r.metrics["write_s"] = write_s;
  r.metrics["read_all_s"] = read_s;
  r.metrics["file_mb"] = file_mb;
  r.metrics["flat_write_s"] = flat_s;
  r.metrics["ratio_write_vs_flat"] = write_s / flat_s;
  r.notes["checksum"] = std::to_string(checksum);
  r.notes["what"] = "rollouts.h5 write (publish incl. fsync) and full read of 1000x500 steps";
  return {r};
}

BenchRegistrar rollouts("io/rollouts_1000x500", Rollouts);

}  // namespace
}  // namespace lemca::bench
