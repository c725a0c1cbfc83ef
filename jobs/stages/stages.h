// The stage objects (one file per stage family); the registry in stage_registry.cc lists them.
#pragma once

#include "jobs/stages/stage.h"

namespace lemca::jobs {

const Stage& SelectStage();
const Stage& ProposeStage();
const Stage& ValidateStage();
const Stage& SynthesizeStage();
const Stage& EvaluateStage();
const Stage& SummarizeStage();
const Stage& SurviveStage();

// Stage helpers shared by the stage files.
namespace stage_util {

// The plan entry of the context's design; throws naming the plan when it has none.
PlanEntry EntryOf(const StageContext& c);
// The folder of a candidate's design in the tree.
fs::path DesignDirOf(const RunTree& tree, const Candidate& c);
// Design-file path as it appears in messages.
fs::path DesignFile(const StageContext& c);
// A job of `stage` for the context's design, its record in the design's .lemca/ folder.
JobSpec DesignJob(const StageContext& c, const char* stage);
// A job of `stage` for the whole generation, its record in the generation's .lemca/ folder.
JobSpec GenerationJob(const StageContext& c, const char* stage);
// `file` in the folder of every design of the context's generation, in plan order.
std::vector<fs::path> DesignFiles(const StageContext& c, const char* file);
// A metrics.h5 as a fingerprint input, by its values (MetricsDigest).
DigestedInput MetricsInput(const fs::path& metrics_h5);

}  // namespace stage_util
}  // namespace lemca::jobs
