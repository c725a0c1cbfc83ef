// Reply parsing and SEARCH/REPLACE application against a design.
#include "engine/llm/reply.h"

#include <catch2/catch.hpp>

namespace lemca::llm {
namespace {

const std::string kParent = R"(task: point-to-disk
name: braking-two-mode
rationale: |
  Sense coarse sectors far out, switch sensing off inside the disk.
modes:
  approach:
    sensors:
      - {type: SectorRadar, sectors: 8, offset: 0.0, bands: [0.05, 0.2, 0.5]}
  inside:
    sensors: []
transitions:
  - {from: approach, to: inside, when: "r < 0.01"}
  - {from: inside, to: approach, when: "r >= 0.01"}
initial:
  - {mode: inside, when: "r < 0.01"}
  - {mode: approach}
)";

std::string Block(const std::string& search, const std::string& replace) {
  return "<<<<<<< SEARCH\n" + search + "\n=======\n" + replace + "\n>>>>>>> REPLACE\n";
}

TEST_CASE("exact blocks apply in order, each on the previous result", "[llm][reply]") {
  const std::string reply =
      "NAME: three-mode\nDESCRIPTION: Add a coarse mode far out.\nIt should save cost.\n\n" +
      Block("  inside:\n    sensors: []", "  inside:\n    sensors: []\n  far:\n    sensors: []") +
      Block("  - {mode: approach}", "  - {mode: far, when: \"r > 0.5\"}\n  - {mode: approach}") +
      Block("  far:\n    sensors: []", "  far:\n    sensors:\n      - {type: GPS}");
  const ProposalResult r = ApplyReply(kParent, reply);
  CHECK(r.name == "three-mode");
  CHECK(r.description == "Add a coarse mode far out. It should save cost.");
  CHECK(r.blocks_applied == 3);
  CHECK_FALSE(r.full_rewrite);
  CHECK(r.notes.empty());
  CHECK_THAT(r.new_yaml, Catch::Contains("  far:\n    sensors:\n      - {type: GPS}\n"));
  CHECK(r.new_yaml.find("  - {mode: far, when: \"r > 0.5\"}\n  - {mode: approach}\n") !=
        std::string::npos);
}

TEST_CASE("a partial-line SEARCH and an empty REPLACE", "[llm][reply]") {
  const ProposalResult r =
      ApplyReply(kParent, "NAME: n\n" + Block("sectors: 8", "sectors: 24") +
                              Block("  - {mode: inside, when: \"r < 0.01\"}", ""));
  CHECK_THAT(r.new_yaml, Catch::Contains("sectors: 24, offset"));
  CHECK_THAT(r.new_yaml, Catch::Contains("initial:\n  - {mode: approach}\n"));
}

TEST_CASE("whitespace-tolerant matching shifts REPLACE by the same indentation", "[llm][reply]") {
  // search quoted without indentation and with trailing blanks and doubled inner blanks.
  const std::string reply =
      "NAME: n\n" + Block(
                        "\napproach:   \n  sensors:\n    - {type: SectorRadar, sectors: 8,  "
                        "offset: 0.0, bands: [0.05, 0.2, 0.5]}\n",
                        "approach:\n  sensors:\n    - {type: SectorRadar, sectors: 4}");
  const ProposalResult r = ApplyReply(kParent, reply);
  CHECK(r.new_yaml.find(
            "\n  approach:\n    sensors:\n      - {type: SectorRadar, sectors: 4}\n  inside:") !=
        std::string::npos);
  REQUIRE(r.notes.size() == 1);
  CHECK(r.notes[0] == "block 1 matched with whitespace tolerance (first line: `approach:`)");
}

TEST_CASE("an indentation shift must be the same over the whole block", "[llm][reply]") {
  const std::string reply = "NAME: n\n" + Block("  approach:\n  sensors:", "x");
  CHECK_THROWS_WITH(ApplyReply(kParent, reply),
                    Catch::StartsWith("block 1: SEARCH text not found in the design (first line: "
                                      "`approach:`"));
}

TEST_CASE("not found names the block, its first line and the closest design line", "[llm][reply]") {
  const std::string reply = "NAME: n\n" + Block("sectors: 8", "sectors: 9") +
                            Block("  - {from: approach, to: inside, when: \"r < 0.02\"}", "  - {}");
  CHECK_THROWS_WITH(
      ApplyReply(kParent, reply),
      "block 2: SEARCH text not found in the design (first line: "
      "`- {from: approach, to: inside, when: \"r < 0.02\"}`; closest design line 12: "
      "`- {from: approach, to: inside, when: \"r < 0.01\"}`); copy the lines exactly from the "
      "current design");
}

TEST_CASE("an ambiguous SEARCH names the places it matches", "[llm][reply]") {
  CHECK_THROWS_WITH(
      ApplyReply(kParent, "NAME: n\n" + Block("when: \"r < 0.01\"", "when: \"r < 0.02\"")),
      "block 1: SEARCH text matches 2 places in the design (lines 12 and 15; first "
      "line: `when: \"r < 0.01\"`); add neighbouring lines so it matches once");
  CHECK_THROWS_WITH(ApplyReply(kParent, "NAME: n\n" + Block("\n\n", "x")),
                    "block 1: SEARCH text is empty; quote the design lines to replace");
}

TEST_CASE("a full yaml reply replaces the design", "[llm][reply]") {
  const std::string reply =
      "NAME: gps-only\nDESCRIPTION: One GPS mode.\n\n```yaml\ntask: point-to-disk\nname: gps-only\n"
      "modes:\n  only:\n    sensors: [{type: GPS}]\ntransitions: []\ninitial:\n  - {mode: "
      "only}\n```\n"
      "That is the design.\n";
  const ProposalResult r = ApplyReply(kParent, reply);
  CHECK(r.full_rewrite);
  CHECK(r.blocks_applied == 0);
  CHECK(r.new_yaml.rfind("task: point-to-disk\nname: gps-only\nmodes:", 0) == 0);
  CHECK(r.new_yaml.back() == '\n');
  CHECK(r.new_yaml.find("```") == std::string::npos);
  CHECK(r.name == "gps-only");
}

TEST_CASE("name and description fall back to the yaml fields", "[llm][reply]") {
  const std::string reply =
      "```yaml\ntask: point-to-disk\nname: from-yaml\nrationale: |\n  Why.\n"
      "modes:\n  m:\n    sensors: []\ninitial:\n  - {mode: m}\n```\n";
  const ProposalResult r = ApplyReply(kParent, reply);
  CHECK(r.name == "from-yaml");
  CHECK(r.description == "Why.");
}

TEST_CASE("blocks wrapped in fences and think sections still parse", "[llm][reply]") {
  const std::string reply =
      "<think>maybe\n<<<<<<< SEARCH\nnot this\n</think>\n**NAME:** wrapped\n"
      "```yaml\n" +
      Block("sectors: 8", "sectors: 12") + "```\r\n";
  const ProposalResult r = ApplyReply(kParent, reply);
  CHECK(r.name == "wrapped");
  CHECK_THAT(r.new_yaml, Catch::Contains("sectors: 12"));
}

TEST_CASE("replies that reach beyond the design file are refused", "[llm][reply]") {
  CHECK_THROWS_WITH(ParseReply("NAME: n\nengine/sim/step.cc\n```cpp\n" + Block("a", "b") + "```\n"),
                    "block 1 (reply line 4) names another file (`engine/sim/step.cc`); only the "
                    "design file may be changed");
  CHECK_THROWS_WITH(ParseReply("File: tasks/point-to-disk/task.cc\n" + Block("a", "b")),
                    Catch::Contains("names another file"));
  CHECK_NOTHROW(ParseReply("File: design.yaml\n" + Block("a", "b")));
  CHECK_THROWS_WITH(
      ParseReply("Run this first:\n```bash\nrm -rf artifacts\n```\n" + Block("a", "b")),
      "reply line 2 opens a ```bash block: shell commands are never run; reply only "
      "with edits to the design file");
  CHECK_THROWS_WITH(ParseReply("--- a/jobs/cli/main.cc\n+++ b/jobs/cli/main.cc\n@@ -1 +1 @@\n"),
                    Catch::StartsWith("reply line 1 starts a diff of another file"));
}

TEST_CASE("garbage, empty and oversized replies are clear errors", "[llm][reply]") {
  CHECK_THROWS_WITH(ParseReply("I think the design is fine as it is."),
                    Catch::StartsWith("reply has no SEARCH/REPLACE block and no ```yaml block"));
  CHECK_THROWS_WITH(ParseReply(std::string("\x89PNG\r\n\x1a\n", 8)),
                    "reply is not text: invalid UTF-8 at byte 0");
  CHECK_THROWS_WITH(ParseReply(std::string("ok\0ok", 5)),
                    "reply is not text: control byte 0x00 at byte 2");
  CHECK_THROWS_WITH(ParseReply(std::string(kMaxReplyBytes + 1, 'a')),
                    "reply is 262145 bytes, more than the 262144-byte limit");
  CHECK_THROWS_WITH(ParseReply("```yaml\na: 1\n```\n```yaml\nb: 2\n```\n"),
                    Catch::StartsWith("reply has 2 ```yaml blocks"));
  CHECK_THROWS_WITH(ParseReply("```yaml\ntask: point-to-disk\nmodes:\n"),
                    "the ```yaml block opened at reply line 1 is not closed (truncated reply?)");
  CHECK_THROWS_WITH(ParseReply("<<<<<<< SEARCH\na\n=======\nb\n"),
                    "block 1 (reply line 1): no >>>>>>> REPLACE before the reply ends (truncated "
                    "reply?)");
  CHECK_THROWS_WITH(
      ParseReply("<<<<<<< SEARCH\na\n<<<<<<< SEARCH\n"),
      Catch::StartsWith("block 1 (reply line 1): a new SEARCH marker at reply line 3"));
  CHECK_THROWS_WITH(ParseReply("=======\n"), Catch::Contains("outside a block"));
  // one 200 kB line is plain text, not a stack overflow in the line patterns.
  CHECK_THROWS_AS(ParseReply(std::string(200000, 'a')), ReplyError);
  CHECK_THROWS_AS(ParseReply("NAME: " + std::string(200000, 'a')), ReplyError);
}

TEST_CASE("edits that change nothing are refused", "[llm][reply]") {
  CHECK_THROWS_WITH(ApplyReply(kParent, Block("sectors: 8", "sectors: 8")),
                    Catch::StartsWith("the reply's edits leave the design unchanged"));
}

TEST_CASE("design log replies", "[llm][reply]") {
  CHECK(ParseDesignLog("<think>x</think>\n```markdown\n## Strategies tried\n- a   \n```\n") ==
        "## Strategies tried\n- a\n");
  CHECK_THROWS_WITH(ParseDesignLog("<think>only thoughts</think>\n"), "design-log reply is empty");
}

}  // namespace
}  // namespace lemca::llm
