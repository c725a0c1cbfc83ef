// The HDF5 layer: datasets, attributes, groups, format stamps, corrupt files, atomic publish.
#include "engine/io/h5.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>

#include "engine/core/rng.h"
#include "tests/engine/io/io_test_util.h"

namespace lemca::io::h5 {
namespace {

using lemca::testing::CountFiles;
using lemca::testing::ErrorOf;
using lemca::testing::TempDir;

const Format kTest{"lemca-test", 3};

TEST_CASE("datasets of every element type round-trip with their shapes", "[io][h5]") {
  TempDir dir("datasets");
  const auto path = dir / "d.h5";
  const std::vector<float> f = {1.5f, -2.25f, 3.0f, 4.0f, 5.0f, 6.5f};
  const std::vector<double> d = {M_PI, -1e300, 0.0};
  const std::vector<int32_t> i32 = {-7, 0, 2147483647};
  const std::vector<int64_t> i64 = {-(int64_t{1} << 60), 42};
  const std::vector<uint8_t> u8 = {0, 255, 17};
  const std::vector<bool> flags = {true, false, false, true};
  std::vector<float> big(5000 * 3);
  for (size_t i = 0; i < big.size(); ++i) big[i] = static_cast<float>(i % 97) * 0.5f;
  File::Publish(path, kTest, [&](Group& root) {
    root.Write("a/b/floats", f, {2, 3});
    root.Write("doubles", d);
    root.Write("ints32", i32);
    root.Write("ints64", i64);
    root.Write("bytes", u8);
    root.WriteBools("flags", flags);
    root.Write("big", big, {5000, 3}, {.compress = true});
    root.Write("grow", f, {6}, {.extendible = true});
    root.Write("empty", std::vector<float>{}, {0, 4});
    root.Write("empty_packed", std::vector<float>{}, {0, 4}, {.compress = true});
    root.Write("empty_grow", std::vector<float>{}, {0, 4}, {.extendible = true});
  });

  const File file = File::Open(path, kTest);
  Dims shape;
  CHECK(file.Read<float>("/a/b/floats", {2, 3}, &shape) == f);
  CHECK(shape == Dims{2, 3});
  CHECK(file.Read<float>("a/b/floats", {kAnyDim, 3}) == f);
  CHECK(file.Read<double>("doubles") == d);
  CHECK(file.Read<int32_t>("ints32") == i32);
  CHECK(file.Read<int64_t>("ints64") == i64);
  CHECK(file.Read<uint8_t>("bytes") == u8);
  CHECK(file.ReadBools("flags", {4}) == flags);
  CHECK(file.Read<float>("big", {5000, 3}) == big);
  CHECK(file.Read<float>("grow") == f);
  CHECK(file.Read<float>("empty", {0, 4}).empty());
  CHECK(file.Read<float>("empty_packed", {0, 4}).empty());
  CHECK(file.Read<float>("empty_grow", {0, 4}).empty());
  // within a class, values widen: int32 as int64, float as double.
  CHECK(file.Read<int64_t>("ints32") == std::vector<int64_t>{-7, 0, 2147483647});
  CHECK(file.Read<double>("a/b/floats")[1] == -2.25);
  CHECK(file.OpenDataset("a/b/floats").dtype() == "f4");
  CHECK(file.OpenDataset("flags").dtype() == "bool");
  CHECK(file.OpenDataset("bytes").dtype() == "u1");
}

TEST_CASE("reading checks shape, class and range with messages naming file and path", "[io][h5]") {
  TempDir dir("shape");
  const auto path = dir / "s.h5";
  File::Publish(path, kTest, [&](Group& root) {
    root.Write("x", std::vector<float>(6, 1.0f), {2, 3});
    root.Write("wide", std::vector<int64_t>{1, 2});
  });
  const File file = File::Open(path);
  const std::string p = path.string();
  CHECK(ErrorOf([&] {
          file.Read<float>("x", {3, 2});
        }) == p + ": /x: expected shape (3, 2), found (2, 3)");
  CHECK(ErrorOf([&] { file.Read<float>("x", {kAnyDim}); }) ==
        p + ": /x: expected shape (*,), found (2, 3)");
  CHECK(ErrorOf([&] { file.Read<int32_t>("x"); }) ==
        p + ": /x: expected integer values, found float");
  CHECK(ErrorOf([&] { file.Read<int32_t>("wide"); }) ==
        p + ": /wide: 64-bit integers do not fit the 32-bit values requested");
  CHECK(ErrorOf([&] { file.Read<float>("nope/x"); }) == p + ": missing dataset /nope/x");
  CHECK(ErrorOf([&] { file.OpenGroup("x"); }) == p + ": /x is not a group");
  CHECK(ErrorOf([&] { file.Read<float>("a//b"); }) == p + ": invalid object path 'a//b'");
}

TEST_CASE("writing rejects bad shapes and existing names", "[io][h5]") {
  TempDir dir("badwrite");
  const auto path = dir / "w.h5";
  const std::string p = path.string();
  CHECK(ErrorOf([&] {
          File::Publish(path, kTest, [](Group& root) {
            root.Write("x", std::vector<float>(5), {2, 3});
          });
        }) == p + ": /x: 5 values do not fill shape (2, 3)");
  CHECK(ErrorOf([&] {
          File::Publish(path, kTest, [](Group& root) {
            root.Write("x", std::vector<float>(2));
            root.Write("x", std::vector<float>(2));
          });
        }) == p + ": /x: already exists");
  CHECK_FALSE(std::filesystem::exists(path));
}

TEST_CASE("attributes round-trip: numbers, lists, utf-8 strings", "[io][h5]") {
  TempDir dir("attrs");
  const auto path = dir / "a.h5";
  const std::string yaml = "modes:\n  approach: {sensors: []}\n  θ-mode: {}\n";
  File::Publish(path, kTest, [&](Group& root) {
    Group g = root.CreateGroup("x/y");
    g.SetDouble("pi", M_PI);
    g.SetInt("big", int64_t{1} << 62);
    g.SetString("yaml", yaml);
    g.SetString("empty", "");
    g.SetStrings("names", {"approach", "inside", "θ"});
    g.SetStrings("none", {});
    g.SetInts("sizes", {3, 64, 64, 2});
    g.SetDoubles("xs", {0.5, -0.25});
    g.SetInt("replaced", 1);
    g.SetString("replaced", "now a string");
    Dataset ds = g.Write("data", std::vector<float>{1, 2});
    ds.SetString("unit", "m/s");
  });

  const File file = File::Open(path, kTest);
  const Group g = file.OpenGroup("/x/y");
  CHECK(g.GetDouble("pi") == M_PI);
  CHECK(g.GetInt("big") == int64_t{1} << 62);
  CHECK(g.GetDouble("big") == std::ldexp(1.0, 62));
  CHECK(g.GetString("yaml") == yaml);
  CHECK(g.GetString("empty").empty());
  CHECK(g.GetStrings("names") == std::vector<std::string>{"approach", "inside", "θ"});
  CHECK(g.GetStrings("none").empty());
  CHECK(g.GetInts("sizes") == std::vector<int64_t>{3, 64, 64, 2});
  CHECK(g.GetDoubles("xs") == std::vector<double>{0.5, -0.25});
  CHECK(g.GetString("replaced") == "now a string");
  CHECK(g.TypeOfAttr("pi") == AttrType::kDouble);
  CHECK(g.TypeOfAttr("big") == AttrType::kInt);
  CHECK(g.TypeOfAttr("names") == AttrType::kStrings);
  CHECK(g.TypeOfAttr("sizes") == AttrType::kInts);
  CHECK(g.AttrNames() == std::vector<std::string>{"big", "empty", "names", "none", "pi", "replaced",
                                                  "sizes", "xs", "yaml"});
  CHECK(file.OpenDataset("x/y/data").GetString("unit") == "m/s");
  // the stamps every file carries.
  CHECK(file.GetString("format") == "lemca-test");
  CHECK(file.GetInt("format_version") == 3);
  CHECK(file.GetString("code_version") == CodeVersion());
  CHECK(file.GetString("created_utc").size() == 20);

  const std::string where = path.string() + ": /x/y";
  CHECK(ErrorOf([&] { g.GetInt("missing"); }) == where + ": missing attribute 'missing'");
  CHECK(ErrorOf([&] { g.GetInt("pi"); }) == where + ": attribute 'pi' is not an integer");
  CHECK(ErrorOf([&] { g.GetString("sizes"); }) == where + ": attribute 'sizes' is not a string");
  CHECK(ErrorOf([&] { g.GetDouble("yaml"); }) == where + ": attribute 'yaml' is not a number");
}

TEST_CASE("groups: intermediate creation, existence and listing", "[io][h5]") {
  TempDir dir("groups");
  const auto path = dir / "g.h5";
  File::Publish(path, kTest, [&](Group& root) {
    Group deep = root.CreateGroup("/a/b/c");
    CHECK(deep.path() == "/a/b/c");
    Group again = root.CreateGroup("a/b");  // opens the existing one
    again.Write("c2", std::vector<int32_t>{1});
    deep.Write("leaf", std::vector<int32_t>{2});
    CHECK(root.OpenGroup("a").Resolve("b/c") == "/a/b/c");
  });
  const File file = File::Open(path);
  CHECK(file.Has("/a/b/c/leaf"));
  CHECK_FALSE(file.Has("/a/x/c"));
  CHECK(file.IsGroup("a/b"));
  CHECK(file.IsDataset("a/b/c2"));
  CHECK_FALSE(file.IsDataset("a/b"));
  CHECK(file.OpenGroup("a/b").Children() == std::vector<std::string>{"c", "c2"});
  CHECK(file.Children() == std::vector<std::string>{"a"});
}

TEST_CASE("a reader checks format and version first, verbatim messages", "[io][h5]") {
  TempDir dir("format");
  const auto path = dir / "x.h5";
  const std::string p = path.string();
  File::Publish(path, {"x", 2}, [](Group&) {});
  CHECK(ErrorOf([&] {
          File::Open(path, {"lemca-checkpoint", 1});
        }) == p + ": not a lemca checkpoint (format 'x' version 2; expected 'lemca-checkpoint' "
                  "version 1)");
  File::Publish(path, {"lemca-checkpoint", 2}, [](Group&) {});
  CHECK(ErrorOf([&] {
          File::Open(path, {"lemca-checkpoint", 1});
        }) == p + ": not a lemca checkpoint (format 'lemca-checkpoint' version 2; expected "
                  "'lemca-checkpoint' version 1)");
  CHECK(ErrorOf([&] { File::Open(path, {"lemca-checkpoint", 2}); }) == "<no error>");
}

// writes a file with some content, then returns its bytes.
std::string SampleFile(const std::filesystem::path& path) {
  Rng rng(5, 1);
  std::vector<float> values(20000);
  for (float& v : values) v = static_cast<float>(rng.Normal());
  File::Publish(path, kTest, [&](Group& root) {
    for (int i = 0; i < 20; ++i) {
      Group g = root.CreateGroup("episode_" + std::to_string(i));
      g.SetString("note", "episode " + std::to_string(i));
      g.Write("x", values, {10000, 2});
    }
  });
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void WriteBytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(bytes.data(), bytes.size());
}

// opens and reads every object; returns the error message, or "" when all reads worked.
std::string ReadEverything(const std::filesystem::path& path) {
  return ErrorOf([&] {
    const File file = File::Open(path, kTest);
    for (const std::string& name : file.Children()) {
      const Group g = file.OpenGroup(name);
      g.GetString("note");
      g.Read<float>("x", {10000, 2});
    }
  });
}

TEST_CASE("truncated, garbage, empty and missing files give clear errors", "[io][h5]") {
  TempDir dir("corrupt");
  const auto good = dir / "good.h5";
  const std::string bytes = SampleFile(good);
  REQUIRE(ReadEverything(good) == "<no error>");

  const auto half = dir / "half.h5";
  WriteBytes(half, bytes.substr(0, bytes.size() / 2));
  CHECK_THAT(ErrorOf([&] { File::Open(half, kTest); }),
             Catch::StartsWith(half.string() + ": corrupt or truncated HDF5 file"));

  const auto garbage = dir / "garbage.h5";
  std::string noise(4096, '\0');
  Rng rng(9, 9);
  for (char& c : noise) c = static_cast<char>(rng.NextU64() & 0xff);
  WriteBytes(garbage, noise);
  CHECK(ErrorOf([&] { File::Open(garbage, kTest); }) ==
        garbage.string() + ": corrupt or truncated HDF5 file (no HDF5 superblock)");

  const auto empty = dir / "empty.h5";
  WriteBytes(empty, "");
  CHECK_THAT(ErrorOf([&] { File::Open(empty); }),
             Catch::StartsWith(empty.string() + ": corrupt or truncated HDF5 file"));

  CHECK(ErrorOf([&] { File::Open(dir / "none.h5"); }) ==
        (dir / "none.h5").string() + ": no such file");
  CHECK(ErrorOf([&] { File::Open(dir.path()); }) == dir.path().string() + ": is a directory");
}

TEST_CASE("damaged metadata is a corrupt-file error, damaged data never crashes", "[io][h5]") {
  TempDir dir("scribble");
  const auto good = dir / "good.h5";
  const std::string bytes = SampleFile(good);

  // object headers (signature "OHDR", v18 format) carry checksums: flipping one byte inside
  // any of them must be caught, whichever object it describes.
  std::vector<size_t> headers;
  for (size_t at = bytes.find("OHDR"); at != std::string::npos; at = bytes.find("OHDR", at + 1)) {
    headers.push_back(at);
  }
  REQUIRE(headers.size() >= 21);  // the root, 20 groups (and their datasets)
  for (const size_t at : {headers[0], headers[1], headers[7], headers.back()}) {
    std::string bad = bytes;
    bad[at + 9] = static_cast<char>(bad[at + 9] ^ 0x5a);
    const auto path = dir / ("header_" + std::to_string(at) + ".h5");
    WriteBytes(path, bad);
    CHECK_THAT(ReadEverything(path),
               Catch::StartsWith(path.string() + ": corrupt or truncated HDF5 file"));
  }

  // raw data has no checksum: scribbles there either read back or fail cleanly.
  Rng rng(3, 3);
  for (const double frac : {0.1, 0.3, 0.5, 0.7, 0.9}) {
    std::string bad = bytes;
    const size_t offset = static_cast<size_t>(frac * static_cast<double>(bytes.size()));
    for (size_t i = offset; i < offset + 256; ++i) bad[i] = static_cast<char>(rng.NextU64());
    const auto path = dir / ("data_" + std::to_string(offset) + ".h5");
    WriteBytes(path, bad);
    const std::string message = ReadEverything(path);
    if (message != "<no error>") CHECK_THAT(message, Catch::StartsWith(path.string() + ": "));
  }
}

TEST_CASE("publish is atomic: a writer that throws leaves nothing and keeps the old file",
          "[io][h5]") {
  TempDir dir("atomic");
  const auto path = dir / "out.h5";
  auto failing = [&] {
    File::Publish(path, kTest, [](Group& root) {
      root.Write("half", std::vector<float>(1000, 1.0f));
      throw Error("simulated failure mid-way");
    });
  };
  CHECK(ErrorOf(failing) == "simulated failure mid-way");
  CHECK_FALSE(std::filesystem::exists(path));
  CHECK(CountFiles(dir.path()) == 0);

  File::Publish(path, kTest, [](Group& root) { root.SetInt("generation", 1); });
  CHECK(ErrorOf(failing) == "simulated failure mid-way");
  CHECK(File::Open(path, kTest).GetInt("generation") == 1);
  CHECK(CountFiles(dir.path()) == 1);
}

}  // namespace
}  // namespace lemca::io::h5
