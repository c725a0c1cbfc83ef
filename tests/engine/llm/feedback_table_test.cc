// The feedback table of the designer prompts ({{design_feedback}}): its exact text, the
// "not recorded" line of an older metrics.h5, and where the prompts put it.
#include "engine/llm/feedback_table.h"

#include <catch2/catch.hpp>
#include <filesystem>
#include <limits>

#include "engine/llm/designer_prompts.h"

namespace lemca::llm {
namespace {

namespace fs = std::filesystem;

io::Feedback Sample() {
  io::Feedback f;
  f.variable_names = {"r"};
  f.learned_switching = true;
  f.episodes = 1000;
  f.steps_to_first_reward_mean = 37.5;
  f.never_rewarded_fraction = 0.125;
  io::ModeFeedback a;
  a.name = "approach";
  a.occupancy = 0.125;
  a.dwell_mean = 31.25;
  a.switches_per_episode = 1.0;
  a.reward_rate = 0.0;
  a.cost_share = 1.0;
  a.reward_lost = 3;
  a.delta_disagreement = 0.0625;
  a.quantiles = {0.05, 0.4, 1.1};
  a.rewarded_range = {std::numeric_limits<double>::quiet_NaN(),
                      std::numeric_limits<double>::quiet_NaN()};
  io::ModeFeedback b;
  b.name = "inside";
  b.occupancy = 0.875;
  b.dwell_mean = 437.5;
  b.reward_rate = 0.98765;
  b.reward_lost = 12;
  b.delta_disagreement = 0.0;
  b.quantiles = {0.001, 0.004, 0.0095};
  b.rewarded_range = {0.0002, 0.00998};
  io::ModeFeedback c;  // never entered, no quantiles recorded
  c.name = "brake";
  f.modes = {a, b, c};
  return f;
}

TEST_CASE("the feedback table has one row per mode, '-' where undefined, the rewarded range",
          "[llm][prompt]") {
  io::Feedback f = Sample();
  f.modes[2].quantiles.clear();
  CHECK(
      FormatFeedback(f) ==
      "Feedback from 1000 evaluation episodes (modes switched by the learned monitors):\n"
      "- steps to the first reward: 37.5 (mean over the episodes that got any)\n"
      "- episodes that never got a reward: 12.5 %\n"
      "\n"
      "| mode | occupancy | dwell (steps) | switches out / episode | reward / step | cost share "
      "| reward lost here / episode | differs from δ | r q10 / q50 / q90 (range where rewarded) |\n"
      "|---|---|---|---|---|---|---|---|---|\n"
      "| approach | 12.5 % | 31.2 | 1 | 0 | 100 % | 0.003 | 6.25 % | 0.05 / 0.4 / 1.1 "
      "(never rewarded) |\n"
      "| inside | 87.5 % | 438 | 0 | 0.988 | 0 % | 0.012 | 0 % | 0.001 / 0.004 / 0.0095 "
      "(0.0002 .. 0.00998) |\n"
      "| brake | 0 % | - | 0 | - | 0 % | 0 | - | - |\n");
  CHECK(FormatFeedback(std::nullopt) == "feedback: not recorded");
}

TEST_CASE("proposal prompts carry each design's feedback or say it was not recorded",
          "[llm][prompt]") {
  const PromptSet prompts = LoadPromptDir(fs::path(LEMCA_SOURCE_DIR) / "prompts");
  ProposalInputs in;
  in.task = {"point-to-disk", "CARD", "CostlyGPS", "COST", "J >= 300"};
  in.parent = {"g001_o0", "parent", "name: parent\n", "- J mean: 310\n", FormatFeedback(Sample())};
  in.inspirations = {{"d07", "older", "name: older\n", "- J mean: 290\n", ""}};
  const std::vector<ChatMessage> m = BuildProposalMessages(prompts, in);
  REQUIRE(m.size() == 2);
  const std::string& user = m[1].content;
  const size_t current = user.find("# Current design: parent");
  REQUIRE(current != std::string::npos);
  CHECK(user.find("| approach | 12.5 % |", current) != std::string::npos);
  // the reference design (before the current one) has none: an older metrics.h5.
  const size_t reference = user.find("## Reference design 1: older");
  REQUIRE(reference != std::string::npos);
  CHECK(user.find("feedback: not recorded", reference) < current);
  CHECK(user.find("- J mean: 310") < user.find("| approach |"));
}

}  // namespace
}  // namespace lemca::llm
