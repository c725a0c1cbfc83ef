// lemca feedback DIR: the designers' feedback of an evaluated design folder recomputed from
// DIR/rollouts.h5 (engine/eval/feedback.h), printed as the prompts' table; with --stored, the
// /feedback group DIR/metrics.h5 holds instead ("feedback: not recorded" for an older file).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "engine/eval/feedback.h"
#include "engine/llm/feedback_table.h"
#include "jobs/cli/command.h"

namespace lemca::cli {
namespace {

struct FeedbackArgs {
  std::string dir;
  bool stored = false;
};

const Registrar kFeedback(
    "feedback", "per-mode feedback of an evaluated design folder, from its rollouts.h5",
    [](CLI::App* sub) {
      auto a = std::make_shared<FeedbackArgs>();
      sub->add_option("DIR", a->dir, "design folder holding rollouts.h5 and metrics.h5")
          ->required();
      sub->add_flag("--stored", a->stored, "print the group metrics.h5 holds instead");
      return [a]() {
        const std::filesystem::path dir(a->dir);
        if (a->stored) {
          std::cout << llm::FormatFeedback(io::ReadFeedback(dir / "metrics.h5")) << "\n";
        } else {
          std::cout << llm::FormatFeedback(eval::FeedbackFromRollouts(dir / "rollouts.h5"));
        }
        return 0;
      };
    });

}  // namespace
}  // namespace lemca::cli
