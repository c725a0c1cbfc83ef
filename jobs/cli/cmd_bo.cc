// lemca bo --template T1 --target 300 [--rounds 20 --per-round 3 --budget cpu --out DIR]:
// BO-MSC (jobs/bo/bo_run.h), every candidate trained and evaluated like a GA design.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "engine/core/check.h"
#include "engine/core/yaml_io.h"
#include "jobs/bo/bo_run.h"
#include "jobs/cli/command.h"
#include "jobs/generation.h"
#include "jobs/report/report_model.h"
#include "jobs/search/selection.h"

namespace lemca::cli {
namespace {

// a number as the reports print it: 4 significant digits.
std::string Short(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.4g", v);
  return buf;
}

struct BoArgs {
  std::string template_name;
  double target = 0.0;
  int rounds = 20;
  int per_round = 3;
  std::string budget;
  std::string out;
  std::string config;
  std::string executor;
  bool quiet = false;
};

const Registrar kBo(
    "bo", "BO-MSC: BayesOpt over a design template's free parameters", [](CLI::App* sub) {
      auto a = std::make_shared<BoArgs>();
      sub->add_option("--template", a->template_name,
                      "T1..T4 (tasks/<task>/templates/) or a template file")
          ->required();
      sub->add_option("--target", a->target, "J_target: minimise R subject to J >= target")
          ->required();
      sub->add_option("--rounds", a->rounds, "BO rounds (default 20)")->check(CLI::PositiveNumber);
      sub->add_option("--per-round", a->per_round, "candidates per round (default 3)")
          ->check(CLI::Range(1, 64));
      sub->add_option("--budget", a->budget, "training budget (default: the config's)");
      sub->add_option("--out", a->out, "run folder (default artifacts/bo_<template>_<target>)")
          ->transform(AbsoluteFolder);
      sub->add_option("--config", a->config, "base run config (default: the task's default.yaml)")
          ->check(CLI::ExistingFile);
      sub->add_option("--executor", a->executor, "where training runs (default: the config's)")
          ->check(CLI::IsMember({"local", "slurm"}));
      sub->add_flag("--quiet", a->quiet, "no live progress on stderr");
      return [a]() {
        jobs::bo::BoOptions o;
        o.template_name = a->template_name;
        o.target = a->target;
        o.rounds = a->rounds;
        o.per_round = a->per_round;
        o.budget = a->budget;
        o.run_dir = a->out.empty() ? std::filesystem::absolute("artifacts/bo_" + a->template_name +
                                                               "_" + FormatNumber(a->target))
                                   : std::filesystem::path(a->out);
        if (!a->config.empty()) o.config_file = a->config;
        o.executor = a->executor;
        o.lemca_binary = std::filesystem::read_symlink("/proc/self/exe");
        o.progress = !a->quiet;
        const auto outcomes = jobs::bo::RunBo(o);
        std::vector<jobs::DesignResult> all;
        for (const auto& r : outcomes) all.insert(all.end(), r.designs.begin(), r.designs.end());
        const std::vector<double> curve = jobs::bo::BestFeasibleCurve(all, a->target);
        std::cout << "bo " << a->template_name << " target " << FormatNumber(a->target) << ": "
                  << o.run_dir.string() << "\nevaluations  best feasible R/step\n";
        for (size_t i = 0; i < curve.size(); ++i) {
          std::cout << (i + 1) << "  " << (std::isfinite(curve[i]) ? Short(curve[i]) : "-") << "\n";
        }
        const jobs::DesignResult* best = jobs::ArchiveArgmin(all, a->target);
        if (best) {
          std::cout << "best: " << best->id << " J " << Short(best->metrics->J_mean) << " R/step "
                    << Short(best->metrics->R_per_step_mean)
                    << (jobs::Feasible(jobs::ToCandidate(*best), a->target) ? " feasible"
                                                                            : " infeasible")
                    << "\n";
        }
        return 0;
      };
    });

}  // namespace
}  // namespace lemca::cli
