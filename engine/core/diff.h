// The unified diff of lemca: what a proposal changed in its parent's design file
// (proposal/diff.patch, the report's diff view, the LLM refine loop). Standard format, so
// `patch -p0` and `git apply` read it.
#pragma once

#include <string>
#include <string_view>

namespace lemca {

// A unified diff of `a` -> `b`: "--- a_label" and "+++ b_label" headers, then
// "@@ -l,n +l,n @@" hunks with `context` unchanged lines around each change (hunks closer
// than 2 * context lines are merged). Lines are matched by a longest common subsequence
// after the common prefix and suffix are set aside; a changed middle of more than ~4M line
// pairs is shown as one replaced block. A last line without '\n' is followed by
// "\ No newline at end of file". Returns "" when the texts are equal.
std::string UnifiedDiff(std::string_view a, std::string_view b, std::string_view a_label,
                        std::string_view b_label, int context = 3);

}  // namespace lemca
