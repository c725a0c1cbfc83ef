// validate: design.yaml against the task (SPEC §3), and the run's task; writes validation.txt.
#include "engine/design/validate.h"

#include "jobs/stages/stages.h"
#include "tasks/task_registry.h"

namespace lemca::jobs {
namespace {

class Validate : public Stage {
 public:
  std::string_view name() const override { return "validate"; }
  bool per_design() const override { return true; }

  JobSpec Spec(const StageContext& c) const override {
    const fs::path dir = c.tree.design(c.generation, c.design);
    JobSpec s = stage_util::DesignJob(c, "validate");
    s.inputs = {dir / "design.yaml"};
    s.upstream = {RunTree::Record(dir, "propose")};
    s.outputs = {dir / "validation.txt"};
    s.config = {{"task", c.config->task}};
    return s;
  }

  BodyResult Run(const StageContext& c) const override {
    const fs::path dir = c.tree.design(c.generation, c.design);
    const fs::path file = dir / "design.yaml";
    const auto lookup = [](std::string_view name) -> const TaskInfo& { return GetTaskInfo(name); };
    const std::string text = c.fs->Read(file);
    // a proposal that produced no design says why in its one comment line (propose.cc):
    // that reason, not "empty design file", is the verdict.
    constexpr std::string_view kNone = "# no design was proposed: ";
    if (text.starts_with(kNone)) {
      const std::string why = text.substr(2, text.find('\n') - 2);
      c.fs->Write(dir / "validation.txt", file.string() + ": " + why + "\n");
      return {Outcome::kFailed, "invalid: " + why};
    }
    Validation v = ValidateDesignText(text, file.string(), lookup);
    if (v.ok() && v.design.task != c.config->task) {
      v.diagnostics.push_back({file.string(), v.design.marks["task"],
                               "design is for task '" + v.design.task + "' but the run is for '" +
                                   c.config->task + "'"});
    }
    if (v.ok()) {
      c.fs->Write(dir / "validation.txt", "ok\n");
      return {};
    }
    const std::string message = v.Message();
    c.fs->Write(dir / "validation.txt", message + "\n");
    return {Outcome::kFailed, "invalid: " + message.substr(0, message.find('\n'))};
  }
};

}  // namespace

const Stage& ValidateStage() {
  static const Validate stage;
  return stage;
}

}  // namespace lemca::jobs
