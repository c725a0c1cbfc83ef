// The generation files the stages hand each other: plan.yaml (what each design of a
// generation is made from) and population.yaml (the ranked survivors). Our own YAML,
// written canonically and read back strictly.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "jobs/search/selection.h"

namespace lemca::jobs {

struct PlanEntry {
  std::string id;                       // design id, the folder name under designs/
  std::string seed;                     // gen 0: seed file, relative to the task folder
  Candidate parent;                     // gen >= 1
  std::vector<Candidate> inspirations;  // gen >= 1
  std::string objective;                // "seed" | "improve" | "explore"
};

struct GenerationPlan {
  int generation = 0;
  std::string variant;
  uint64_t seed = 0;
  std::vector<PlanEntry> designs;
};

std::string SavePlan(const GenerationPlan& plan);
GenerationPlan ParsePlan(std::string_view text, const std::string& path);

struct Population {
  int generation = 0;
  double target = 0.0;
  std::vector<Candidate> designs;  // ranked, best first
};

std::string SavePopulation(const Population& population);
Population ParsePopulation(std::string_view text, const std::string& path);

}  // namespace lemca::jobs
