// BO-MSC: the template loader's errors, the GP and the optimiser's rules, and `lemca bo` end
// to end at the smoke budget (resume, another template refused, a GA command refused).
#include <catch2/catch.hpp>
#include <cmath>
#include <set>

#include "engine/core/check.h"
#include "engine/core/rng.h"
#include "jobs/bo/bo_run.h"
#include "tasks/task_registry.h"
#include "tests/jobs/run_util.h"

namespace lemca::jobs::bo {
namespace {

using testing::Lemca;
using testing::ScratchDir;
using testing::Slurp;
using testing::SourceDir;

std::string TemplateText(const std::string& file) {
  return Slurp(SourceDir() / "tasks" / "point-to-disk" / "templates" / file);
}

std::string Message(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}

// T1 with d1 fixed at 0.1, s_approach in [1, 2] and s_inner in [1, inner] (or 2 when 0).
std::string SmallT1(int inner) {
  std::string text = TemplateText("T1.yaml");
  text = Replace(text, "s_approach: {int: [1, 16]}", "s_approach: {int: [1, 2]}");
  text = inner > 0 ? Replace(text, "s_inner: {int: [1, 16]}",
                             "s_inner: {int: [1, " + std::to_string(inner) + "]}")
                   : Replace(Replace(text, "  s_inner: {int: [1, 16]}\n", ""), "${s_inner}", "2");
  text = Replace(text, "  d1: {real: [0.005, 1.0], log: true}\n", "");
  for (size_t at = text.find("${d1}"); at != std::string::npos; at = text.find("${d1}"))
    text.replace(at, 5, "0.1");
  return text;
}

TEST_CASE("the four templates load with the paper's parameter counts and valid centres", "[bo]") {
  const std::vector<std::pair<std::string, int>> expected = {
      {"T1", 3}, {"T2", 5}, {"T3", 7}, {"T4", 6}};
  for (const auto& [name, dims] : expected) {
    const Template t = LoadTemplate(ResolveTemplateFile("point-to-disk", name));
    CHECK(t.name == name);
    CHECK(t.dims() == dims);
    CHECK(t.Check(t.Centre()).empty());
  }
  const Template t2 = LoadTemplate(ResolveTemplateFile("point-to-disk", "T2"));
  // the centre's band edges increase (spread evenly in log space) and are what is written.
  const ParamValues c = t2.Centre();
  CHECK(c.at("d1") < c.at("d2"));
  CHECK(c.at("d2") < c.at("d3"));
  CHECK(c.at("s_approach") == 9.0);  // round(1 + 0.5 * 15)
  const std::string yaml = t2.Instantiate(c, "r000_c0", "test");
  CHECK(yaml.find("name: r000_c0") != std::string::npos);
  CHECK(yaml.find("${") == std::string::npos);
  // any point of the cube maps to a design inside the domains with ordered edges.
  Rng rng(3, 1);
  for (int i = 0; i < 200; ++i) {
    std::vector<double> u(t2.dims());
    for (double& x : u) x = rng.Uniform(-0.2, 1.2);
    const ParamValues v = t2.FromUnit(u);
    const std::string bad = t2.Check(v);
    // rounding to 3 digits may make two edges equal: the optimiser skips such points.
    if (!bad.empty()) CHECK(bad.find("must increase") != std::string::npos);
  }
}

TEST_CASE("bad templates are refused with file:line and the cause", "[bo]") {
  const std::string t1 = TemplateText("T1.yaml");
  const auto parse = [](const std::string& text) {
    return Message([&] { ParseTemplate(text, "T.yaml"); });
  };
  // a parameter without a domain
  const std::string no_domain =
      Replace(t1, "d1: {real: [0.005, 1.0], log: true}", "d1: {log: true}");
  CHECK_THAT(parse(no_domain),
             Catch::Contains("T.yaml:11:7:") && Catch::Contains("parameter without a domain"));
  // an unknown key, with did-you-mean
  CHECK_THAT(parse(Replace(t1, "rationale:", "rationael:")),
             Catch::Contains("T.yaml:7:") && Catch::Contains("rationale"));
  CHECK_THAT(parse(Replace(t1, "s_inner: {int: [1, 16]}", "s_inner: {int: [1, 16], step: 2}")),
             Catch::Contains("T.yaml:10:27:") && Catch::Contains("step"));
  // an empty domain, an undeclared placeholder, an unused parameter
  CHECK_THAT(parse(Replace(t1, "s_inner: {int: [1, 16]}", "s_inner: {int: [4, 4]}")),
             Catch::Contains("lo < hi"));
  CHECK_THAT(
      parse(Replace(t1, "sectors: ${s_inner}", "sectors: ${s_innr}")),
      Catch::Contains("T.yaml:22:40:") && Catch::Contains("${s_innr} is not a declared parameter"));
  CHECK_THAT(parse(Replace(t1, "sectors: ${s_inner}", "sectors: 2")),
             Catch::Contains("T.yaml:10:3:") && Catch::Contains("never used"));
  // a template whose design is not valid for the task
  CHECK_THAT(parse(Replace(t1, "s_inner: {int: [1, 16]}", "s_inner: {int: [400, 500]}")),
             Catch::Contains("design at the centre of the space is invalid"));
  // values out of the domain, wherever they come from
  const Template t = ParseTemplate(t1, "T.yaml");
  ParamValues v = t.Centre();
  v["d1"] = 1.5;
  CHECK_THAT(Message([&] { t.Instantiate(v, "x", "state.yaml:9"); }),
             Catch::Contains("state.yaml:9: d1 = 1.5 is outside [0.005, 1]"));
}

TEST_CASE("the GP interpolates its data and is uncertain away from it", "[bo]") {
  Eigen::MatrixXd x(5, 1);
  Eigen::VectorXd y(5);
  for (int i = 0; i < 5; ++i) {
    x(i, 0) = i / 4.0;
    y(i) = std::sin(3.0 * x(i, 0));
  }
  GaussianProcess gp;
  gp.Fit(x, y);
  double m, var;
  gp.Predict(x.row(2).transpose(), &m, &var);
  CHECK(m == Approx(y(2)).margin(0.05));
  double m_far, var_far;
  Eigen::VectorXd far(1);
  far << 3.0;
  gp.Predict(far, &m_far, &var_far);
  CHECK(var_far > 10 * var);
  CHECK(ExpectedImprovement(0.0, 1.0, 0.0) == Approx(1.0 / std::sqrt(2.0 * 3.14159265358979)));
  CHECK(ProbabilityAtLeast(300.0, 1e-6, 250.0) == Approx(1.0));
}

// a synthetic task on T1: J falls as the approach radar gets coarser, R grows with sectors;
// the optimiser must reach the cheapest feasible corner with few evaluations.
TEST_CASE("the optimiser starts at the centre, is feasible-first, deterministic, and improves",
          "[bo]") {
  const Template t = LoadTemplate(ResolveTemplateFile("point-to-disk", "T1"));
  const auto evaluate = [](const ParamValues& v, Observation* o) {
    o->ok = true;
    o->J = 250.0 + 10.0 * v.at("s_approach") - 200.0 * v.at("d1");  // feasible: s >= ~6
    o->R = 0.01 * v.at("s_approach") + 0.002 * v.at("s_inner");
  };
  std::vector<Observation> obs;
  std::vector<std::string> first_ids;
  for (int round = 0; round < 8; ++round) {
    const RoundPlan plan = ProposeRound(t, obs, 300.0, round, 3, /*seed=*/5);
    REQUIRE(plan.candidates.size() == 3);
    if (round == 0) {
      CHECK(plan.acquisition == "centre+maximin");
      CHECK(DescribeValues(t, plan.candidates[0].values) == DescribeValues(t, t.Centre()));
    }
    // the same inputs give the same candidates
    const RoundPlan again = ProposeRound(t, obs, 300.0, round, 3, 5);
    for (int k = 0; k < 3; ++k) {
      CHECK(DescribeValues(t, again.candidates[k].values) ==
            DescribeValues(t, plan.candidates[k].values));
    }
    for (const Candidate& c : plan.candidates) {
      Observation o;
      o.id = c.id;
      o.round = round;
      o.values = c.values;
      evaluate(c.values, &o);
      // never a point already evaluated
      for (const Observation& old : obs)
        CHECK(DescribeValues(t, old.values) != DescribeValues(t, c.values));
      obs.push_back(o);
    }
  }
  double best = 1e9;
  for (const Observation& o : obs) {
    if (o.J >= 300.0) best = std::min(best, o.R);
  }
  // the cheapest feasible point is s_approach = 6, s_inner = 1 with a small d1: R = 0.062.
  CHECK(best < 0.085);  // the centre (s 9, 9) costs 0.108
  // infeasible data only: the acquisition is P(feasible)
  std::vector<Observation> bad = {obs[0]};
  bad[0].J = 10.0;
  CHECK(ProposeRound(t, bad, 300.0, 1, 2, 5).acquisition == "P(feasible)");
}

TEST_CASE("a small space of integers is used up, then rounds come short instead of failing",
          "[bo]") {
  // T1 with 2 x 4 sector counts and d1 fixed: 8 points, asked for 5 rounds of 3.
  const Template t = ParseTemplate(SmallT1(4), "T.yaml");
  CHECK(t.Points(kExhaustiblePoints).size() == 8);
  CHECK(t.Points(7).empty());  // too many to list
  CHECK(LoadTemplate(ResolveTemplateFile("point-to-disk", "T1")).Points(1 << 20).empty());
  std::vector<Observation> obs;
  std::vector<size_t> sizes;
  std::set<std::string> seen;
  for (int round = 0; round < 5; ++round) {
    const RoundPlan plan = ProposeRound(t, obs, 300.0, round, 3, /*seed=*/5);
    sizes.push_back(plan.candidates.size());
    for (const Candidate& c : plan.candidates) {
      CHECK(seen.insert(DescribeValues(t, c.values)).second);
      Observation o;
      o.id = c.id;
      o.round = round;
      o.values = c.values;
      o.ok = true;
      o.J = 200.0 + 20.0 * c.values.at("s_approach");
      o.R = 0.01 * c.values.at("s_inner");
      obs.push_back(o);
    }
  }
  CHECK(sizes == std::vector<size_t>{3, 3, 2, 0, 0});
  CHECK(seen.size() == 8);
}

TEST_CASE("lemca bo runs rounds of smoke trainings, resumes, and refuses another template",
          "[bo][e2e][slow]") {
  const fs::path dir = ScratchDir("bo_e2e");
  const fs::path run = dir / "bo_t1";
  const std::vector<std::string> args = {"bo",
                                         "--template",
                                         "T1",
                                         "--target",
                                         "300",
                                         "--rounds",
                                         "2",
                                         "--per-round",
                                         "2",
                                         "--budget",
                                         "smoke",
                                         "--config",
                                         testing::SmokeConfig().string(),
                                         "--out",
                                         run.string(),
                                         "--quiet"};
  // one round, then the run is continued to two: round 0 is not redone.
  std::vector<std::string> one_round = args;
  one_round[6] = "1";
  const auto start = Lemca(one_round, dir / "start.log");
  INFO(start.output);
  REQUIRE(start.rc == 0);
  CHECK(!fs::exists(run / "gen_001"));
  const auto round0 = testing::Snap(run / "gen_000", {"logs", ".lemca"});
  const auto first = Lemca(args, dir / "first.log");
  INFO(first.output);
  CHECK(testing::Snap(run / "gen_000", {"logs", ".lemca"}) == round0);
  REQUIRE(first.rc == 0);
  CHECK_THAT(first.output, Catch::Contains("evaluations  best feasible R/step"));
  for (const char* f :
       {"run.yaml", "bo.yaml", "bo_template.yaml", "gen_000/bo_state.yaml", "gen_001/bo_state.yaml",
        "gen_000/designs/r000_c0/metrics.h5", "gen_001/designs/r001_c1/metrics.h5",
        "gen_001/designs/r001_c1/proposal/bo.md"}) {
    CHECK(fs::is_regular_file(run / f));
  }
  // round 1 saw round 0's two evaluations
  const std::string state = Slurp(run / "gen_001" / "bo_state.yaml");
  CHECK_THAT(state, Catch::Contains("id: r000_c0") && Catch::Contains("id: r000_c1"));
  // a rerun only hashes: no design folder is touched
  const auto before = testing::Snap(run, {"logs", ".lemca"});
  const auto again = Lemca(args, dir / "again.log");
  REQUIRE(again.rc == 0);
  CHECK(testing::Snap(run, {"logs", ".lemca"}) == before);
  const auto tail = [](const std::string& s) { return s.substr(s.find("bo T1 target 300:")); };
  CHECK(tail(again.output) == tail(first.output));
  // another template on the same folder, a GA command, a state of another template
  std::vector<std::string> t2 = args;
  t2[2] = "T2";
  CHECK_THAT(Lemca(t2, dir / "t2.log").output,
             Catch::Contains("uses template T1") && Catch::Contains("asked for T2"));
  CHECK_THAT(Lemca({"generation", "--run", run.string(), "--gen", "0"}, dir / "ga.log").output,
             Catch::Contains("a BO-MSC run"));
  const Template t2_template = LoadTemplate(ResolveTemplateFile("point-to-disk", "T2"));
  CHECK_THAT(Message([&] {
               ParseState(Slurp(run / "gen_001" / "bo_state.yaml"), "gen_001/bo_state.yaml",
                          t2_template);
             }),
             Catch::Contains("gen_001/bo_state.yaml:2:") &&
                 Catch::Contains("this state is from template T1"));
  // a value outside its domain in a state file: the file and line, whoever reads it.
  std::string edited = Slurp(run / "gen_001" / "bo_state.yaml");
  const size_t c0 = edited.find("- {id: r001_c0");
  REQUIRE(c0 != std::string::npos);
  const size_t d1 = edited.find("d1: ", c0);
  edited.replace(d1, edited.find('}', d1) - d1, "d1: 5");
  { std::ofstream(run / "gen_001" / "bo_state.yaml") << edited; }
  const auto bad =
      Lemca({"stage", "propose", "--run", run.string(), "--gen", "1", "--design", "r001_c0"},
            dir / "bad.log");
  CHECK(bad.rc == 2);
  CHECK_THAT(bad.output, Catch::Contains("gen_001/bo_state.yaml:") &&
                             Catch::Contains("d1 = 5 is outside [0.005, 1]"));
  fs::remove_all(dir);
}

TEST_CASE("lemca bo on a space of two points evaluates both and stops, saying so",
          "[bo][e2e][slow]") {
  const fs::path dir = ScratchDir("bo_small");
  { std::ofstream(dir / "T_small.yaml") << SmallT1(0); }
  const std::vector<std::string> args = {"bo",
                                         "--template",
                                         (dir / "T_small.yaml").string(),
                                         "--target",
                                         "300",
                                         "--rounds",
                                         "4",
                                         "--per-round",
                                         "3",
                                         "--budget",
                                         "smoke",
                                         "--config",
                                         testing::SmokeConfig().string(),
                                         "--out",
                                         (dir / "run").string(),
                                         "--quiet"};
  const auto r = Lemca(args, dir / "bo.log");
  INFO(r.output);
  CHECK(r.rc == 0);
  CHECK_THAT(r.output,
             Catch::Contains("space is exhausted after round 0 (2 points, all evaluated)"));
  CHECK(fs::is_regular_file(dir / "run" / "gen_000" / "designs" / "r000_c1" / "metrics.h5"));
  CHECK(!fs::exists(dir / "run" / "gen_000" / "designs" / "r000_c2"));
  CHECK(!fs::exists(dir / "run" / "gen_001"));
  // a rerun asking for more rounds stops at the same place, redoing nothing.
  const auto before = testing::Snap(dir / "run" / "gen_000", {"logs", ".lemca"});
  std::vector<std::string> more = args;
  more[6] = "9";
  const auto again = Lemca(more, dir / "again.log");
  CHECK(again.rc == 0);
  CHECK_THAT(again.output, Catch::Contains("space is exhausted after round 0"));
  CHECK(testing::Snap(dir / "run" / "gen_000", {"logs", ".lemca"}) == before);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lemca::jobs::bo
