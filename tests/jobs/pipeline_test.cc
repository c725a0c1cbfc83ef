// End to end with real processes (smoke budget): `lemca generation` on point-to-disk writes
// the SPEC §7 tree, a rerun does nothing, `lemca stage` redoes exactly one job, changed
// inputs rerun only their dependents, kill -9 at any moment resumes without retraining
// finished designs, and the report is written.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <set>

#include "engine/io/artifacts.h"
#include "jobs/tree.h"
#include "tests/jobs/run_util.h"

namespace lemca::jobs {
namespace {

using namespace lemca::jobs::testing;

const std::vector<std::string> kSeeds = {"sector3", "sector10_sigma0.2", "gps_0.01"};
const std::vector<std::string> kDesignFiles = {"design.yaml", "validation.txt", "checkpoint.h5",
                                               "train.h5",    "rollouts.h5",    "metrics.h5"};

std::vector<std::string> GenerationArgs(const fs::path& run, int gen) {
  return {"generation",        "--run",    run.string(),           "--gen",
          std::to_string(gen), "--config", SmokeConfig().string(), "--quiet"};
}

// files that differ between two snapshots (changed, added or removed).
std::set<std::string> Changed(const Snapshot& a, const Snapshot& b) {
  std::set<std::string> out;
  for (const auto& [k, v] : a) {
    auto it = b.find(k);
    if (it == b.end() || it->second != v) out.insert(k);
  }
  for (const auto& [k, v] : b) {
    if (!a.count(k)) out.insert(k);
  }
  return out;
}

int CountEvaluated(const fs::path& designs) {
  int n = 0;
  std::error_code ec;
  for (const auto& d : fs::directory_iterator(designs, ec)) {
    n += fs::exists(d.path() / ".lemca" / "evaluate.json");
  }
  return n;
}

}  // namespace

TEST_CASE("a smoke run writes the SPEC tree and reruns and single stages and the report work",
          "[e2e][slow]") {
  REQUIRE(fs::exists(LemcaBinary()));
  const fs::path dir = ScratchDir("pipeline");
  const fs::path run = dir / "run";
  const RunTree tree(run);

  // generation 1 runs generation 0 first, named by a relative path (as make names it): the
  // stages the driver spawns must fingerprint the same files as the driver.
  const RunResult first = Lemca(GenerationArgs(fs::relative(run), 1), dir / "first.log");
  INFO(first.output);
  REQUIRE(first.rc == 0);
  CHECK(first.output.find("generation 1 of " + run.string()) != std::string::npos);
  CHECK(first.output.find("id                    parent") != std::string::npos);
  CHECK(first.output.find("report: " + (run / "report" / "index.html").string()) !=
        std::string::npos);
  WARN("smoke generation 0+1 wall time: " << first.wall_s << " s");

  // the tree, exactly as SPEC §7 names it.
  CHECK(fs::is_regular_file(tree.run_yaml()));
  CHECK(fs::is_regular_file(tree.archive()));
  for (int g = 0; g <= 1; ++g) {
    CHECK(fs::is_regular_file(tree.plan(g)));
    CHECK(fs::is_regular_file(tree.design_log(g)));
    CHECK(fs::is_regular_file(tree.population(g)));
  }
  for (const auto& id : kSeeds) {
    for (const auto& f : kDesignFiles) {
      INFO(id << "/" << f);
      CHECK(fs::is_regular_file(tree.design(0, id) / f));
    }
    const io::MetricsSummary m = io::ReadMetrics(tree.design(0, id) / "metrics.h5");
    CHECK(m.J_mean >= 0.0);
    CHECK(m.J_mean <= 500.0);
    CHECK(m.R_per_step_mean > 0.0);
  }
  for (const std::string id : {"g001_o0", "g001_o1"}) {
    CHECK(fs::is_regular_file(tree.design(1, id) / "design.yaml"));
    CHECK(fs::is_regular_file(tree.design(1, id) / "validation.txt"));
    CHECK(fs::is_regular_file(tree.design(1, id) / "proposal" / "diff.patch"));
    CHECK(Slurp(tree.design(1, id) / "validation.txt") == "ok\n");
    CHECK(fs::is_regular_file(tree.design(1, id) / "metrics.h5"));
    CHECK(Slurp(tree.design(1, id) / "design.yaml").find("rationale: |") != std::string::npos);
  }
  const auto archive = io::ReadArchive(tree.archive());
  REQUIRE(archive.size() == 5);
  std::set<std::string> seed_ids(kSeeds.begin(), kSeeds.end());
  for (const auto& row : archive) {
    if (row.generation == 0) {
      CHECK(seed_ids.count(row.design_id));
      CHECK(row.parent_id.empty());
    } else {
      CHECK(row.generation == 1);
      CHECK(seed_ids.count(row.parent_id));
    }
    CHECK(row.status == "ok");
    CHECK(row.valid);
  }
  CHECK(Slurp(tree.population(1)).find("rank: 5") != std::string::npos);
  CHECK(Slurp(tree.design_log(1)).find("# Design log after generation 1") != std::string::npos);

  // a rerun of a finished generation touches nothing and is quick.
  const Snapshot before = Snap(run, {"report/"});
  auto args = GenerationArgs(run, 1);
  args.push_back("--no-report");
  const RunResult again = Lemca(args, dir / "again.log");
  INFO(again.output);
  REQUIRE(again.rc == 0);
  CHECK(Changed(before, Snap(run, {"report/"})).empty());
  CHECK(again.wall_s < 10.0);
  WARN("rerun of a finished generation: " << again.wall_s << " s");

  // stage evaluate --design redoes that evaluation only, with the same numbers.
  const io::MetricsSummary old_metrics = io::ReadMetrics(tree.design(0, "sector3") / "metrics.h5");
  const RunResult stage = Lemca(
      {"stage", "evaluate", "--run", run.string(), "--gen", "0", "--design", "sector3", "--quiet"},
      dir / "stage.log");
  INFO(stage.output);
  REQUIRE(stage.rc == 0);
  CHECK(stage.output.find("gen 0 sector3 evaluate: ok") != std::string::npos);
  const Snapshot after_stage = Snap(run, {"report/"});
  const auto changed = Changed(before, after_stage);
  CHECK(changed == std::set<std::string>{"gen_000/designs/sector3/.lemca/evaluate.json",
                                         "gen_000/designs/sector3/metrics.h5",
                                         "gen_000/designs/sector3/rollouts.h5"});
  const io::MetricsSummary new_metrics = io::ReadMetrics(tree.design(0, "sector3") / "metrics.h5");
  CHECK(new_metrics.J_mean == old_metrics.J_mean);
  CHECK(new_metrics.R_per_step_mean == old_metrics.R_per_step_mean);

  // the re-evaluation measured the same values, so nothing downstream reruns (metrics are
  // fingerprinted by value, upstream jobs by outcome).
  const RunResult follow = Lemca(args, dir / "follow.log");
  INFO(follow.output);
  REQUIRE(follow.rc == 0);
  CHECK(Changed(after_stage, Snap(run, {"report/"})).empty());

  // a hand-broken design: only its own chain and the summaries rerun; it is recorded
  // invalid with the validator's message, nothing is trained for it, the generation goes on.
  const fs::path broken = tree.design(1, "g001_o1");
  {
    std::ofstream out(broken / "design.yaml");
    out << "task: point-to-disk\nname: broken\nmodes:\n  m:\n    sensors: [{type: Sonar}]\n";
  }
  const Snapshot before_break = Snap(run, {"report/"});
  const RunResult rebroken = Lemca(args, dir / "broken.log");
  INFO(rebroken.output);
  REQUIRE(rebroken.rc == 0);
  CHECK(rebroken.output.find("g001_o1               sector") != std::string::npos);
  CHECK(rebroken.output.find("invalid: ") != std::string::npos);
  for (const auto& f : Changed(before_break, Snap(run, {"report/"}))) {
    INFO(f);
    const bool allowed = f.rfind("gen_001/designs/g001_o1/", 0) == 0 ||
                         f == "gen_001/.lemca/summarize.json" ||
                         f == "gen_001/.lemca/survive.json" || f == "gen_001/design_log.md" ||
                         f == "gen_001/population.yaml" || f == "archive.h5" || f == "archive.csv";
    CHECK(allowed);
  }
  CHECK(Slurp(broken / "validation.txt").find("design.yaml:5:") != std::string::npos);
  CHECK_FALSE(fs::exists(broken / "checkpoint.h5"));
  CHECK(Slurp(broken / ".lemca" / "synthesize.json").find("\"outcome\": \"skipped\"") !=
        std::string::npos);
  bool seen_invalid = false;
  for (const auto& row : io::ReadArchive(tree.archive())) {
    if (row.design_id != "g001_o1") continue;
    seen_invalid = true;
    CHECK_FALSE(row.valid);
    CHECK(row.status.rfind("invalid: ", 0) == 0);
  }
  CHECK(seen_invalid);
  CHECK(Slurp(tree.population(1)).find("g001_o1") == std::string::npos);

  // archive.h5 is derived from every summarized generation: an edited J_mean is put back and
  // a deleted archive is remade with generation 1's rows too, and no job reruns.
  {
    std::vector<io::ArchiveRow> rows = io::ReadArchive(tree.archive());
    REQUIRE(rows.size() == 5);
    const double j = rows[0].J_mean;
    rows[0].J_mean = 999.0;
    io::WriteArchive(tree.archive(), rows);
    const Snapshot edited = Snap(run, {"report/", "archive."});
    const RunResult fixed = Lemca(args, dir / "archive_edited.log");
    INFO(fixed.output);
    REQUIRE(fixed.rc == 0);
    CHECK_THAT(fixed.output, Catch::Contains("archive.h5 rebuilt from 5 rows") &&
                                 Catch::Contains("its rows differ from the run's results"));
    CHECK(io::ReadArchive(tree.archive())[0].J_mean == j);
    fs::remove(tree.archive());
    const RunResult remade = Lemca(args, dir / "archive_deleted.log");
    INFO(remade.output);
    REQUIRE(remade.rc == 0);
    CHECK_THAT(remade.output, Catch::Contains("rebuilt from 5 rows") && Catch::Contains("missing"));
    int gen1 = 0;
    for (const auto& row : io::ReadArchive(tree.archive())) gen1 += row.generation == 1;
    CHECK(gen1 == 2);
    CHECK(Changed(edited, Snap(run, {"report/", "archive."})).empty());
  }

  // the report: an offline page with the plots beside it.
  const RunResult report = Lemca({"report", run.string()}, dir / "report.log");
  INFO(report.output);
  REQUIRE(report.rc == 0);
  CHECK(report.output == (run / "report" / "index.html").string() + "\n");
  const std::string html = Slurp(run / "report" / "index.html");
  for (const char* png : {"plane.png", "best.png", "occupancy.png", "genealogy.png"}) {
    INFO(png);
    CHECK(fs::is_regular_file(run / "report" / png));
    CHECK(html.find(png) != std::string::npos);
  }
  CHECK(html.find("diff against parent") != std::string::npos);
  // each evaluated design shows the designers' feedback table (metrics.h5 /feedback).
  CHECK(html.find("rollout feedback") != std::string::npos);
  CHECK(html.find("steps to the first reward") != std::string::npos);
  // the verdict names the cheapest seed that meets the target (what an offspring must beat).
  CHECK(html.find("Against the monolith frontier at the target") != std::string::npos);
  const auto data = nlohmann::json::parse(Slurp(run / "report" / "data.json"));
  std::string cheapest;
  double cheapest_r = 0.0;
  for (const auto& d : data["designs"]) {
    if (d["generation"] != 0 || !d["feasible"].get<bool>()) continue;
    if (cheapest.empty() || d["R"].get<double>() < cheapest_r) {
      cheapest = d["id"].get<std::string>();
      cheapest_r = d["R"].get<double>();
    }
  }
  if (cheapest.empty()) {
    CHECK(html.find("No seed monolith meets") != std::string::npos);
  } else {
    CHECK(data["frontier"]["cheapest_feasible_seed"] == cheapest);
    CHECK(html.find("The cheapest seed monolith that meets") != std::string::npos);
  }
  // the report of an unchanged run is not redrawn.
  const Snapshot drawn = Snap(run / "report");
  REQUIRE(Lemca({"report", run.string()}, dir / "report2.log").rc == 0);
  CHECK(Snap(run / "report") == drawn);
  CHECK(html.find("http") == std::string::npos);  // nothing fetched from the network
  fs::remove_all(dir);
}

TEST_CASE("kill -9 at any moment then rerun resumes with finished designs untouched",
          "[e2e][slow]") {
  REQUIRE(fs::exists(LemcaBinary()));
  const fs::path dir = ScratchDir("kill");
  const fs::path run = dir / "run";
  const RunTree tree(run);
  std::vector<std::string> argv = {LemcaBinary().string()};
  for (const auto& a : GenerationArgs(run, 1)) argv.push_back(a);
  argv.push_back("--no-report");

  // two kills: once some seed is evaluated, and once generation 1 has started training.
  std::map<std::string, Snapshot> finished;
  const std::vector<std::function<bool()>> moments = {
      [&] { return CountEvaluated(tree.designs(0)) >= 1; },
      [&] { return fs::exists(tree.design(1, "g001_o0") / ".lemca" / "validate.json"); },
  };
  for (size_t k = 0; k < moments.size(); ++k) {
    const Child child = Spawn(argv, dir / ("killed" + std::to_string(k) + ".log"));
    bool killed = false;
    for (int i = 0; i < 6000 && !killed; ++i) {
      int status = 0;
      if (::waitpid(child.pid, &status, WNOHANG) == child.pid) {
        FAIL("the run finished before the kill: " << Slurp(child.output));
      }
      if (moments[k]()) {
        ::kill(child.pid, SIGKILL);
        Wait(child);
        killed = true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    REQUIRE(killed);
    // what was evaluated at the kill must survive every rerun untouched.
    for (int g = 0; g <= 1; ++g) {
      std::error_code ec;
      for (const auto& d : fs::directory_iterator(tree.designs(g), ec)) {
        if (fs::exists(d.path() / ".lemca" / "evaluate.json") && !finished.count(d.path())) {
          finished[d.path()] = Snap(d.path());
        }
      }
    }
  }
  REQUIRE_FALSE(finished.empty());

  const RunResult resumed =
      Lemca(std::vector<std::string>(argv.begin() + 1, argv.end()), dir / "resumed.log");
  INFO(resumed.output);
  REQUIRE(resumed.rc == 0);
  for (const auto& [design, snap] : finished) {
    INFO(design);
    CHECK(Snap(design) == snap);
  }
  CHECK(io::ReadArchive(tree.archive()).size() == 5);
  // no temp file of an interrupted write is left where a reader would look.
  for (const auto& e : fs::recursive_directory_iterator(run)) {
    INFO(e.path());
    CHECK(e.path().filename().string().find(".tmp.") == std::string::npos);
  }
  fs::remove_all(dir);
}

}  // namespace lemca::jobs
