// Line diffs for artifacts and reports: what a proposal changed in the parent design.
#pragma once

#include <string>

namespace lemca {

// A unified diff of `a` -> `b` ("--- a_label", "+++ b_label", "@@ -l,n +l,n @@" hunks with
// `context` lines around each change), from a longest-common-subsequence line match.
// Returns "" when the texts are equal. Inputs whose changed middle exceeds ~4M line pairs
// are diffed as one replaced region.
std::string UnifiedDiff(const std::string& a, const std::string& b,
                        const std::string& a_label = "parent/design.yaml",
                        const std::string& b_label = "child/design.yaml", int context = 3);

}  // namespace lemca
