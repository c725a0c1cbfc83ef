// Internal to engine/design: the checks ValidateDesign runs on mock interpretable states.
#pragma once

#include <vector>

#include "engine/design/design.h"
#include "engine/design/validate.h"

namespace lemca {

// On every probe state (ProbeStates): each predicate's arithmetic stays finite (no division
// by zero, log(0), sqrt(-1) or overflow, seen through the floating-point exception flags, so
// `1/r > 5` at r = 0 is caught although its value is 1); some initial rule holds; and every
// mode is reachable from the initial modes by transitions that fire on some probe. `d` must
// have passed the schema checks (names resolve, predicates compile).
void CheckOnProbes(const Design& d, const TaskInfo& task, std::vector<Diagnostic>* out);

}  // namespace lemca
