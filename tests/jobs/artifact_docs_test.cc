// artifacts/README.md is what the files hold: a fresh smoke run's HDF5 files against the
// README's tables (scripts/check_artifact_docs.py, both ways), its CSV copies, and the README's
// python examples run as written in a folder holding that run.
#include <catch2/catch.hpp>
#include <regex>

#include "tests/jobs/run_util.h"

namespace lemca::jobs {
namespace {

namespace fs = std::filesystem;
using testing::Lemca;
using testing::Python;
using testing::ScratchDir;
using testing::Slurp;

// the ```python blocks of the README's "Reading the files" section.
std::vector<std::string> PythonExamples(const std::string& readme) {
  const size_t start = readme.find("### Reading the files");
  REQUIRE(start != std::string::npos);
  const std::string section = readme.substr(start, readme.find("\n## ", start) - start);
  std::vector<std::string> blocks;
  const std::regex block("```python\n([\\s\\S]*?)```");
  for (std::sregex_iterator it(section.begin(), section.end(), block), end; it != end; ++it) {
    blocks.push_back((*it)[1].str());
  }
  return blocks;
}

TEST_CASE("artifacts/README.md documents a smoke run's files, and its examples run as written",
          "[artifacts][e2e][slow]") {
  const fs::path dir = ScratchDir("artifact_docs");
  const fs::path run = dir / "artifacts" / "smoke";
  const auto gen = Lemca({"generation", "--run", run.string(), "--gen", "1", "--config",
                          testing::SmokeConfig().string(), "--quiet", "--no-report"},
                         dir / "gen.log");
  INFO(gen.output);
  REQUIRE(gen.rc == 0);
  const fs::path sector3 = run / "gen_000" / "designs" / "sector3";
  for (const fs::path& csv :
       {run / "archive.csv", sector3 / "train.csv", sector3 / "train_eval.csv",
        run / "gen_001" / "designs" / "g001_o0" / "train_eval.csv"}) {
    CHECK(fs::is_regular_file(csv));
  }

  const fs::path readme = testing::SourceDir() / "artifacts" / "README.md";
  const std::string checker =
      (testing::SourceDir() / "scripts" / "check_artifact_docs.py").string();
  const auto docs = Python({checker, run.string(), readme.string()}, dir, dir / "docs.log");
  INFO(docs.output);
  CHECK(docs.rc == 0);
  CHECK_THAT(docs.output, Catch::Contains("5 train.h5 checked: the README matches"));

  // the check fails on a README that lacks a row, and on one that has a row no file holds
  std::string text = Slurp(readme);
  const std::string row = "| `/iterations.entropy` |";
  REQUIRE(text.find(row) != std::string::npos);
  std::string bad = text;
  bad.replace(bad.find(row), row.size(), "| `/iterations.entropy_x` |");
  { std::ofstream(dir / "bad.md") << bad; }
  const auto wrong =
      Python({checker, run.string(), (dir / "bad.md").string()}, dir, dir / "bad.log");
  CHECK(wrong.rc == 1);
  CHECK_THAT(wrong.output, Catch::Contains("train.h5: /iterations.entropy is not documented") &&
                               Catch::Contains("train.h5: has no /iterations.entropy_x"));

  // ... and on one whose units are not the files'
  std::string units = text;
  const std::string j_mean = "| `/summary@J_mean` | f8 | J |";
  REQUIRE(units.find(j_mean) != std::string::npos);
  units.replace(units.find(j_mean), j_mean.size(), "| `/summary@J_mean` | f8 | steps |");
  { std::ofstream(dir / "units.md") << units; }
  const auto unit_check =
      Python({checker, run.string(), (dir / "units.md").string()}, dir, dir / "units.log");
  CHECK(unit_check.rc == 1);
  CHECK_THAT(unit_check.output,
             Catch::Contains("metrics.h5: /summary@J_mean has units 'J' and description 'mean "
                             "performance J over the evaluation episodes'"));

  // every python example of the README, as written, from the folder holding artifacts/smoke
  const std::vector<std::string> examples = PythonExamples(text);
  REQUIRE(examples.size() >= 2);
  for (size_t i = 0; i < examples.size(); ++i) {
    const fs::path file = dir / ("example_" + std::to_string(i) + ".py");
    { std::ofstream(file) << examples[i]; }
    const auto r = Python({file.string()}, dir, dir / ("example_" + std::to_string(i) + ".log"));
    INFO("example " << i << ":\n" << examples[i] << "\noutput:\n" << r.output);
    CHECK(r.rc == 0);
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lemca::jobs
