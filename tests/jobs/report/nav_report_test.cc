// clutter-nav through the pipeline's outputs (real processes): the generation table shows J
// as selection ranks it (inv_cpt90) with the task's metrics by name, and the report draws a
// `lemca sweep` under the run's designs (sweep.png, data.json "sweep", the frontier table).
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <sstream>

#include "engine/core/atomic_file.h"
#include "engine/io/artifacts.h"
#include "jobs/tree.h"
#include "tests/jobs/run_util.h"

namespace lemca::jobs {
namespace {

using namespace lemca::jobs::testing;

std::vector<std::string> Words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

}  // namespace

TEST_CASE("clutter-nav: the table names its metrics and the report draws the sweep",
          "[e2e][nav][slow]") {
  REQUIRE(fs::exists(LemcaBinary()));
  const fs::path dir = ScratchDir("nav_report");
  const fs::path run = dir / "run";
  const fs::path config = SourceDir() / "tasks" / "clutter-nav" / "runs" / "smoke.yaml";
  const RunResult gen = Lemca({"generation", "--run", run.string(), "--gen", "0", "--config",
                               config.string(), "--quiet", "--no-report"},
                              dir / "gen.log");
  INFO(gen.output);
  REQUIRE(gen.rc == 0);

  // the table: J is inv_cpt90 (not the success rate), then the metrics by name.
  std::istringstream lines(gen.output);
  std::string line, header;
  std::map<std::string, std::vector<std::string>> rows;
  while (std::getline(lines, line)) {
    if (line.rfind("id ", 0) == 0) header = line;
    if (line.rfind("q0", 0) == 0) rows[Words(line)[0]] = Words(line);
  }
  REQUIRE(Words(header) == std::vector<std::string>{"id", "parent", "J", "cpt90", "inv_cpt90",
                                                    "success_rate", "R/step", "feasible",
                                                    "status"});
  CHECK(gen.output.find("J is inv_cpt90") != std::string::npos);
  REQUIRE(rows.size() == 3);
  for (const auto& [id, words] : rows) {
    INFO(id);
    const io::MetricsSummary m = io::ReadMetrics(RunTree(run).design(0, id) / "metrics.h5");
    char j[32], inv[32], success[32];
    std::snprintf(j, sizeof(j), "%.1f", m.task_metrics.at("inv_cpt90"));
    std::snprintf(inv, sizeof(inv), "%.3f", m.task_metrics.at("inv_cpt90"));
    std::snprintf(success, sizeof(success), "%.3f", m.task_metrics.at("success_rate"));
    CHECK(words[2] == j);
    CHECK(words[4] == inv);
    CHECK(words[5] == success);
  }

  // a three-row sweep in the run folder, then the report.
  WriteFileAtomic(dir / "s.csv",
                  "R0,max_range,fov,n_samples,n_iters,horizon,period\n"
                  "2,10,1.0471975511965976,256,1,2,10\n"
                  "8,10,6.283185307179586,256,1,2,8\n"
                  "10,15,6.283185307179586,256,1,2,10\n");
  const RunResult sweep = Lemca({"sweep", (dir / "s.csv").string(), "--out",
                                 (run / "sweep").string(), "--episodes", "3", "--quiet"},
                                dir / "sweep.log");
  INFO(sweep.output);
  REQUIRE(sweep.rc == 0);
  const RunResult report = Lemca({"report", run.string()}, dir / "report.log");
  INFO(report.output);
  REQUIRE(report.rc == 0);
  const fs::path out = run / "report";
  CHECK(fs::is_regular_file(out / "sweep.png"));
  const std::string html = Slurp(out / "index.html");
  CHECK(html.find("<h2>Dense monolith sweep</h2>") != std::string::npos);
  CHECK(html.find("sweep.png") != std::string::npos);
  const auto data = nlohmann::json::parse(Slurp(out / "data.json"));
  REQUIRE(data.contains("sweep"));
  const auto& s = data["sweep"];
  REQUIRE(s["rows"].size() == 3);
  const auto table = io::ReadArchive(run / "sweep" / "sweep.h5");
  for (size_t i = 0; i < 3; ++i) {
    CHECK(s["rows"][i]["id"] == table[i].design_id);
    CHECK(s["rows"][i]["R"].get<double>() == table[i].R_per_step);
    CHECK(s["rows"][i]["inv_cpt90"].get<double>() == table[i].extra.at("inv_cpt90"));
  }
  // every frontier row meets the success bar; the designs are the run's seeds.
  for (const auto& id : s["frontier"]) {
    for (const auto& r : s["rows"]) {
      if (r["id"] == id) CHECK(r["success_rate"].get<double>() >= 0.8);
    }
  }
  CHECK(s["designs"].size() == 3);
  CHECK(s["target"].get<double>() == 30);
  // a report without a sweep has no section.
  fs::remove_all(run / "sweep");
  REQUIRE(Lemca({"report", run.string()}, dir / "report2.log").rc == 0);
  CHECK(Slurp(out / "index.html").find("Dense monolith sweep") == std::string::npos);
  fs::remove_all(dir);
}

}  // namespace lemca::jobs
