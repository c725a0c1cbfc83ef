// Tables: typed columns, appends, and the checks on both.
#include "engine/io/table.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "tests/engine/io/io_test_util.h"

namespace lemca::io::h5 {
namespace {

using lemca::testing::ErrorOf;
using lemca::testing::TempDir;

const Format kTest{"lemca-test", 1};

Table Sample() {
  Table t;
  t.AddInts("generation", {0, 0, 1})
      .AddStrings("design_id", {"g0-seed", "g0-b", "g1-θ"})
      .AddDoubles("J", {497.5, std::nan(""), -1.0})
      .AddBools("feasible", {true, false, true})
      .AddStrings("note", {"", "a longer status text", "x"});
  return t;
}

TEST_CASE("tables round-trip every column type", "[io][table]") {
  TempDir dir("table");
  const auto path = dir / "t.h5";
  File::Publish(path, kTest, [](Group& root) {
    WriteTable(root, "/runs/designs", Sample(), {.title = "designs"});
    WriteTable(root, "/zero", Table().AddDoubles("x", {}).AddStrings("s", {}));
  });
  const File file = File::Open(path, kTest);
  const Table t = ReadTable(file, "/runs/designs");
  CHECK(t.rows() == 3);
  CHECK(t.names() == std::vector<std::string>{"generation", "design_id", "J", "feasible", "note"});
  CHECK(t.Ints("generation") == std::vector<int64_t>{0, 0, 1});
  CHECK(t.Strings("design_id") == std::vector<std::string>{"g0-seed", "g0-b", "g1-θ"});
  CHECK(t.Doubles("J")[0] == 497.5);
  CHECK(std::isnan(t.Doubles("J")[1]));
  CHECK(t.Bools("feasible") == std::vector<bool>{true, false, true});
  CHECK(t.Strings("note") == std::vector<std::string>{"", "a longer status text", "x"});
  // the pytables marker attributes that h5py / pandas users see.
  const Dataset ds = file.OpenDataset("/runs/designs");
  CHECK(ds.GetString("CLASS") == "TABLE");
  CHECK(ds.GetString("TITLE") == "designs");
  CHECK(ds.GetString("FIELD_1_NAME") == "design_id");
  CHECK(ReadTable(file, "/zero").rows() == 0);

  const std::string where = path.string() + ": /runs/designs";
  CHECK(ErrorOf([&] { t.Doubles("generation"); }) ==
        where + ": column 'generation' is int64, not double");
  CHECK(ErrorOf([&] { t.Ints("missing"); }) == where + ": no column 'missing'");
}

TEST_CASE("tables grow by appending rows in any column order", "[io][table]") {
  TempDir dir("append");
  const auto path = dir / "t.h5";
  File::Publish(path, kTest, [](Group& root) {
    TableOptions small_chunks;
    small_chunks.chunk_rows = 2;
    WriteTable(root, "iterations", Table().AddInts("iter", {0}).AddDoubles("loss", {1.0}),
               small_chunks);
    for (int64_t i = 1; i < 5; ++i) {
      AppendTable(root, "iterations",
                  Table().AddDoubles("loss", {1.0 / (i + 1)}).AddInts("iter", {i}));
    }
    AppendTable(root, "iterations", Table().AddInts("iter", {}).AddDoubles("loss", {}));
  });
  const Table t = ReadTable(File::Open(path), "iterations");
  CHECK(t.Ints("iter") == std::vector<int64_t>{0, 1, 2, 3, 4});
  CHECK(t.Doubles("loss")[4] == 0.2);
}

TEST_CASE("bad tables and bad appends are errors naming the table", "[io][table]") {
  TempDir dir("badtable");
  const auto path = dir / "t.h5";
  const std::string where = path.string() + ": /t";
  auto with_table = [&](const std::function<void(Group&)>& fn) {
    return ErrorOf([&] {
      File::Publish(path, kTest, [&](Group& root) {
        WriteTable(root, "t", Table().AddInts("iter", {0}).AddStrings("s", {"abc"}));
        fn(root);
      });
    });
  };
  CHECK(with_table([](Group& root) {
          AppendTable(root, "t", Table().AddInts("iter", {1}).AddStrings("s", {"abcd"}));
        }) == where + ": a value of column 's' is longer than its width of 3 bytes");
  CHECK(with_table([](Group& root) { AppendTable(root, "t", Table().AddInts("iter", {1})); }) ==
        where + ": appending 1 columns to a table of 2");
  CHECK(with_table([](Group& root) {
          AppendTable(root, "t", Table().AddDoubles("iter", {1}).AddStrings("s", {"a"}));
        }) == where + ": column 'iter' does not hold double");
  CHECK(with_table([](Group& root) {
          WriteTable(root, "u", Table().AddInts("a", {1, 2}).AddInts("b", {1}));
        }) == path.string() + ": /u: column 'b' has 1 rows, column 'a' has 2");
  CHECK(with_table([](Group& root) {
          WriteTable(root, "u", Table().AddInts("a", {1}).AddInts("a", {1}));
        }) == path.string() + ": /u: duplicate column 'a'");
  CHECK(with_table([](Group& root) { WriteTable(root, "u", Table()); }) ==
        path.string() + ": /u: a table needs at least one column");
  CHECK_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace lemca::io::h5
