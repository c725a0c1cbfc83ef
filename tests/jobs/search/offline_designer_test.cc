// The offline designer: mutations stay within the task's domains and validate, the operators
// do what they say, proposals are reproducible from the seed, and it is a real search
// operator (from a feasible monolith it proposes cheaper two-mode designs that sense little
// inside).
#include "jobs/search/offline_designer.h"

#include <unistd.h>

#include <catch2/catch.hpp>
#include <map>

#include "engine/core/atomic_file.h"
#include "engine/design/design_yaml.h"
#include "engine/design/validate.h"
#include "jobs/search/mutation_params.h"
#include "jobs/search/mutations.h"
#include "tasks/task_registry.h"

namespace lemca::jobs {
namespace {

const TaskInfo& P2d() { return GetTaskInfo("point-to-disk"); }

Design Seed(const std::string& file) {
  const auto lookup = [](std::string_view n) -> const TaskInfo& { return GetTaskInfo(n); };
  const Validation v =
      ValidateDesignFile(fs::path(TaskDir("point-to-disk")) / "seeds" / file, lookup);
  REQUIRE(v.ok());
  return v.design;
}

DesignerInput Input(const std::string& file, double J, bool feasible) {
  DesignerInput in;
  in.id = fs::path(file).stem().string();
  in.design = Seed(file);
  in.yaml = ReadFile(fs::path(TaskDir("point-to-disk")) / "seeds" / file);
  in.metrics.J_mean = J;
  in.feasible = feasible;
  return in;
}

const char* kTwoMode = R"(task: point-to-disk
name: two-mode
modes:
  approach:
    sensors:
      - {type: SectorRadar, sectors: 8, bands: [0.01, 0.3]}
  inside:
    sensors: []
transitions:
  - {from: approach, to: inside, when: "r < 0.01"}
  - {from: inside, to: approach, when: "r >= 0.01"}
initial:
  - {mode: inside, when: "r < 0.01"}
  - {mode: approach}
)";

DesignerInput InputFromText(const std::string& id, const std::string& yaml, double J,
                            bool feasible) {
  const auto lookup = [](std::string_view n) -> const TaskInfo& { return GetTaskInfo(n); };
  const Validation v = ValidateDesignText(yaml, id, lookup);
  REQUIRE(v.ok());
  DesignerInput in;
  in.id = id;
  in.design = v.design;
  in.yaml = yaml;
  in.metrics.J_mean = J;
  in.feasible = feasible;
  return in;
}

MutationContext Context(Rng* rng, int direction) {
  MutationContext c;
  c.task = &P2d();
  c.cost_structure = "CostlyGPS";
  c.direction = direction;
  c.rng = rng;
  return c;
}

// two modes, the inner one entered when r is below a threshold of at most 0.02, and sensing
// there at most a detector of that threshold (blind = 1, detector = 2, else 0).
int InsideKind(const Design& d) {
  if (d.modes.size() != 2) return 0;
  for (const Transition& t : d.transitions) {
    const int to = d.ModeIndex(t.to);
    if (to < 0 || t.when.rfind("r < ", 0) != 0) continue;
    const double edge = std::stod(t.when.substr(4));
    if (edge > 0.02) continue;
    const Mode& inner = d.modes[to];
    if (inner.sensors.empty()) return 1;
    if (inner.sensors.size() == 1 && inner.sensors[0].type == "SectorRadar" &&
        inner.sensors[0].numbers.at("sectors") == 1 &&
        inner.sensors[0].lists.at("bands") == std::vector<double>{edge}) {
      return 2;
    }
  }
  return 0;
}

}  // namespace

TEST_CASE("threshold hints come from the task's variable docs", "[search]") {
  const auto hints = ThresholdHints(P2d());
  REQUIRE(hints.size() == 1);
  CHECK(hints[0].variable == "r");
  CHECK(hints[0].op == "<");
  CHECK(hints[0].value == 0.01);
  const auto lits = FindLiterals("r < 0.01 && abs(x2) >= 1e-3 || y > .5");
  REQUIRE(lits.size() == 3);
  CHECK(lits[0].value == 0.01);
  CHECK(lits[1].value == 1e-3);
  CHECK(lits[2].value == 0.5);
  CHECK(RoundSignificant(0.0123456) == 0.0123);
}

TEST_CASE("split adds a mode with complementary transitions and a covering initial rule",
          "[search]") {
  Rng rng(3);
  int splits = 0;
  for (int i = 0; i < 50; ++i) {
    Design d = Seed("sector5_sigma0.2.yaml");
    const std::string what = FindMutation("split").apply(&d, Context(&rng, -1));
    REQUIRE_FALSE(what.empty());
    CHECK(what.rfind("split: mode 'monolith' at ", 0) == 0);
    REQUIRE(d.modes.size() == 2);
    REQUIRE(d.transitions.size() == 2);
    CHECK(d.transitions[0].from == "monolith");
    CHECK(d.transitions[1].to == "monolith");
    CHECK(d.initial.size() == 2);
    CHECK(d.initial.back().when.empty());
    const auto lookup = [](std::string_view n) -> const TaskInfo& { return GetTaskInfo(n); };
    const Validation v = ValidateDesignText(SaveDesign(d, &P2d()), "split.yaml", lookup);
    if (v.ok()) ++splits;
  }
  CHECK(splits >= 45);  // a split on a variable's range is nearly always a valid design
}

TEST_CASE("merge and threshold moves edit multi-mode designs consistently", "[search]") {
  Rng rng(5);
  Design d = Seed("sector5_sigma0.2.yaml");
  // a fixed split so the edits below are checkable.
  Mode inside;
  inside.name = "inside";
  d.modes.push_back(inside);
  d.transitions = {{"monolith", "inside", "r < 0.01", {}, {}},
                   {"inside", "monolith", "r >= 0.01", {}, {}}};
  d.initial = {{"inside", "r < 0.01", {}, {}}, {"monolith", "", {}, {}}};
  Design moved = d;
  std::string what;
  for (int i = 0; i < 20 && what.find("every use") == std::string::npos; ++i) {
    moved = d;
    what = FindMutation("threshold").apply(&moved, Context(&rng, 0));
  }
  REQUIRE(what.find("every use") != std::string::npos);
  const std::string t = moved.transitions[0].when.substr(4);
  CHECK(t != "0.01");
  CHECK(moved.transitions[1].when == "r >= " + t);
  CHECK(moved.initial[0].when == "r < " + t);

  Design merged = d;
  CHECK(FindMutation("merge").apply(&merged, Context(&rng, 0)).rfind("merge: mode '", 0) == 0);
  CHECK(merged.modes.size() == 1);
  CHECK(merged.transitions.empty());
  CHECK(merged.initial.size() == 1);
}

TEST_CASE("every offline proposal validates and stays in domain and differs from its parent",
          "[search]") {
  const fs::path dir = fs::temp_directory_path() / ("lemca_offline_" + std::to_string(::getpid()));
  OfflineDesigner designer;
  RunConfig config;
  config.cost_structure = "CostlyGPS";
  config.target = 300;
  const auto lookup = [](std::string_view n) -> const TaskInfo& { return GetTaskInfo(n); };
  std::map<std::string, int> ops;
  const std::vector<std::string> parents = {"sector3.yaml", "gps_0.05_h5.yaml", "sector360.yaml",
                                            "sector10_sigma0.2.yaml"};
  int n = 0;
  for (int k = 0; k < 80; ++k) {
    Rng rng(11, 7, static_cast<uint64_t>(k));
    ProposalContext c;
    c.task = &P2d();
    c.config = &config;
    c.offspring_id = "g001_o" + std::to_string(k);
    c.parent = k % 5 == 4 ? InputFromText("two_mode", kTwoMode, 320, k % 2 == 1)
                          : Input(parents[k % 4], k % 2 ? 320 : 150, k % 2 == 1);
    c.inspirations = {Input(parents[(k + 1) % 4], 200, false)};
    c.objective = k % 5 == 0 ? "explore" : "improve";
    c.rng = &rng;
    c.proposal_dir = dir / c.offspring_id;
    const Proposal p = designer.Propose(c);
    const Validation v = ValidateDesignText(p.yaml, c.offspring_id, lookup);
    INFO(p.yaml);
    REQUIRE(v.ok());
    CHECK_FALSE(SameController(v.design, c.parent.design));
    CHECK(v.design.rationale.rfind("offline designer, objective " + c.objective, 0) == 0);
    CHECK(ReadFile(c.proposal_dir / "operators.md").find("accepted") != std::string::npos);
    for (const auto& op : OperatorsOf(v.design.rationale)) ops[op]++;
    ++n;
  }
  CHECK(n == 80);
  // the operators all get used.
  for (const char* op : {"perturb", "split", "merge", "threshold", "swap", "crossover", "history",
                         "bands", "sensor"}) {
    INFO(op);
    CHECK(ops[op] > 0);
  }
  fs::remove_all(dir);
}

TEST_CASE("proposals are reproducible from the stream", "[search]") {
  const fs::path dir =
      fs::temp_directory_path() / ("lemca_offline_rep_" + std::to_string(::getpid()));
  OfflineDesigner designer;
  RunConfig config;
  config.cost_structure = "CostlyGPS";
  auto propose = [&](uint64_t stream) {
    Rng rng(1, stream);
    ProposalContext c;
    c.task = &P2d();
    c.config = &config;
    c.offspring_id = "g001_o0";
    c.parent = Input("sector7.yaml", 320, true);
    c.objective = "improve";
    c.rng = &rng;
    c.proposal_dir = dir;
    return designer.Propose(c).yaml;
  };
  CHECK(propose(1) == propose(1));
  CHECK((propose(1) != propose(2) || propose(2) != propose(3)));
  fs::remove_all(dir);
}

TEST_CASE("an offspring never repeats a design of the archive even renamed", "[search]") {
  // from sector4, one sector less is sector3 (a seed): the archive already trained it.
  const fs::path dir =
      fs::temp_directory_path() / ("lemca_offline_archive_" + std::to_string(::getpid()));
  OfflineDesigner designer;
  RunConfig config;
  config.cost_structure = "CostlyGPS";
  const auto lookup = [](std::string_view n) -> const TaskInfo& { return GetTaskInfo(n); };
  DesignerInput sector3 = Input("sector3.yaml", 318, true);
  sector3.design.name = "renamed";  // names and rationales do not make a new controller
  int rejected = 0;
  for (uint64_t k = 0; k < 40; ++k) {
    Rng rng(5, k);
    ProposalContext c;
    c.task = &P2d();
    c.config = &config;
    c.offspring_id = "g001_o" + std::to_string(k);
    c.parent = Input("sector4.yaml", 365, true);
    c.archive = {Input("sector7.yaml", 389, true), sector3};
    c.objective = "improve";
    c.rng = &rng;
    c.proposal_dir = dir / c.offspring_id;
    const Validation v = ValidateDesignText(designer.Propose(c).yaml, c.offspring_id, lookup);
    REQUIRE(v.ok());
    for (const DesignerInput& known : c.archive)
      CHECK_FALSE(SameController(v.design, known.design));
    rejected += ReadFile(c.proposal_dir / "operators.md")
                    .find("rejected: the same controller as sector3 (gen 0)") != std::string::npos;
  }
  // the copy is a likely draw, so the check did reject some.
  CHECK(rejected > 0);
  fs::remove_all(dir);
}

TEST_CASE(
    "from a feasible monolith the designer finds cheaper sense-little-inside two-mode designs",
    "[search]") {
  const fs::path dir =
      fs::temp_directory_path() / ("lemca_offline_blind_" + std::to_string(::getpid()));
  OfflineDesigner designer;
  RunConfig config;
  config.cost_structure = "CostlyGPS";
  config.target = 300;
  int blind = 0, detector = 0, cheaper = 0;
  const int trials = 60;
  const DesignerInput parent = Input("sector10_sigma0.2.yaml", 320, true);
  const double parent_cost = P2d().ModeCost(parent.design.modes[0], "CostlyGPS");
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
    const Design d = ParseDesign(designer.Propose(c).yaml, "x");
    blind += InsideKind(d) == 1;
    detector += InsideKind(d) == 2;
    double min_cost = 1e9;
    for (const Mode& m : d.modes) {
      Design full = d;
      ApplyDefaults(&full, P2d());
      min_cost =
          std::min(min_cost, P2d().ModeCost(full.modes[full.ModeIndex(m.name)], "CostlyGPS"));
    }
    cheaper += min_cost < parent_cost;
  }
  WARN("from sector10_sigma0.2 (feasible): " << blind << " blind-inside and " << detector
                                             << " detector-inside two-mode proposals of " << trials
                                             << ", " << cheaper << " with a cheaper mode");
  // improving a feasible parent means cheaper sensing somewhere, nearly always.
  CHECK(cheaper >= trials * 8 / 10);
  // and about one proposal in three is the two-mode design that senses little inside: blind,
  // or (more often, since its monitor can then see the exit) a one-sector detector of r.
  CHECK(blind + detector >= trials / 5);
  CHECK(detector > 0);
  CHECK(blind > 0);
  fs::remove_all(dir);
}

}  // namespace lemca::jobs
