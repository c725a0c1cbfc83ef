// lemca export --minari: a real evaluation exported as a Minari dataset, read back by the
// checker of Minari's documented layout (scripts/check_minari.py: Minari is not in Debian),
// equal to the evaluation's rollouts.h5; the refusals; and the checker's own refusals.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "tests/jobs/run_util.h"

namespace lemca::jobs {
namespace {

namespace fs = std::filesystem;
using testing::Lemca;
using testing::Python;
using testing::Slurp;

const fs::path kChecker = testing::SourceDir() / "scripts" / "check_minari.py";

// sector7 trained on the smoke budget and evaluated on `episodes` episodes, in dir/sector7.
fs::path Evaluated(const fs::path& dir, int episodes) {
  const fs::path run = dir / "sector7";
  const fs::path design = testing::SourceDir() / "tasks/point-to-disk/seeds/sector7.yaml";
  const auto s = Lemca({"synthesize", design.string(), "--out", run.string(), "--budget", "smoke",
                        "--seed", "3", "--quiet"},
                       dir / "synthesize.log");
  INFO(s.output);
  REQUIRE(s.rc == 0);
  const auto e = Lemca({"evaluate", run.string(), "--episodes", std::to_string(episodes)},
                       dir / "evaluate.log");
  INFO(e.output);
  REQUIRE(e.rc == 0);
  return run;
}

testing::RunResult Check(const fs::path& root, const std::string& id, const fs::path& dir,
                         const std::string& name, const fs::path& rollouts = {}) {
  std::vector<std::string> args = {kChecker.string(), root.string(), id};
  if (!rollouts.empty()) args.insert(args.end(), {"--rollouts", rollouts.string()});
  return Python(args, dir, dir / (name + ".log"));
}

TEST_CASE("lemca export --minari writes the evaluation in Minari's layout, equal to rollouts.h5",
          "[export][e2e][slow]") {
  const fs::path dir = testing::ScratchDir("minari_export");
  // two evaluation batches (1024 + 6): the second batch's streams are exported too.
  const fs::path run = Evaluated(dir, 1030);
  const std::string rollouts = Slurp(run / "rollouts.h5");
  const auto x =
      Lemca({"export", run.string(), "--minari", (dir / "minari").string()}, dir / "export.log");
  INFO(x.output);
  REQUIRE(x.rc == 0);
  const auto j = nlohmann::json::parse(x.output);
  CHECK(j["dataset_id"] == "lemca/point-to-disk/sector7-v0");
  CHECK(j["episodes"] == 1030);
  CHECK(j["total_steps"] == 1030 * 500);  // every point-to-disk episode runs to the horizon
  CHECK(j["path"] == (dir / "minari/lemca/point-to-disk/sector7-v0/data").string());
  CHECK(Slurp(run / "rollouts.h5") == rollouts);  // the evaluation is read, not rewritten

  // the loader's layout, and the evaluation's rewards, flags, actions, modes and states.
  const auto ok =
      Check(dir / "minari", "lemca/point-to-disk/sector7-v0", dir, "check", run / "rollouts.h5");
  INFO(ok.output);
  CHECK(ok.rc == 0);
  CHECK_THAT(ok.output, Catch::Contains("ok, 1030 episodes, 515000 steps, equal to"));

  // T+1 observations, each episode its own seed, the spaces and env spec in metadata.json.
  const std::string probe = R"(
import h5py, json, sys
data = sys.argv[1]
meta = json.load(open(data + "/metadata.json"))
with h5py.File(data + "/main_data.hdf5", "r") as f:
    seeds = {int(f[k].attrs["seed"]) for k in f}
    g = f["episode_1029"]
    print(len(seeds), g["observations"].shape, g["infos/privileged"].shape,
          json.loads(meta["observation_space"])["shape"], json.loads(meta["env_spec"])["id"],
          meta["lemca"]["evaluation_seed"])
)";
  const auto p = Python({"-c", probe, j["path"].get<std::string>()}, dir, dir / "probe.log");
  INFO(p.output);
  CHECK(p.rc == 0);
  CHECK(p.output == "1030 (501, 2) (501, 3) [2] lemca/point-to-disk-v0 12345\n");

  // the first N episodes under another id.
  const auto five = Lemca({"export", run.string(), "--minari", (dir / "minari").string(),
                           "--episodes", "5", "--dataset-id", "test/first-five-v1"},
                          dir / "five.log");
  INFO(five.output);
  REQUIRE(five.rc == 0);
  const auto ok5 = Check(dir / "minari", "test/first-five-v1", dir, "check5", run / "rollouts.h5");
  INFO(ok5.output);
  CHECK(ok5.rc == 0);
  CHECK_THAT(ok5.output, Catch::Contains("ok, 5 episodes, 2500 steps"));
}

TEST_CASE("lemca export refuses bad input before any episode runs and keeps what exists",
          "[export][e2e][slow]") {
  const fs::path dir = testing::ScratchDir("minari_refusals");
  const fs::path run = Evaluated(dir, 40);
  const fs::path out = dir / "minari";
  auto Export = [&](const std::vector<std::string>& extra, const fs::path& from) {
    std::vector<std::string> args = {"export", from.string(), "--minari", out.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return Lemca(args, dir / "export.log");
  };

  auto r = Export({}, dir / "missing");
  CHECK(r.rc == 2);
  CHECK_THAT(r.output, Catch::Contains((dir / "missing").string() + ": no design.yaml"));
  const fs::path bare = dir / "unevaluated";
  fs::create_directories(bare);
  for (const char* f : {"design.yaml", "checkpoint.h5"}) fs::copy_file(run / f, bare / f);
  r = Export({}, bare);
  CHECK(r.rc == 2);
  CHECK_THAT(r.output, Catch::Contains(bare.string() + ": no rollouts.h5 (evaluate it first"));
  r = Export({"--episodes", "41"}, run);
  CHECK(r.rc == 2);
  CHECK_THAT(r.output, Catch::Contains("--episodes 41 is not in [1, 40]") &&
                           Catch::Contains("rollouts.h5 holds 40 episodes"));
  r = Export({"--episodes", "0"}, run);
  CHECK(r.rc == 2);
  CHECK_THAT(r.output, Catch::Contains("--episodes"));
  r = Export({"--dataset-id", "no version"}, run);
  CHECK(r.rc == 2);
  CHECK_THAT(r.output, Catch::Contains("dataset id 'no version' is not of the form"));
  CHECK(!fs::exists(out / "lemca"));

  // an existing dataset is never overwritten.
  REQUIRE(Export({}, run).rc == 0);
  const fs::path data = out / "lemca/point-to-disk/sector7-v0/data";
  const auto before = testing::Snap(data);
  r = Export({"--episodes", "3"}, run);
  CHECK(r.rc == 2);
  CHECK_THAT(r.output, Catch::Contains("sector7-v0: a dataset 'lemca/point-to-disk/sector7-v0' "
                                       "exists there"));
  CHECK(testing::Snap(data) == before);

  // a controller that is not the evaluated one: the episodes differ, nothing is written.
  const fs::path other = dir / "other";
  REQUIRE(Lemca({"synthesize", (run / "design.yaml").string(), "--out", other.string(), "--budget",
                 "smoke", "--seed", "4", "--quiet"},
                dir / "other.log")
              .rc == 0);
  fs::copy_file(other / "checkpoint.h5", run / "checkpoint.h5",
                fs::copy_options::overwrite_existing);
  r = Export({"--dataset-id", "test/swapped-v0"}, run);
  CHECK(r.rc == 2);
  CHECK_THAT(r.output, Catch::Contains("the controller is not the one evaluated"));
  CHECK(!fs::exists(out / "test"));
  CHECK(fs::is_empty(out / "lemca/point-to-disk") == false);
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    CHECK(e.path().filename().string().find(".tmp") == std::string::npos);
  }
}

TEST_CASE("the Minari layout checker rejects a broken dataset", "[export][slow]") {
  const fs::path dir = testing::ScratchDir("minari_checker");
  const fs::path run = Evaluated(dir, 4);
  REQUIRE(Lemca({"export", run.string(), "--minari", (dir / "good").string(), "--dataset-id",
                 "tt/d-v0"},
                dir / "export.log")
              .rc == 0);
  REQUIRE(Check(dir / "good", "tt/d-v0", dir, "good", run / "rollouts.h5").rc == 0);

  // each break, made with h5py / json on a copy, and what the checker says.
  const std::vector<std::pair<std::string, std::string>> breaks = {
      {R"(o = f["episode_2/observations"][:-1]; del f["episode_2/observations"]
f["episode_2/observations"] = o)",
       "/episode_2: observations of shape (500, 2), expected (501, 2)"},
      {R"(meta["total_episodes"] = 5)", "has no /episode_4 (total_episodes = 5)"},
      {R"(f.move("episode_1", "episode_x"))", "/episode_x is not one of episode_0 .. episode_3"},
      {R"(f["episode_0/actions"][3, 0] = 1.5)", "/episode_0: actions outside the action space"},
      {R"(f["episode_3/truncations"][7] = True)",
       "/episode_3: does not end on its last step and only there"},
      {R"(meta["minari_version"] = "0.3.0")", "minari_version '0.3.0' is not supported"},
      {R"(meta["env_spec"] = meta["env_spec"].replace('"kwargs"', '"kw"'))",
       "env_spec: fields EnvSpec does not take: ['kw']"},
      {R"(f["episode_1"].attrs["total_steps"] = 499)", "attr total_steps 499, T = 500"},
      {R"(f["episode_0/rewards"][10] += 1)", "/episode_0: rewards differs from"},
  };
  const std::string edit = R"(
import h5py, json, sys
data = sys.argv[1]
meta = json.load(open(data + "/metadata.json"))
with h5py.File(data + "/main_data.hdf5", "r+") as f:
    exec(sys.argv[2])
json.dump(meta, open(data + "/metadata.json", "w"))
)";
  int n = 0;
  for (const auto& [change, message] : breaks) {
    const fs::path root = dir / ("bad" + std::to_string(n++));
    fs::copy(dir / "good", root, fs::copy_options::recursive);
    const auto e =
        Python({"-c", edit, (root / "tt/d-v0/data").string(), change}, dir, dir / "edit.log");
    INFO(change << "\n" << e.output);
    REQUIRE(e.rc == 0);
    const auto c = Check(root, "tt/d-v0", dir, "bad", run / "rollouts.h5");
    INFO(c.output);
    CHECK(c.rc == 1);
    CHECK_THAT(c.output, Catch::Contains(message));
  }
  const auto missing = Check(dir / "good", "tt/other-v0", dir, "missing");
  CHECK(missing.rc == 1);
  CHECK_THAT(missing.output, Catch::Contains("tt/other-v0/data: does not exist"));
}

}  // namespace
}  // namespace lemca::jobs
