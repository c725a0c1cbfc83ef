#include "engine/core/yaml_io.h"

#include <yaml-cpp/yaml.h>

#include <catch2/catch.hpp>
#include <ctime>
#include <filesystem>
#include <fstream>

#include "engine/core/check.h"

namespace fs = std::filesystem;
using lemca::Error;
using lemca::ParseYaml;

namespace {

// the message of the lemca::Error `f` throws ("" when it does not throw).
template <typename F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

std::string ParseError(const std::string& text) {
  return ErrorOf([&] { ParseYaml(text, "f.yaml"); });
}

// processor seconds `f` takes (not wall time: the test machine may be busy).
template <typename F>
double Seconds(F f) {
  const std::clock_t start = std::clock();
  f();
  return static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
}

fs::path TempDir() {
  const fs::path dir = fs::temp_directory_path() / "lemca_yaml_io_test";
  fs::create_directories(dir);
  return dir;
}

}  // namespace

TEST_CASE("yaml: a plain document parses and marks are 1-based", "[yaml]") {
  const YAML::Node root = ParseYaml("a: 1\nb:\n  c: [x, \"y z\"]\n", "f.yaml");
  REQUIRE(root["a"].Scalar() == "1");
  REQUIRE(lemca::MarkOf(root["b"]["c"]).line == 3);
  REQUIRE(lemca::MarkOf(root["b"]["c"]).column == 6);
  REQUIRE(lemca::MarkOf(root["missing"]).line == 0);
  const std::string text = "k: \"r < 1\"\nl: plain\nm: |\n  block\n";
  const YAML::Node doc = ParseYaml(text, "f.yaml");
  REQUIRE(lemca::ContentMark(doc["k"], text).column == 5);  // after the quote
  REQUIRE(lemca::ContentMark(doc["l"], text).column == 4);
  REQUIRE(lemca::ContentMark(doc["m"], text).line == 4);
  REQUIRE(lemca::ContentMark(doc["m"], text).column == 3);
}

TEST_CASE("yaml: empty and comment-only documents are null", "[yaml]") {
  REQUIRE(ParseYaml("", "f.yaml").IsNull());
  REQUIRE(ParseYaml("# nothing\n", "f.yaml").IsNull());
}

TEST_CASE("yaml: binary garbage and bad utf-8 are refused with their position", "[yaml]") {
  REQUIRE(ParseError(std::string("a: 1\nb: \0\x01", 10)) ==
          "f.yaml:2:4: not a text file: control character 0x00");
  REQUIRE(ParseError("a: caf\xc3\xa9\nb: \xff\xfe") == "f.yaml:2:4: invalid UTF-8 (byte 0xff)");
  REQUIRE(ParseError("a: \xc0\xaf") == "f.yaml:1:4: invalid UTF-8 (byte 0xc0)");      // overlong
  REQUIRE(ParseError("a: \xed\xa0\x80") == "f.yaml:1:4: invalid UTF-8 (byte 0xed)");  // surrogate
  REQUIRE(ParseError("a: \xe2\x82") == "f.yaml:1:4: invalid UTF-8 (byte 0xe2)");      // truncated
  std::string garbage;
  for (int i = 0; i < 4096; ++i) garbage += static_cast<char>((i * 7919 + 13) & 0xff);
  double seconds = 0.0;
  std::string message;
  seconds = Seconds([&] { message = ParseError(garbage); });
  REQUIRE(message.rfind("f.yaml:1:", 0) == 0);
  REQUIRE(seconds < 1.0);
  REQUIRE(ParseError("a: caf\xc3\xa9\n").empty());  // utf-8 text is fine
}

TEST_CASE("yaml: syntax errors carry yaml-cpp's position", "[yaml]") {
  REQUIRE(ParseError("a: [1, 2\nb: 3\n") ==
          "f.yaml:2:2: invalid YAML: end of sequence flow not found");
  REQUIRE(ParseError("a: 1\n---\nb: 2\n") ==
          "f.yaml: more than one YAML document (a '---' separator)");
}

TEST_CASE("yaml: size, depth and node-count caps", "[yaml]") {
  const std::string big(10 << 20, 'a');  // 10 MiB
  double seconds = Seconds([&] {
    REQUIRE(ParseError(big) == "f.yaml: file is 10485760 bytes; the limit is 1048576 bytes");
  });
  REQUIRE(seconds < 1.0);

  std::string deep;
  for (int i = 0; i < 100000; ++i) deep += "[";
  seconds = Seconds(
      [&] { REQUIRE(ParseError(deep) == "f.yaml:1:17: YAML nested deeper than 32 levels"); });
  REQUIRE(seconds < 1.0);
  std::string block;
  for (int i = 0; i < 40; ++i) block += std::string(2 * i, ' ') + "k" + std::to_string(i) + ":\n";
  REQUIRE(ParseError(block) == "f.yaml:33:65: YAML nested deeper than 32 levels");

  std::string many = "[";
  for (int i = 0; i < 200000; ++i) many += "0,";
  many += "0]";
  seconds =
      Seconds([&] { REQUIRE(ParseError(many) == "f.yaml:1:200000: more than 100000 YAML nodes"); });
  REQUIRE(seconds < 1.0);
  lemca::YamlLimits roomy;
  roomy.max_nodes = 1000000;
  REQUIRE(ParseYaml(many, "f.yaml", roomy).size() == 200001);
}

TEST_CASE("yaml: alias bombs cannot expand: anchors and aliases are refused", "[yaml]") {
  // "billion laughs": nine levels of ten aliases each.
  std::string bomb = "a: &a [lol, lol, lol, lol, lol, lol, lol, lol, lol, lol]\n";
  for (char c = 'b'; c <= 'j'; ++c) {
    const char p = static_cast<char>(c - 1);
    bomb += std::string(1, c) + ": &" + c + " [";
    for (int i = 0; i < 10; ++i) bomb += std::string(i ? ", *" : "*") + p;
    bomb += "]\n";
  }
  double seconds = Seconds(
      [&] { REQUIRE(ParseError(bomb) == "f.yaml:1:4: YAML anchors and aliases are not allowed"); });
  REQUIRE(seconds < 1.0);
  REQUIRE(ParseError("a: 1\nb: *a\n") == "f.yaml:2:4: YAML anchors and aliases are not allowed");
  REQUIRE(ParseError("base: &b {x: 1}\n") ==
          "f.yaml:1:7: YAML anchors and aliases are not allowed");
}

TEST_CASE("yaml: tags, duplicate keys and complex keys are refused", "[yaml]") {
  REQUIRE(
      ParseError("a: !!python/object:os.system ls\n") ==
      "f.yaml:1:4: YAML tags are not allowed (found 'tag:yaml.org,2002:python/object:os.system')");
  REQUIRE(ParseError("a: 1\nb: 2\na: 3\n") == "f.yaml:3:1: duplicate key 'a'");
  REQUIRE(ParseError("m: {x: 1, y: {x: 2}, x: 3}\n") == "f.yaml:1:22: duplicate key 'x'");
  REQUIRE(ParseError("? [a, b]\n: 1\n") == "f.yaml:1:3: mapping keys must be plain names");
}

TEST_CASE("yaml: numbers are strict: out of range, nan and inf are errors", "[yaml]") {
  const YAML::Node n = ParseYaml(
      "big: 1e400\ntiny: 1e-400\nnan: .nan\ninf: -.inf\ncnan: nan\nq: \"0.5\"\nw: abc\nok: "
      "-2.5e-3\n"
      "i: 7\nhalf: 7.5\nhuge: 1e300\nt: true\nyes: yes\n",
      "f.yaml");
  const auto read = [&](const char* key) {
    return ErrorOf([&] { lemca::ReadDouble(n[key], "f.yaml", key); });
  };
  REQUIRE(read("big") == "f.yaml:1:6: big: number '1e400' is out of range");
  REQUIRE(read("tiny") == "f.yaml:2:7: tiny: number '1e-400' is out of range");
  REQUIRE(read("nan") == "f.yaml:3:6: nan: '.nan' is not a finite number");
  REQUIRE(read("inf") == "f.yaml:4:6: inf: '-.inf' is not a finite number");
  REQUIRE(read("cnan") == "f.yaml:5:7: cnan: 'nan' is not a finite number");
  REQUIRE(read("q") == "f.yaml:6:4: q: expected a number, got the string \"0.5\"");
  REQUIRE(read("w") == "f.yaml:7:4: w: expected a number, got 'abc'");
  REQUIRE(lemca::ReadDouble(n["ok"], "f.yaml", "ok") == -2.5e-3);
  REQUIRE(ErrorOf([&] { lemca::ReadDouble(n["ok"], "f.yaml", "ok", 0.0, 1.0); }) ==
          "f.yaml:8:5: ok: -0.0025 is outside [0, 1]");
  REQUIRE(lemca::ReadInt(n["i"], "f.yaml", "i") == 7);
  REQUIRE(ErrorOf([&] { lemca::ReadInt(n["half"], "f.yaml", "half"); }) ==
          "f.yaml:10:7: half: expected an integer, got 7.5");
  REQUIRE(ErrorOf([&] { lemca::ReadInt(n["huge"], "f.yaml", "huge"); }) ==
          "f.yaml:11:7: huge: expected an integer, got 1e+300");
  REQUIRE(ErrorOf([&] { lemca::ReadInt(n["i"], "f.yaml", "i", 1, 5); }) ==
          "f.yaml:9:4: i: 7 is outside [1, 5]");
  REQUIRE(lemca::ReadBool(n["t"], "f.yaml", "t"));
  REQUIRE(ErrorOf([&] { lemca::ReadBool(n["yes"], "f.yaml", "yes"); }) ==
          "f.yaml:13:6: yes: expected true or false, got 'yes'");
  REQUIRE(ErrorOf([&] { lemca::ReadString(n, "f.yaml", "root"); }) ==
          "f.yaml:1:1: root: expected a string, got a mapping");
}

TEST_CASE("yaml: number text and shortest formatting", "[yaml]") {
  double v = 0.0;
  REQUIRE(lemca::ScanNumber("+.5", &v) == lemca::NumberText::kNumber);
  REQUIRE(v == 0.5);
  REQUIRE(lemca::ScanNumber("0x10", &v) == lemca::NumberText::kNotNumber);
  REQUIRE(lemca::ScanNumber("1.2.3", &v) == lemca::NumberText::kNotNumber);
  REQUIRE(lemca::ScanNumber("-", &v) == lemca::NumberText::kNotNumber);
  REQUIRE(lemca::ScanNumber("+-5", &v) == lemca::NumberText::kNotNumber);
  REQUIRE(lemca::ScanNumber("-.5e1", &v) == lemca::NumberText::kNumber);
  REQUIRE(v == -5.0);
  REQUIRE(lemca::ScanNumber("Infinity", &v) == lemca::NumberText::kNotFinite);
  REQUIRE(lemca::FormatNumber(0.05) == "0.05");
  REQUIRE(lemca::FormatNumber(8.0) == "8");
  REQUIRE(lemca::FormatNumber(0.1 + 0.2) == "0.30000000000000004");
}

TEST_CASE("yaml: CheckKeys names unknown keys with a suggestion and missing keys", "[yaml]") {
  const YAML::Node n = ParseYaml("task: t\ntrasitions: []\n", "f.yaml");
  REQUIRE(ErrorOf([&] {
            lemca::CheckKeys(n, "f.yaml", {"task"}, {"transitions", "initial"});
          }) ==
          "f.yaml:2:1: unknown key 'trasitions' (did you mean 'transitions'?); known: task, "
          "transitions, initial");
  REQUIRE(ErrorOf([&] {
            lemca::CheckKeys(n, "f.yaml", {"task", "modes", "trasitions"}, {});
          }) == "f.yaml:1:1: missing required key 'modes'");
  REQUIRE(ErrorOf([&] { lemca::CheckKeys(n["task"], "f.yaml", {}, {}, "task"); }) ==
          "f.yaml:1:7: task: expected a mapping, got a scalar");
}

TEST_CASE("yaml: files are size-checked before reading and must be regular", "[yaml]") {
  const fs::path dir = TempDir();
  const fs::path big = dir / "big.yaml";
  {
    std::ofstream out(big, std::ios::binary);
    const std::string line = "key_with_some_length: [1, 2, 3, 4, 5, 6, 7, 8, 9]\n";
    for (size_t written = 0; written < (10u << 20); written += line.size()) out << line;
  }
  std::string message;
  const double seconds = Seconds([&] { message = ErrorOf([&] { lemca::LoadYamlFile(big); }); });
  REQUIRE(message.find(big.string() + ": file is ") == 0);
  REQUIRE(message.find("; the limit is 1048576 bytes") != std::string::npos);
  REQUIRE(seconds < 1.0);
  REQUIRE(ErrorOf([&] { lemca::LoadYamlFile(dir / "missing.yaml"); }) ==
          (dir / "missing.yaml").string() + ": no such file");
  REQUIRE(ErrorOf([&] { lemca::LoadYamlFile(dir); }) == dir.string() + ": not a regular file");
  REQUIRE(ErrorOf([&] { lemca::LoadYamlFile("/dev/zero"); }) == "/dev/zero: not a regular file");
  fs::remove_all(dir);
}
