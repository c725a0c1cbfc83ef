// lemca report DIR... [--out DIR]: one run's report (SPEC §9), or the comparison page of
// several runs (several DIRs, or a folder of runs such as lemca ablation's), in --out when
// given; prints the page's path. A
// clutter-nav sweep (--sweep SWEEP_DIR, else DIR/sweep when it exists) is drawn in a run's
// report with its designs.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "jobs/cli/command.h"
#include "jobs/report/compare.h"
#include "jobs/report/report.h"

namespace lemca::cli {
namespace {

struct ReportArgs {
  std::vector<std::string> dirs;
  std::string out;
  std::string sweep;
};

const Registrar kReport(
    "report", "write a run's report, or the comparison of several runs", [](CLI::App* sub) {
      auto a = std::make_shared<ReportArgs>();
      sub->add_option("DIR", a->dirs, "run folder(s), or a folder of runs")
          ->required()
          ->transform(AbsoluteFolder);
      sub->add_option("--out", a->out,
                      "report folder (one run: default <run>/report; a comparison: default "
                      "<folder of runs>/report, or the first run's parent folder /comparison)")
          ->transform(AbsoluteFolder);
      sub->add_option("--sweep", a->sweep,
                      "a lemca sweep output folder to draw under a run's designs")
          ->transform(AbsoluteFolder);
      return [a]() {
        namespace fs = std::filesystem;
        if (a->dirs.size() == 1 && fs::is_regular_file(fs::path(a->dirs[0]) / "run.yaml")) {
          std::cout << (jobs::WriteReport(a->dirs[0], a->sweep, a->out) / "index.html").string()
                    << "\n";
          return 0;
        }
        std::vector<fs::path> runs;
        for (const auto& d : a->dirs) {
          for (const auto& r : jobs::ExpandRuns(d)) runs.push_back(r);
        }
        fs::path out = a->out;
        if (out.empty()) {
          out = a->dirs.size() == 1 ? fs::path(a->dirs[0]) / "report"
                                    : fs::path(a->dirs[0]).parent_path() / "comparison";
        }
        std::cout << (jobs::WriteComparison(runs, out) / "index.html").string() << "\n";
        return 0;
      };
    });

}  // namespace
}  // namespace lemca::cli
