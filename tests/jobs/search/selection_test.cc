// Selection (Algorithm 3): the feasible-first rank, tournaments, inspirations, the explore
// draw, survival, the variants' parent rules, and reproducibility from the run seed.
#include "jobs/search/selection.h"

#include <catch2/catch.hpp>
#include <map>
#include <set>

#include "jobs/search/plan_io.h"

namespace lemca::jobs {
namespace {

Candidate C(const std::string& id, double J, double R, int gen = 0) {
  Candidate c;
  c.id = id;
  c.generation = gen;
  c.J = J;
  c.R = R;
  return c;
}

std::vector<Candidate> Population10() {
  return {C("a", 310, 0.09), C("b", 450, 0.20), C("c", 290, 0.01), C("d", 100, 0.001),
          C("e", 305, 0.05), C("f", 250, 0.02), C("g", 320, 0.30), C("h", 299, 0.005),
          C("i", 500, 0.50), C("j", 30, 0.0)};
}

RunConfig Config() {
  RunConfig c;
  c.target = 300;
  c.seed = 1;
  return c;
}

}  // namespace

TEST_CASE("feasible designs rank first by cost and infeasible ones by shortfall", "[search]") {
  const auto ranked = Ranked(Population10(), 300);
  std::vector<std::string> ids;
  for (const auto& c : ranked) ids.push_back(c.id);
  // feasible by R: e(0.05) a(0.09) b(0.20) g(0.30) i(0.50); then shortfall h(1) c(10) f(50)...
  CHECK(ids == std::vector<std::string>{"e", "a", "b", "g", "i", "h", "c", "f", "d", "j"});
  CHECK(Feasible(C("x", 300, 1), 300));
  CHECK_FALSE(Feasible(C("x", 299.9, 0), 300));
  // clutter-nav: the success-rate constraint comes before everything.
  Candidate ok = C("ok", 10, 1.0), bad = C("bad", 50, 0.1);
  ok.success_rate = 0.9;
  bad.success_rate = 0.5;
  CHECK(RanksBefore(ok, bad, 40));
  CHECK_FALSE(Feasible(bad, 40));
}

TEST_CASE("a tournament returns the best of T distinct entrants", "[search]") {
  const auto pop = Population10();
  Rng rng(42);
  std::map<std::string, int> wins;
  for (int i = 0; i < 2000; ++i) wins[pop[Tournament(pop, 5, 300, &rng)].id]++;
  // the best design wins whenever it is drawn (half the time); the 4 worst can never win.
  CHECK(wins["e"] > 800);
  CHECK(wins["e"] < 1200);
  for (const char* never : {"f", "d", "j"}) CHECK(wins[never] == 0);
  // T >= N: always the best.
  for (int i = 0; i < 20; ++i) CHECK(pop[Tournament(pop, 50, 300, &rng)].id == "e");
}

TEST_CASE("offspring plans are reproducible and follow the paper's parameters", "[search]") {
  const auto pop = Population10();
  const RunConfig config = Config();
  const auto plan = PlanOffspring(config, 1, pop, pop, std::nullopt);
  REQUIRE(plan.size() == 3);
  for (size_t k = 0; k < plan.size(); ++k) {
    CHECK(plan[k].id == "g001_o" + std::to_string(k));
    CHECK(plan[k].inspirations.size() == 3);
    std::set<std::string> distinct = {plan[k].parent.id};
    for (const auto& i : plan[k].inspirations) distinct.insert(i.id);
    CHECK(distinct.size() == 4);
  }
  // same seed and generation: the same plan; another generation or seed: another draw.
  const auto again = PlanOffspring(config, 1, pop, pop, std::nullopt);
  const auto other_gen = PlanOffspring(config, 2, pop, pop, std::nullopt);
  RunConfig other_seed = config;
  other_seed.seed = 2;
  const auto other = PlanOffspring(other_seed, 1, pop, pop, std::nullopt);
  auto key = [](const std::vector<OffspringPlan>& p) {
    std::string s;
    for (const auto& o : p) {
      s += o.parent.id + o.objective;
      for (const auto& i : o.inspirations) s += i.id;
    }
    return s;
  };
  CHECK(key(again) == key(plan));
  CHECK((key(other_gen) != key(plan) || key(other) != key(plan)));

  // the explore rate over many generations is rho = 0.2.
  int explore = 0, total = 0;
  for (int g = 1; g <= 400; ++g) {
    for (const auto& o : PlanOffspring(config, g, pop, pop, std::nullopt)) {
      explore += o.objective == "explore";
      ++total;
    }
  }
  CHECK(explore / static_cast<double>(total) == Approx(0.2).margin(0.04));
}

TEST_CASE("a small population gives fewer inspirations and no hang", "[search]") {
  const RunConfig config = Config();
  const auto plan = PlanOffspring(config, 1, {C("only", 10, 0.1)}, {}, std::nullopt);
  REQUIRE(plan.size() == 3);
  CHECK(plan[0].parent.id == "only");
  CHECK(plan[0].inspirations.empty());
  CHECK_THROWS_WITH(PlanOffspring(config, 1, {}, {}, std::nullopt),
                    "generation 1: the population is empty (no design of the previous "
                    "generation was evaluated)");
}

TEST_CASE("the refine variants pick the best or the latest design without inspirations",
          "[search]") {
  const auto pop = Population10();
  RunConfig config = Config();
  config.variant = "refine-best+log";
  for (const auto& o : PlanOffspring(config, 3, pop, pop, std::nullopt)) {
    CHECK(o.parent.id == "e");
    CHECK(o.inspirations.empty());
  }
  config.variant = "refine-latest+log";
  const Candidate latest = C("g002_o2", 10, 1, 2);
  for (const auto& o : PlanOffspring(config, 3, pop, pop, latest)) {
    CHECK(o.parent.id == "g002_o2");
    CHECK(o.inspirations.empty());
  }
  config.variant = "single-chat";
  CHECK(PlanOffspring(config, 3, pop, pop, latest)[0].parent.id == "g002_o2");
}

TEST_CASE("survival keeps the top N - N_new of the previous population plus the offspring",
          "[search]") {
  RunConfig config = Config();
  config.ga.population = 6;
  config.ga.offspring = 2;
  const auto pop = Ranked(Population10(), 300);
  const std::vector<Candidate> offspring = {C("g001_o0", 400, 0.001, 1), C("g001_o1", 5, 0.0, 1)};
  const auto next = Survive(config, pop, offspring);
  std::vector<std::string> ids;
  for (const auto& c : next) ids.push_back(c.id);
  // top 4 of the previous (e a b g) + both offspring, ranked; a weak offspring still enters.
  CHECK(ids == std::vector<std::string>{"g001_o0", "e", "a", "b", "g", "g001_o1"});
}

TEST_CASE("plan and population files round-trip", "[search]") {
  GenerationPlan plan;
  plan.generation = 2;
  plan.variant = "ga+log";
  plan.seed = 5;
  plan.designs.push_back({"g002_o0", "", C("a", 310.25, 0.0912, 1), {C("b", 450, 0.2)}, "explore"});
  plan.designs.push_back({"g002_o1", "", C("c", 3, 0.1), {}, "improve"});
  const GenerationPlan back = ParsePlan(SavePlan(plan), "plan.yaml");
  REQUIRE(back.designs.size() == 2);
  CHECK(back.designs[0].parent.J == 310.25);
  CHECK(back.designs[0].parent.generation == 1);
  CHECK(back.designs[0].inspirations[0].id == "b");
  CHECK(back.designs[1].inspirations.empty());
  CHECK(SavePlan(back) == SavePlan(plan));

  Population p{1, 300, Ranked(Population10(), 300)};
  const Population pb = ParsePopulation(SavePopulation(p), "population.yaml");
  CHECK(pb.designs.size() == 10);
  CHECK(pb.designs.front().id == "e");
  CHECK(SavePopulation(pb) == SavePopulation(p));
  CHECK_THROWS_WITH(
      ParsePlan("generation: 1\nvariant: ga\nseed: 1\ndesigns:\n  - {id: x, objective: improve}\n",
                "p.yaml"),
      "p.yaml:5:5: designs: entry 'x' needs a parent");
}

}  // namespace lemca::jobs
