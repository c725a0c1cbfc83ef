// Both designers read the parent's measured feedback (metrics.h5 /feedback): the offline
// designer's splits and threshold moves draw from the quantiles of the variable in the mode,
// "cheapen" picks the mode that earns while paying most of the cost, proposals stay
// reproducible; the LLM prompt shows the table, or "feedback: not recorded" for an older
// metrics.h5 without the group.
#include <catch2/catch.hpp>
#include <limits>
#include <set>
#include <string>

#include "engine/design/design_yaml.h"
#include "jobs/search/feedback_moves.h"
#include "jobs/search/offline_designer.h"
#include "tests/jobs/llm_fixtures.h"
#include "tests/jobs/run_util.h"
#include "tests/support/local_chat_server.h"

namespace lemca::jobs {
namespace {

using namespace llm_testing;

const TaskInfo& P2d() { return GetTaskInfo("point-to-disk"); }

// point-to-disk's variables x y r theta; quantile rows q10 q50 q90.
io::ModeFeedback MeasuredMode(const std::string& name, std::vector<double> quantiles,
                              double occupancy, double reward_rate, double cost_share) {
  io::ModeFeedback m;
  m.name = name;
  m.steps = static_cast<int64_t>(occupancy * 1000);
  m.occupancy = occupancy;
  m.dwell_mean = 50;
  m.reward_rate = reward_rate;
  m.cost_share = cost_share;
  m.quantiles = std::move(quantiles);
  return m;
}

io::Feedback MonolithFeedback() {
  io::Feedback f;
  f.variable_names = {"x", "y", "r", "theta"};
  f.episodes = 2;
  //                                x      y      r     theta
  f.modes = {MeasuredMode("monolith",
                          {-0.6, -0.5, 0.037, -2.5,  // q10
                           0.05, -0.02, 0.21, 0.1,   // q50
                           0.7, 0.55, 0.77, 2.6},    // q90
                          1.0, 0.4, 1.0)};
  return f;
}

MutationContext Context(Rng* rng, int direction, const io::Feedback* feedback) {
  MutationContext c;
  c.task = &P2d();
  c.cost_structure = "CostlyGPS";
  c.direction = direction;
  c.rng = rng;
  c.feedback = feedback;
  return c;
}

Design Parse(const std::string& yaml) {
  const Validation v = ValidateDesignText(yaml, "x.yaml", Lookup);
  INFO(v.Message());
  REQUIRE(v.ok());
  return v.design;
}

Design Seed(const std::string& file) {
  return Parse(ReadFile(fs::path(TaskDir("point-to-disk")) / "seeds" / file));
}

// both modes sense; inside earns 0.95 per step at 80 % of the cost.
const char* kSensingInside = R"(task: point-to-disk
name: sensing-inside
modes:
  approach:
    sensors:
      - {type: SectorRadar, sectors: 4, bands: [0.01, 0.3]}
  inside:
    sensors:
      - {type: SectorRadar, sectors: 8, bands: [0.01, 0.3]}
transitions:
  - {from: approach, to: inside, when: "r < 0.01"}
  - {from: inside, to: approach, when: "r >= 0.01"}
initial:
  - {mode: inside, when: "r < 0.01"}
  - {mode: approach}
)";

io::Feedback TwoModeFeedback() {
  io::Feedback f;
  f.variable_names = {"x", "y", "r", "theta"};
  f.episodes = 10;
  f.modes = {MeasuredMode("approach", {-0.5, -0.5, 0.02, -2.0, 0, 0, 0.3, 0, 0.5, 0.5, 0.9, 2.0},
                          0.3, 0.05, 0.2),
             MeasuredMode("inside",
                          {-0.005, -0.005, 0.002, -2.0, 0, 0, 0.005, 0, 0.005, 0.005, 0.009, 2.0},
                          0.7, 0.95, 0.8)};
  return f;
}

}  // namespace

TEST_CASE("splits take their thresholds from the quantiles measured in the mode", "[search]") {
  const io::Feedback f = MonolithFeedback();
  const std::map<std::string, std::set<double>> measured = {{"x", {-0.6, 0.05, 0.7}},
                                                            {"y", {-0.5, -0.02, 0.55}},
                                                            {"r", {0.037, 0.21, 0.77}},
                                                            {"theta", {-2.5, 0.1, 2.6}}};
  Rng rng(11);
  int from_quantiles = 0;
  const int trials = 60;
  for (int i = 0; i < trials; ++i) {
    Design d = Seed("sector5_sigma0.2.yaml");
    const std::string what = FindMutation("split").apply(&d, Context(&rng, -1, &f));
    REQUIRE_FALSE(what.empty());
    if (what.find("(the measured q") == std::string::npos) continue;
    ++from_quantiles;
    // "split: mode 'monolith' at VAR OP T (the measured qNN of VAR in 'monolith'); ..."
    const std::string cond = d.transitions[0].when;
    const std::string var = cond.substr(0, cond.find(' '));
    const double t = std::stod(cond.substr(cond.rfind(' ') + 1));
    INFO(what);
    REQUIRE(measured.count(var) == 1);
    CHECK(measured.at(var).count(t) == 1);
    CHECK(what.find("of " + var + " in 'monolith')") != std::string::npos);
    CHECK(Parse(SaveDesign(d, &P2d())).modes.size() == 2);
  }
  // kMeasuredShare = 0.7 of the splits.
  CHECK(from_quantiles >= trials / 2);
  CHECK(from_quantiles < trials);

  // without feedback no split says it was measured (the task card's hint and random draws).
  for (int i = 0; i < 20; ++i) {
    Design d = Seed("sector5_sigma0.2.yaml");
    CHECK(FindMutation("split").apply(&d, Context(&rng, -1, nullptr)).find("measured") ==
          std::string::npos);
  }
}

TEST_CASE("splits cut at the reward edge: the largest rewarded r, rounded up", "[search]") {
  // the monolith earns only inside the disk: rewarded r in [0.0001, 0.009987], q90 0.77.
  io::Feedback f = MonolithFeedback();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  //                              x       y       r       theta
  f.modes[0].rewarded_range = {-0.0099, -0.0098, 0.0001,   -3.1,  // min
                               0.0097,  0.0099,  0.009987, 3.1};  // max
  Rng rng(5);
  int at_edge = 0, cheaper = 0;
  const int trials = 80;
  for (int i = 0; i < trials; ++i) {
    Design d = Seed("sector5_sigma0.2.yaml");
    const std::string what = FindMutation("split").apply(&d, Context(&rng, -1, &f));
    INFO(what);
    if (what.find("(the reward edge of") == std::string::npos) continue;
    ++at_edge;
    // only r is distance-like; x and y end below their q90 too but are not.
    CHECK(d.transitions[0].when == "r < 0.01");
    CHECK(what.find("of r in 'monolith': rewarded up to r = 0.00999)") != std::string::npos);
    Design full = d;
    ApplyDefaults(&full, P2d());
    cheaper +=
        P2d().ModeCost(full.modes[1], "CostlyGPS") < P2d().ModeCost(full.modes[0], "CostlyGPS");
  }
  // kMeasuredShare x kRewardEdgeShare = 0.35 of the splits.
  CHECK(at_edge >= trials / 6);
  CHECK(at_edge <= trials / 2);
  CHECK(cheaper == at_edge);  // direction -1: the inner mode is blind or a detector

  // reward everywhere in the mode (its largest rewarded r above q90), or none: no edge.
  f.modes[0].rewarded_range[6] = 0.9;
  io::Feedback never = f;
  never.modes[0].rewarded_range.assign(8, nan);
  for (int i = 0; i < 30; ++i) {
    Design d = Seed("sector5_sigma0.2.yaml");
    CHECK(FindMutation("split").apply(&d, Context(&rng, -1, &f)).find("reward edge") ==
          std::string::npos);
    Design e = Seed("sector5_sigma0.2.yaml");
    CHECK(FindMutation("split").apply(&e, Context(&rng, -1, &never)).find("reward edge") ==
          std::string::npos);
  }
}

TEST_CASE("threshold moves take a quantile of the variable in the condition's mode", "[search]") {
  const io::Feedback f = TwoModeFeedback();
  const std::set<double> approach_r = {0.02, 0.3, 0.9}, inside_r = {0.002, 0.005, 0.009};
  Rng rng(4);
  int measured = 0;
  for (int i = 0; i < 40; ++i) {
    Design d = Parse(kSensingInside);
    const std::string what = FindMutation("threshold").apply(&d, Context(&rng, 0, &f));
    if (what.find("measured") == std::string::npos) continue;
    ++measured;
    INFO(what);
    const double next = std::stod(what.substr(what.find("-> ") + 3));
    if (what.find("in 'approach'") != std::string::npos) {
      CHECK(approach_r.count(next) == 1);
    } else {
      CHECK(what.find("in 'inside'") != std::string::npos);
      CHECK(inside_r.count(next) == 1);
    }
  }
  CHECK(measured >= 15);
}

TEST_CASE("cheapen picks the mode that earns at a high cost share, and only that one", "[search]") {
  Rng rng(8);
  const io::Feedback f = TwoModeFeedback();
  const Design d = Parse(kSensingInside);
  CHECK(detail::CheapenTarget(d, Context(&rng, -1, &f)) == 1);
  CHECK(detail::CheapenTarget(d, Context(&rng, -1, nullptr)) == -1);
  // a cost share below its occupancy: the mode senses less than its share of the steps.
  io::Feedback low = f;
  low.modes[1].cost_share = 0.6;
  CHECK(detail::CheapenTarget(d, Context(&rng, -1, &low)) == -1);
  // a reward rate not 1.25 x the other mode's (0.06 < 1.25 x 0.05).
  io::Feedback flat = f;
  flat.modes[1].reward_rate = 0.06;
  CHECK(detail::CheapenTarget(d, Context(&rng, -1, &flat)) == -1);
  flat.modes[1].reward_rate = 0.07;
  CHECK(detail::CheapenTarget(d, Context(&rng, -1, &flat)) == 1);
  // a monolith is never the target (split says more there).
  const io::Feedback mono = MonolithFeedback();
  CHECK(detail::CheapenTarget(Seed("sector5_sigma0.2.yaml"), Context(&rng, -1, &mono)) == -1);

  const double before = P2d().ModeCost(d.modes[1], "CostlyGPS");
  for (int i = 0; i < 20; ++i) {
    Design c = d;
    const std::string what = FindMutation("cheapen").apply(&c, Context(&rng, -1, &f));
    INFO(what);
    REQUIRE(what.rfind("cheapen: mode 'inside' earns 0.95 reward/step at 80 % of the cost: ", 0) ==
            0);
    Design full = c;
    ApplyDefaults(&full, P2d());
    CHECK(P2d().ModeCost(full.modes[1], "CostlyGPS") < before);
    // approach untouched.
    REQUIRE(c.modes[0].sensors.size() == 1);
    CHECK(c.modes[0].sensors[0].numbers == d.modes[0].sensors[0].numbers);
    CHECK(c.modes[0].sensors[0].lists == d.modes[0].sensors[0].lists);
  }
}

TEST_CASE("offline proposals with feedback are reproducible and use it", "[search]") {
  const fs::path dir = Scratch("offline_feedback");
  OfflineDesigner designer;
  RunConfig config = Config();
  config.designer = "offline";
  DesignerInput parent;
  parent.id = "sensing";
  parent.yaml = kSensingInside;
  parent.design = Parse(kSensingInside);
  parent.metrics.J_mean = 420;
  parent.metrics.feedback = TwoModeFeedback();
  parent.feasible = true;
  auto propose = [&](uint64_t k) {
    Rng rng(31, k);
    ProposalContext c;
    c.task = &P2d();
    c.config = &config;
    c.offspring_id = "g001_o0";
    c.parent = parent;
    c.objective = "improve";
    c.rng = &rng;
    c.proposal_dir = dir;
    return designer.Propose(c);
  };
  int cheapened = 0, measured = 0;
  for (uint64_t k = 0; k < 30; ++k) {
    const Proposal p = propose(k);
    CHECK(propose(k).yaml == p.yaml);  // the same stream, the same offspring
    CHECK(ValidateDesignText(p.yaml, "offspring.yaml", Lookup).ok());
    cheapened += p.rationale.find("- cheapen: mode 'inside'") != std::string::npos;
    measured += p.rationale.find("(the measured q") != std::string::npos;
  }
  CHECK(ReadFile(dir / "operators.md").find("feedback: measured") != std::string::npos);
  CHECK(cheapened > 0);
  CHECK(measured > 0);
  fs::remove_all(dir);
}

TEST_CASE("the llm prompt shows the feedback table, or says it was not recorded", "[search]") {
  const fs::path run = Scratch("feedback_prompt");
  llm::LocalChatServer server;
  Endpoint env(server.base_url());
  const RunConfig config = Config();
  std::string announcement;
  std::unique_ptr<Designer> designer = MakeDesigner(config, &announcement);
  REQUIRE(designer->kind() == "llm");

  // an older metrics.h5 without the group: the designers still work and say so.
  DesignerInput old = WriteDesign(run, 0, "d01");
  CHECK_FALSE(old.metrics.feedback.has_value());
  // one with it, as Evaluate writes it now.
  DesignerInput fresh = WriteDesign(run, 0, "d02");
  io::MetricsSummary m = io::ReadMetrics(fresh.dir / "metrics.h5");
  m.feedback = MonolithFeedback();
  io::WriteMetrics(fresh.dir / "metrics.h5", m);
  fresh.metrics = io::ReadMetrics(fresh.dir / "metrics.h5");
  REQUIRE(fresh.metrics.feedback.has_value());

  ProposalContext c;
  c.task = &P2d();
  c.config = &config;
  c.generation = 1;
  c.offspring_id = "g001_o0";
  c.parent = fresh;
  c.inspirations = {old};
  c.objective = "improve";
  c.proposal_dir = run / "gen_001" / "designs" / "g001_o0" / "proposal";
  c.run_dir = run;
  server.Push(llm::Completion(kGood));
  REQUIRE(!designer->Propose(c).yaml.empty());
  const std::string prompt = ReadFile(c.proposal_dir / "call_1.prompt.md");
  INFO(prompt);
  CHECK(prompt.find("| monolith | 100 % | 50 | 0 | 0.4 | 100 % | 0 | - | -0.6 / 0.05 / 0.7 | "
                    "-0.5 / -0.02 / 0.55 | 0.037 / 0.21 / 0.77 | -2.5 / 0.1 / 2.6 |") !=
        std::string::npos);
  // the reference design's metrics.h5 predates the group.
  const size_t reference = prompt.find("Reference design 1");
  REQUIRE(reference != std::string::npos);
  CHECK(prompt.find("feedback: not recorded", reference) != std::string::npos);

  // the offline designer proposes from the older file too.
  OfflineDesigner offline;
  Rng rng(2);
  c.parent = old;
  c.inspirations.clear();
  c.rng = &rng;
  c.proposal_dir = run / "offline";
  fs::create_directories(c.proposal_dir);
  CHECK_FALSE(offline.Propose(c).yaml.empty());
  CHECK(ReadFile(c.proposal_dir / "operators.md").find("feedback: not recorded") !=
        std::string::npos);
  fs::remove_all(run);
}

// two modes, the inner one entered below r <= 0.02 and blind (1) or a one-sector detector of
// that edge (2) there; else 0 (as in offline_designer_test.cc).
int InsideKind(const Design& d) {
  if (d.modes.size() != 2) return 0;
  for (const Transition& t : d.transitions) {
    const int to = d.ModeIndex(t.to);
    if (to < 0 || t.when.rfind("r < ", 0) != 0 || std::stod(t.when.substr(4)) > 0.02) continue;
    const Mode& inner = d.modes[to];
    if (inner.sensors.empty()) return 1;
    if (inner.sensors.size() == 1 && inner.sensors[0].type == "SectorRadar" &&
        inner.sensors[0].numbers.at("sectors") == 1) {
      return 2;
    }
  }
  return 0;
}

TEST_CASE(
    "with a monolith's measured feedback the designer still finds sense-little-inside "
    "designs",
    "[search]") {
  const fs::path dir = Scratch("offline_feedback_inside");
  OfflineDesigner designer;
  RunConfig config = Config();
  config.designer = "offline";
  DesignerInput parent;
  parent.id = "sector10_sigma0.2";
  parent.yaml = ReadFile(fs::path(TaskDir("point-to-disk")) / "seeds" / "sector10_sigma0.2.yaml");
  parent.design = Parse(parent.yaml);
  parent.feasible = true;
  // r as measured for the smoke sector3 monolith (lemca feedback): mostly inside the disk.
  io::Feedback f = MonolithFeedback();
  f.modes[0].quantiles[2] = 0.00342;
  f.modes[0].quantiles[6] = 0.00855;
  f.modes[0].quantiles[10] = 0.492;
  int inside[2] = {0, 0};  // without, with feedback
  const int trials = 60;
  for (int with = 0; with < 2; ++with) {
    parent.metrics.feedback.reset();
    if (with) parent.metrics.feedback = f;
    for (int k = 0; k < trials; ++k) {
      Rng rng(21, static_cast<uint64_t>(k));
      ProposalContext c;
      c.task = &P2d();
      c.config = &config;
      c.offspring_id = "g001_o0";
      c.parent = parent;
      c.objective = "improve";
      c.rng = &rng;
      c.proposal_dir = dir;
      inside[with] += InsideKind(ParseDesign(designer.Propose(c).yaml, "x")) > 0;
    }
  }
  WARN("sense-little-inside two-mode proposals of "
       << trials << " from sector10_sigma0.2: " << inside[0] << " without feedback, " << inside[1]
       << " with it");
  CHECK(inside[1] >= trials / 5);
  fs::remove_all(dir);
}

TEST_CASE("lemca feedback recomputes the table from rollouts.h5", "[search][slow]") {
  const fs::path dir = Scratch("feedback_cli");
  io::RolloutsInfo info;
  info.task = "point-to-disk";
  info.mode_names = {"approach", "inside"};
  info.variable_names = {"r"};
  info.action_dim = 1;
  info.privileged_dim = 1;
  io::EpisodeRecord e;
  e.actions = {0, 0, 0, 0};
  e.privileged = {0, 0, 0, 0};
  e.rewards = {0, 0, 1, 1};
  e.costs = {0.5, 0.5, 0, 0};
  e.modes = {0, 0, 1, 1};
  e.variables = {0.3f, 0.1f, 0.005f, 0.002f};
  e.delta_modes = {0, 1, 1, -1};
  io::WriteRollouts(dir / "rollouts.h5", info, {e});
  io::WriteMetrics(dir / "metrics.h5", OneModeMetrics(100, 1, 0.1, 0, 1));

  const testing::RunResult r = testing::Lemca({"feedback", dir.string()}, dir / "out.txt");
  INFO(r.output);
  CHECK(r.rc == 0);
  CHECK(r.output.find("modes switched by δ") != std::string::npos);
  CHECK(r.output.find("- steps to the first reward: 3 ") != std::string::npos);
  CHECK(r.output.find("| approach | 50 % | 2 | 1 | 0 | 100 % | 0 | 0 % | 0.12 / 0.2 / 0.28 "
                      "(never rewarded) |") != std::string::npos);
  CHECK(r.output.find("| 0.0023 / 0.0035 / 0.0047 (0.002 .. 0.002) |") != std::string::npos);
  const testing::RunResult old =
      testing::Lemca({"feedback", "--stored", dir.string()}, dir / "out2.txt");
  CHECK(old.rc == 0);
  CHECK(old.output.find("feedback: not recorded") != std::string::npos);
  fs::remove_all(dir);
}

}  // namespace lemca::jobs
