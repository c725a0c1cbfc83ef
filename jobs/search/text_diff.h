// Line diffs of design files, for proposal/diff.patch and the report.
#pragma once

#include <string>
#include <string_view>

namespace lemca::jobs {

// A unified diff (3 lines of context) from `before` to `after`; "" when they are equal.
std::string UnifiedDiff(std::string_view before, std::string_view after,
                        const std::string& before_name, const std::string& after_name);

}  // namespace lemca::jobs
