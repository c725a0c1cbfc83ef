// Suggestions for misspelled names (ninja's SpellcheckString idea): an unknown key, sensor
// type, mode, variable or function is reported with the closest known name.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace lemca {

// Edit distance with adjacent transpositions (optimal string alignment); case-sensitive.
int EditDistance(std::string_view a, std::string_view b);

// " (did you mean 'x'?)" for the closest name in `known`, or "" when none is close enough.
// Distance is measured case-insensitively and must be at most 0 for one character, 1 up to 3
// characters, 2 up to 6, else 3; ties go to the earlier name in `known`.
std::string DidYouMean(std::string_view word, const std::vector<std::string>& known);

// "unknown <what> '<word>' (did you mean 'x'?); known: a, b, c" (the list is cut after 40
// names). The shape every "unknown name" error in lemca takes.
std::string UnknownName(std::string_view what, std::string_view word,
                        const std::vector<std::string>& known);

}  // namespace lemca
