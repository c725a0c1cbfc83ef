// The feedback block of a design (metrics.h5 /feedback, engine/io/feedback.h) as the short
// markdown table the designer prompts show ({{design_feedback}}, prompts/README.md): one row
// per mode, the per-episode figures above it. A design whose metrics.h5 predates the group
// shows kFeedbackNotRecorded.
#pragma once

#include <optional>
#include <string>

#include "engine/io/feedback.h"

namespace lemca::llm {

inline constexpr const char* kFeedbackNotRecorded = "feedback: not recorded";

// The table (numbers with 3 significant digits, "-" where a value is undefined), or
// kFeedbackNotRecorded for nullopt.
std::string FormatFeedback(const std::optional<io::Feedback>& feedback);

}  // namespace lemca::llm
