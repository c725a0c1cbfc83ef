// lemca oracle TASK --out DIR: the task's full-state reference controller, trained like a
// design (SPEC §12); prints {"out": DIR, "wall_s": ...}. Evaluate it with lemca evaluate DIR.
#include <memory>

#include "jobs/cli/command.h"
#include "jobs/cli/training_options.h"
#include "jobs/synthesis.h"

namespace lemca::cli {
namespace {

struct OracleArgs {
  std::string task, out;
  SynthesisOptions options;
  SynthesizerFlags flags;
};

const Registrar kOracle("oracle", "train the task's full-state reference controller (J_oracle)",
                        [](CLI::App* sub) {
                          auto a = std::make_shared<OracleArgs>();
                          sub->add_option("TASK", a->task, "task, e.g. point-to-disk")->required();
                          sub->add_option("--out", a->out, "output folder")->required();
                          AddTrainingOptions(sub, &a->options, &a->flags);
                          return [a]() {
                            a->options.kind =
                                jobs::CommandLineOptions(a->task, a->flags.Block(), "command line");
                            return PrintTrainingResult(
                                a->out, jobs::SynthesizeOracle(a->task, a->out, a->options));
                          };
                        });

}  // namespace
}  // namespace lemca::cli
