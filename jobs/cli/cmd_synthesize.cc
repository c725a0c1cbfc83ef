// lemca synthesize FILE --out DIR: MSC-PPO on one design (SPEC §12); prints
// {"out": DIR, "wall_s": ...}.
#include <memory>

#include "jobs/cli/command.h"
#include "jobs/cli/training_options.h"
#include "jobs/synthesis.h"

namespace lemca::cli {
namespace {

struct SynthesizeArgs {
  std::string file, out;
  SynthesisOptions options;
};

const Registrar kSynthesize(
    "synthesize", "train the mode-switching controller of a design (MSC-PPO)", [](CLI::App* sub) {
      auto a = std::make_shared<SynthesizeArgs>();
      sub->add_option("FILE", a->file, "design file (.yaml)")->required();
      sub->add_option("--out", a->out, "output folder (design.yaml, checkpoint.h5, train.h5)")
          ->required();
      sub->add_option("--cost-structure", a->options.cost_structure,
                      "cost structure recorded with the result (default: the task's first)");
      AddTrainingOptions(sub, &a->options);
      return [a]() {
        return PrintTrainingResult(a->out, jobs::SynthesizeDesign(a->file, a->options, a->out));
      };
    });

}  // namespace
}  // namespace lemca::cli
