// lemca ablation and the comparison page, end to end at the smoke budget, and the reports
// rendered in a real browser (headless Chromium): no missing image, no script or console
// error, the returned design named on the page. Chromium missing is a failure.
#include "jobs/report/compare.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <regex>

#include "engine/core/check.h"
#include "tests/jobs/run_util.h"

namespace lemca::jobs {
namespace {

namespace fs = std::filesystem;
using testing::Lemca;
using testing::ScratchDir;
using testing::Slurp;

constexpr const char* kChromium = "/usr/bin/chromium";

// the page as Chromium renders it (the DOM after the load event and its scripts).
std::string RenderedDom(const fs::path& page, const fs::path& scratch) {
  REQUIRE(fs::is_regular_file(kChromium));  // scripts/install-deps.sh installs chromium
  const fs::path out = scratch / (page.parent_path().filename().string() + ".dom");
  const testing::Child c = testing::Spawn(
      {kChromium, "--headless", "--disable-gpu", "--no-sandbox", "--virtual-time-budget=10000",
       "--user-data-dir=" + (scratch / "chromium").string(), "--dump-dom",
       "file://" + fs::absolute(page).string()},
      out);
  REQUIRE(testing::Wait(c) == 0);
  return Slurp(out);
}

// a number as the pages print it (%.4g).
std::string PageNumber(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.4g", v);
  return buf;
}

// the page's own check line (hidden): "page check: N images, missing: [...], errors: [...]".
std::string PageCheck(const std::string& dom) {
  std::smatch m;
  const std::regex line("<p id=\"lemca-check\" hidden=\"\">([^<]*)</p>");
  return std::regex_search(dom, m, line) ? m[1].str() : "(no page check: scripts did not run)";
}

TEST_CASE("lemca ablation runs variants x seeds as runs, and the pages render in a browser",
          "[ablation][e2e][browser][slow]") {
  const fs::path dir = ScratchDir("ablation");
  // a tiny experiment: one seed design, one offspring per generation, two variants.
  std::string config = Slurp(testing::SmokeConfig());
  config = std::regex_replace(config, std::regex("offspring: 2"), "offspring: 1");
  config = std::regex_replace(config, std::regex("seeds: \\[seeds/sector3.yaml.*\\]"),
                              "seeds: [seeds/sector3.yaml]");
  config = std::regex_replace(config, std::regex("target: 300"), "target: 0");  // all feasible
  { std::ofstream(dir / "tiny.yaml") << config; }
  const fs::path out = dir / "exp";
  const std::vector<std::string> args = {
      "ablation", "--config",   (dir / "tiny.yaml").string(), "--seeds", "1",          "--gen",
      "1",        "--variants", "ga+log,refine-latest+log",   "--out",   out.string(), "--quiet"};
  const auto first = Lemca(args, dir / "first.log");
  INFO(first.output);
  REQUIRE(first.rc == 0);
  for (const char* run : {"ga+log_s7", "refine-latest+log_s7"}) {
    CHECK(fs::is_regular_file(out / run / "gen_001" / "population.yaml"));
  }
  CHECK_THAT(Slurp(out / "refine-latest+log_s7" / "run.yaml"),
             Catch::Contains("variant: refine-latest+log"));
  const fs::path page = out / "report" / "index.html";
  REQUIRE(fs::is_regular_file(page));
  CHECK(fs::is_regular_file(out / "report" / "ablation.png"));
  const std::string html = Slurp(page);
  CHECK_THAT(html, Catch::Contains("Experiment grid") && Catch::Contains("refine-latest+log"));
  // the best-after-k table ends each run on its cheapest design (every design is feasible at
  // target 0), in the column of the longest run (both have two evaluations).
  const auto cmp = nlohmann::json::parse(Slurp(out / "report" / "compare.json"));
  REQUIRE(cmp["runs"].size() == 2);
  for (const auto& run : cmp["runs"]) {
    const std::string name = run["name"];
    REQUIRE(!run["designs"].empty());
    double cheapest = std::numeric_limits<double>::infinity();
    for (const auto& d : run["designs"]) cheapest = std::min(cheapest, d["R"].get<double>());
    const std::string quoted = std::regex_replace(name, std::regex("[+.]"), "\\$&");
    const std::regex row(
        "<tr><td>" + quoted +
        "</td><td>[^<]*</td>(?:<td>[^<]*</td>)*<td>([^<]*)</td><td>[0-9.]+</td></tr>");
    std::smatch m;
    REQUIRE(std::regex_search(html, m, row));
    CHECK(m[1].str() == PageNumber(cheapest));
  }

  // the comparison page and a run's page in the browser: every image loads, no error, and
  // the run's page names the design the run returns.
  std::string dom = RenderedDom(page, dir);
  CHECK(PageCheck(dom) == "page check: 2 images, missing: [], errors: []");
  const fs::path run_page = out / "ga+log_s7" / "report" / "index.html";
  REQUIRE(fs::is_regular_file(run_page));
  const auto data = nlohmann::json::parse(Slurp(out / "ga+log_s7" / "report" / "data.json"));
  const std::string returned = data["best_per_generation"].back()["id"];
  dom = RenderedDom(run_page, dir);
  // every plot of the page, the learning curves among them (learning_cpu.png where the train
  // logs have CPU-seconds), loaded; the design log and the feedback as tables, not text.
  const bool cpu =
      Slurp(out / "ga+log_s7" / "report" / "data.json").find("\"cpu_s\"") != std::string::npos;
  CHECK(PageCheck(dom) ==
        "page check: " + std::to_string(cpu ? 7 : 6) + " images, missing: [], errors: []");
  for (const char* png : {"plane.png", "best.png", "best_so_far.png", "learning.png",
                          "occupancy.png", "genealogy.png"}) {
    CHECK_THAT(dom, Catch::Contains(std::string("<img src=\"") + png + "\""));
  }
  CHECK(fs::is_regular_file(out / "ga+log_s7" / "report" / "learning.png"));
  CHECK_THAT(dom, Catch::Contains("Learning curves") && Catch::Contains("Returned design") &&
                      Catch::Contains(returned));
  CHECK_THAT(dom, Catch::Contains("<th>J at least</th>") && Catch::Contains("<th>mode</th>"));
  CHECK_THAT(dom, !Catch::Contains("<pre># Design log"));
  // the check sees a missing image (so it can fail)
  fs::remove(out / "ga+log_s7" / "report" / "genealogy.png");
  CHECK_THAT(PageCheck(RenderedDom(run_page, dir)),
             Catch::Contains("missing: [genealogy.png]") && Catch::Contains("failed to load"));

  // a rerun trains nothing; runs of another task are not compared
  const auto before = testing::Snap(out / "ga+log_s7" / "gen_001");
  const auto again = Lemca(args, dir / "again.log");
  REQUIRE(again.rc == 0);
  CHECK(testing::Snap(out / "ga+log_s7" / "gen_001") == before);
  // runs trained with different numbers of seeds are compared with a warning
  const fs::path three = dir / "three_seeds";
  fs::copy(out / "ga+log_s7", three, fs::copy_options::recursive);
  for (const fs::path& yaml : {three / "run.yaml", three / ".lemca" / "run.frozen.yaml"}) {
    const std::string text = Slurp(yaml);
    REQUIRE(text.find("msc-ppo: {budget: smoke, seeds: 0") != std::string::npos);
    std::ofstream(yaml) << std::regex_replace(text, std::regex("seeds: 0, monitor_input"),
                                              "seeds: 3, monitor_input");
  }
  const auto warned = Lemca(
      {"report", (out / "ga+log_s7").string(), three.string(), "--out", (dir / "warned").string()},
      dir / "warned.log");
  INFO(warned.output);
  REQUIRE(warned.rc == 0);
  CHECK_THAT(Slurp(dir / "warned" / "index.html"),
             Catch::Contains("different numbers of seeds (1 training seed(s): ga+log_s7; 3 "
                             "training seed(s): three_seeds)"));
  CHECK_THAT(Slurp(page), !Catch::Contains("Warning"));
  fs::create_directories(dir / "other");
  fs::copy_file(testing::SourceDir() / "tasks" / "cartpole-swingup" / "runs" / "default.yaml",
                dir / "other" / "run.yaml");
  const auto mixed = Lemca({"report", (out / "ga+log_s7").string(), (dir / "other").string(),
                            "--out", (dir / "mixed").string()},
                           dir / "mixed.log");
  CHECK(mixed.rc != 0);
  CHECK_THAT(mixed.output, Catch::Contains("runs of different tasks cannot be compared") &&
                               Catch::Contains("cartpole-swingup"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lemca::jobs
