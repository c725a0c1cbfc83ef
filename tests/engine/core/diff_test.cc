// The one unified diff (engine/core/diff.h): exact hunks for known cases, and for random
// texts a patch that turns a into b with as few changed lines as a longest common subsequence
// allows. GNU patch reads what it writes (SPEC §7 diff.patch is a standard patch).
#include "engine/core/diff.h"

#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/core/atomic_file.h"
#include "engine/core/rng.h"

namespace lemca {
namespace {

namespace fs = std::filesystem;

// lines with their '\n'.
std::vector<std::string> Lines(const std::string& s) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start < s.size()) {
    const size_t end = s.find('\n', start);
    const size_t stop = end == std::string::npos ? s.size() : end + 1;
    out.push_back(s.substr(start, stop - start));
    start = stop;
  }
  return out;
}

struct Applied {
  std::string text;
  size_t changed = 0;  // '-' and '+' lines
};

// applies a unified diff to `a` as patch(1) would with no fuzz: every context and removed
// line must match where the hunk header says.
Applied Apply(const std::string& a, const std::string& diff) {
  const std::vector<std::string> in = Lines(a), patch = Lines(diff);
  REQUIRE(patch.size() >= 2);
  REQUIRE(patch[0].rfind("--- ", 0) == 0);
  REQUIRE(patch[1].rfind("+++ ", 0) == 0);
  Applied out;
  std::vector<std::string> result;
  size_t next = 0;  // index into `in` of the first line not yet copied
  size_t p = 2;
  while (p < patch.size()) {
    int a_start = 0, a_count = 0, b_start = 0, b_count = 0;
    REQUIRE(std::sscanf(patch[p].c_str(), "@@ -%d,%d +%d,%d @@", &a_start, &a_count, &b_start,
                        &b_count) == 4);
    ++p;
    const size_t first = static_cast<size_t>(a_count == 0 ? a_start : a_start - 1);
    REQUIRE(first >= next);
    while (next < first) result.push_back(in[next++]);
    int seen_a = 0, seen_b = 0;
    while (p < patch.size() && patch[p].rfind("@@", 0) != 0) {
      const char kind = patch[p][0];
      std::string line = patch[p].substr(1);
      ++p;
      // "\ No newline at end of file" takes the '\n' off the line before it.
      if (p < patch.size() && patch[p] == "\\ No newline at end of file\n") {
        REQUIRE(line.back() == '\n');
        line.pop_back();
        ++p;
      }
      if (kind == ' ' || kind == '-') {
        REQUIRE(next < in.size());
        REQUIRE(in[next] == line);
        ++next;
        ++seen_a;
      }
      if (kind == ' ' || kind == '+') {
        result.push_back(line);
        ++seen_b;
      }
      if (kind != ' ') ++out.changed;
      REQUIRE((kind == ' ' || kind == '-' || kind == '+'));
    }
    CHECK(seen_a == a_count);
    CHECK(seen_b == b_count);
  }
  while (next < in.size()) result.push_back(in[next++]);
  for (const std::string& l : result) out.text += l;
  return out;
}

// lcs length of the line lists, by the textbook table.
size_t Lcs(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  std::vector<std::vector<size_t>> t(a.size() + 1, std::vector<size_t>(b.size() + 1, 0));
  for (size_t i = 1; i <= a.size(); ++i) {
    for (size_t j = 1; j <= b.size(); ++j) {
      t[i][j] = a[i - 1] == b[j - 1] ? t[i - 1][j - 1] + 1 : std::max(t[i - 1][j], t[i][j - 1]);
    }
  }
  return t[a.size()][b.size()];
}

// a random text of up to 12 lines over a 4-word alphabet (many repeats), with or without a
// final newline.
std::string RandomText(Rng* rng) {
  static const char* kWords[] = {"a", "b", "c", "modes:"};
  std::string s;
  const uint64_t n = rng->Below(13);
  for (uint64_t i = 0; i < n; ++i) s += std::string(kWords[rng->Below(4)]) + "\n";
  if (!s.empty() && rng->Below(3) == 0) s.pop_back();
  return s;
}

}  // namespace

TEST_CASE("unified diff: hunks, ranges and context", "[core][diff]") {
  CHECK(UnifiedDiff("a\nb\n", "a\nb\n", "x", "y").empty());
  CHECK(UnifiedDiff("a\nb\nc\n", "a\nB\nc\n", "x", "y") ==
        "--- x\n+++ y\n@@ -1,3 +1,3 @@\n a\n-b\n+B\n c\n");
  // far-apart changes make separate hunks; close ones share one.
  std::string a, b;
  for (int i = 0; i < 20; ++i) {
    a += "l" + std::to_string(i) + "\n";
    b += (i == 2 ? "X" : i == 15 ? "Y" : "l" + std::to_string(i)) + "\n";
  }
  b += "tail\n";
  CHECK(UnifiedDiff(a, b, "a", "b", 1) ==
        "--- a\n+++ b\n@@ -2,3 +2,3 @@\n l1\n-l2\n+X\n l3\n@@ -15,3 +15,3 @@\n l14\n-l15\n+Y\n"
        " l16\n@@ -20,1 +20,2 @@\n l19\n+tail\n");
  CHECK(UnifiedDiff("a\nb\nc\nd\ne\nf\ng\nh\n", "a\nb\nc\nD\ne\nf\ng\nh\nI\n", "x", "y") ==
        "--- x\n+++ y\n@@ -1,8 +1,9 @@\n a\n b\n c\n-d\n+D\n e\n f\n g\n h\n+I\n");
  // an empty side names the line before the change.
  CHECK(UnifiedDiff("", "new\n", "a", "b") == "--- a\n+++ b\n@@ -0,0 +1,1 @@\n+new\n");
  CHECK(UnifiedDiff("old\n", "", "a", "b") == "--- a\n+++ b\n@@ -1,1 +0,0 @@\n-old\n");
  CHECK(UnifiedDiff("a\nb\nc\n", "a\nb\nX\nc\n", "a", "b", 0) ==
        "--- a\n+++ b\n@@ -2,0 +3,1 @@\n+X\n");
}

TEST_CASE("unified diff: a missing final newline is a change and is marked", "[core][diff]") {
  CHECK(UnifiedDiff("a\nb", "a\nb\n", "x", "y") ==
        "--- x\n+++ y\n@@ -1,2 +1,2 @@\n a\n-b\n\\ No newline at end of file\n+b\n");
  CHECK(UnifiedDiff("a\n", "a\nb", "x", "y") ==
        "--- x\n+++ y\n@@ -1,1 +1,2 @@\n a\n+b\n\\ No newline at end of file\n");
}

TEST_CASE("unified diff: random texts patch back exactly, with a minimal edit", "[core][diff]") {
  Rng rng(2026, 0);
  for (int trial = 0; trial < 2000; ++trial) {
    const std::string a = RandomText(&rng), b = RandomText(&rng);
    const int context = static_cast<int>(rng.Below(4));
    const std::string diff = UnifiedDiff(a, b, "a", "b", context);
    INFO("trial " << trial << " context " << context << "\na:\n"
                  << a << "\nb:\n"
                  << b << "\ndiff:\n"
                  << diff);
    if (a == b) {
      CHECK(diff.empty());
      continue;
    }
    const Applied applied = Apply(a, diff);
    REQUIRE(applied.text == b);
    const auto la = Lines(a), lb = Lines(b);
    CHECK(applied.changed == la.size() + lb.size() - 2 * Lcs(la, lb));
  }
}

TEST_CASE("unified diff: GNU patch applies it", "[core][diff][slow]") {
  const fs::path dir = fs::temp_directory_path() / "lemca_core_diff";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string a = "name: x\nmodes:\n  a: 1\n  b: 2\nend", b = "name: y\nmodes:\n  a: 1\n";
  WriteFileAtomic(dir / "design.yaml", a);
  WriteFileAtomic(dir / "diff.patch", UnifiedDiff(a, b, "design.yaml", "design.yaml"));
  const std::string cmd =
      "cd " + dir.string() + " && patch --version >/dev/null 2>&1 && patch -s -p0 < diff.patch";
  INFO("needs GNU patch (Debian package patch, scripts/install-deps.sh)");
  REQUIRE(std::system(cmd.c_str()) == 0);
  CHECK(ReadFile(dir / "design.yaml") == b);
  fs::remove_all(dir);
}

}  // namespace lemca
