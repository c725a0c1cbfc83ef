// lemca sweep's core (tasks/clutter-nav/clutter_nav_sweep.h): the shipped grid file, bad rows
// named by line, a sweep that resumes keeping its finished rows, the archive-shaped table and
// the Pareto frontier.
#include "tasks/clutter-nav/clutter_nav_sweep.h"

#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>

#include "engine/core/atomic_file.h"
#include "engine/core/check.h"
#include "engine/io/artifacts.h"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using namespace lemca;

namespace {

fs::path TempDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("lemca_sweep_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

}  // namespace

TEST_CASE("the shipped sweep file is the paper's 768-point grid", "[tasks][nav][sweep]") {
  const std::vector<nav::Configuration> grid = nav::MonolithGrid();
  const std::vector<nav::Configuration> file =
      nav::ReadSweepFile(fs::path(LEMCA_SOURCE_DIR) / "tasks/clutter-nav/sweeps/monolith768.csv");
  REQUIRE(file.size() == 768);
  for (size_t i = 0; i < grid.size(); ++i) {
    CHECK(file[i].r0 == grid[i].r0);
    CHECK(file[i].fov == grid[i].fov);
    CHECK(file[i].n_samples == grid[i].n_samples);
    CHECK(file[i].period == grid[i].period);
  }
}

TEST_CASE("a sweep file with a bad row is named by line", "[tasks][nav][sweep]") {
  const fs::path dir = TempDir("bad");
  const std::string header = "R0,max_range,fov,n_samples,n_iters,horizon,period\n";
  const auto bad = [&](const std::string& body) {
    WriteFileAtomic(dir / "s.csv", header + body);
    return [&] { nav::ReadSweepFile(dir / "s.csv"); };
  };
  CHECK_THROWS_WITH(bad("2,10,1.0471975511965976,256,1,2,1\n8,10,2,300,1,2,4\n")(),
                    Contains("s.csv:3: ") && Contains("'n_samples'"));
  CHECK_THROWS_WITH(bad("# c\n2,10,1.2,256,1,2\n")(), Contains("s.csv:3: 6 values, expected 7"));
  CHECK_THROWS_WITH(bad("2,ten,1.2,256,1,2,1\n")(),
                    Contains("s.csv:2: max_range: 'ten' is not a number"));
  CHECK_THROWS_WITH(bad("2,10,1.2,256,1,2,0\n")(), Contains("s.csv:2: ") && Contains("'period'"));
  CHECK_THROWS_WITH(bad("2,10,1.2,0,1,2,1\n")(), Contains("s.csv:2: ") && Contains("'n_samples'"));
  CHECK_THROWS_WITH(bad("2,10,1.2,256,1,0,1\n")(), Contains("s.csv:2: ") && Contains("'horizon'"));
  WriteFileAtomic(dir / "s.csv", "R0,fov\n");
  CHECK_THROWS_WITH(nav::ReadSweepFile(dir / "s.csv"), Contains("s.csv:1: the header must be"));
  fs::remove_all(dir);
}

TEST_CASE("a killed sweep resumes with its finished rows kept", "[tasks][nav][sweep]") {
  const fs::path dir = TempDir("run");
  WriteFileAtomic(dir / "s.csv",
                  "R0,max_range,fov,n_samples,n_iters,horizon,period\n"
                  "2,10,1.0471975511965976,256,1,2,10\n"
                  "8,10,6.283185307179586,256,1,2,8\n"
                  "10,15,6.283185307179586,256,1,2,10\n");
  nav::SweepOptions options;
  options.episodes = 3;
  std::vector<int> evaluated;
  options.on_row = [&](int i, double) { evaluated.push_back(i); };
  const std::vector<nav::SweepRow> first = nav::RunSweep(dir / "s.csv", dir / "out", options);
  CHECK(evaluated == std::vector<int>{0, 1, 2});
  REQUIRE(first.size() == 3);
  CHECK(first[0].cost == Approx(0.25));

  // "killed" after row 0: rows 1 and 2 lost; the rerun evaluates only them, row 0 is kept.
  fs::remove(dir / "out/rows/row_1.yaml");
  fs::remove(dir / "out/rows/row_2.yaml");
  evaluated.clear();
  const std::vector<nav::SweepRow> second = nav::RunSweep(dir / "s.csv", dir / "out", options);
  CHECK(evaluated == std::vector<int>{1, 2});
  for (int i = 0; i < 3; ++i) {
    CHECK(second[i].success_rate == first[i].success_rate);  // same seed, same worlds
    CHECK(second[i].inv_cpt90 == first[i].inv_cpt90);
  }
  // a changed episode count is not the same row.
  options.episodes = 2;
  evaluated.clear();
  nav::RunSweep(dir / "s.csv", dir / "out", options);
  CHECK(evaluated.size() == 3);

  const std::vector<io::ArchiveRow> table = io::ReadArchive(dir / "out/sweep.h5");
  REQUIRE(table.size() == 3);
  CHECK(table[1].design_id == "grid_1");
  CHECK(table[1].extra.at("R0") == 8);
  CHECK(table[1].extra.at("episodes") == 2);
  CHECK(fs::exists(dir / "out/frontier.yaml"));
  fs::remove_all(dir);
}

TEST_CASE("the sweep frontier keeps cheaper rows only when they collide less",
          "[tasks][nav][sweep]") {
  const auto row = [](double cost, double success, double inv) {
    nav::SweepRow r;
    r.cost = cost;
    r.success_rate = success;
    r.inv_cpt90 = inv;
    return r;
  };
  const std::vector<nav::SweepRow> rows = {row(5, 0.9, 20),  row(1, 0.9, 10),  row(2, 0.5, 99),
                                           row(3, 0.85, 10), row(8, 0.95, 50), row(9, 1, 40)};
  CHECK(nav::ParetoFrontier(rows) == std::vector<int>{1, 0, 4});
}
