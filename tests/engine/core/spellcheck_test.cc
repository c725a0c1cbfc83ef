#include "engine/core/spellcheck.h"

#include <catch2/catch.hpp>

using lemca::DidYouMean;
using lemca::EditDistance;
using lemca::UnknownName;

TEST_CASE("edit distance counts insertions, deletions, substitutions and swaps", "[spellcheck]") {
  REQUIRE(EditDistance("", "") == 0);
  REQUIRE(EditDistance("abc", "") == 3);
  REQUIRE(EditDistance("sector", "sectors") == 1);
  REQUIRE(EditDistance("theta", "tehta") == 1);  // adjacent swap counts once
  REQUIRE(EditDistance("kitten", "sitting") == 3);
}

TEST_CASE("did you mean suggests the closest known name", "[spellcheck]") {
  const std::vector<std::string> keys = {"task",  "name",        "rationale",
                                         "modes", "transitions", "initial"};
  REQUIRE(DidYouMean("trasitions", keys) == " (did you mean 'transitions'?)");
  REQUIRE(DidYouMean("mode", keys) == " (did you mean 'modes'?)");
  REQUIRE(DidYouMean("Initial", keys) == " (did you mean 'initial'?)");  // case-insensitive
  REQUIRE(DidYouMean("gps", {"GPS", "SectorRadar"}) == " (did you mean 'GPS'?)");
  REQUIRE(DidYouMean("banana", keys).empty());
  REQUIRE(DidYouMean("rr", {"x", "y", "r", "theta"}) == " (did you mean 'r'?)");
  REQUIRE(DidYouMean(std::string(100000, 'a'), keys).empty());
}

TEST_CASE("unknown-name messages list the known names", "[spellcheck]") {
  REQUIRE(UnknownName("mode", "aproach", {"approach", "inside"}) ==
          "unknown mode 'aproach' (did you mean 'approach'?); known: approach, inside");
  REQUIRE(UnknownName("function", "floor", {"abs", "sqrt"}) ==
          "unknown function 'floor'; known: abs, sqrt");
  REQUIRE(UnknownName("mode", "x", {}) == "unknown mode 'x'; none are defined");
  const std::string cut = UnknownName("variable", std::string(1000, 'z'), {"x"});
  REQUIRE(cut == "unknown variable '" + std::string(64, 'z') + "...'; known: x");
}
