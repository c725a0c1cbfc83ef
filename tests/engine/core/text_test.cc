// The text and hash helpers of engine/core: what every reader of designs, prompts and replies
// relies on.
#include "engine/core/text.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "engine/core/hash.h"

namespace lemca {
namespace {

using std::string_literals::operator""s;

size_t BadAt(const std::string& s) {
  size_t bad = 12345;
  return text::IsUtf8(s, &bad) ? std::string::npos : bad;
}

}  // namespace

TEST_CASE("utf-8 check: well-formed text passes, the first bad sequence is located", "[core]") {
  CHECK(text::IsUtf8(""));
  CHECK(text::IsUtf8("plain ascii\n\t"));
  CHECK(text::IsUtf8("\xc3\xa9t\xc3\xa9 \xe2\x80\x94 \xf0\x9f\x98\x80"));  // été — 😀
  CHECK(text::IsUtf8("\xf4\x8f\xbf\xbf"));                                 // U+10FFFF
  CHECK(BadAt("ab\xff") == 2);                                             // not a lead byte
  CHECK(BadAt("ab\xc3") == 2);                                             // cut short
  CHECK(BadAt("a\xc3(") == 1);                                             // not a continuation
  CHECK(BadAt("\xc0\x80") == 0);                                           // overlong nul
  CHECK(BadAt("x\xe0\x80\xaf") == 1);                                      // overlong '/'
  CHECK(BadAt("\xed\xa0\x80") == 0);                                       // a surrogate
  CHECK(BadAt("ok\xf4\x90\x80\x80") == 2);                                 // past U+10FFFF
  CHECK(BadAt("\x80") == 0);                                               // lone continuation
  CHECK(text::IsUtf8("a\0b"s));  // nul is valid utf-8 (yaml_io refuses control characters)
}

TEST_CASE("lines, blanks, case and joins", "[core]") {
  CHECK(text::SplitLines("a\nb\n") == std::vector<std::string>{"a", "b"});
  CHECK(text::SplitLines("a\n\nb") == std::vector<std::string>{"a", "", "b"});
  CHECK(text::SplitLines("").empty());
  CHECK(text::JoinLines({"a", "b"}) == "a\nb\n");
  CHECK(text::NormalizeNewlines("a\r\nb\rc\n") == "a\nb\nc\n");
  CHECK(text::Trim(" \t x y \r\n") == "x y");
  CHECK(text::Trim(" \n ").empty());
  CHECK(text::TrimRight("  x \n") == "  x");
  CHECK(text::Indent("\t  - x") == 3);
  CHECK(text::Lower("GPS Sector-7 \xc3\x89") == "gps sector-7 \xc3\x89");  // ascii only
  CHECK(text::Join({"a", "b", "c"}) == "a, b, c");
  CHECK(text::Join({"x"}, " ") == "x");
  CHECK(text::Join({}, ",").empty());
  CHECK(text::Utf8Prefix("ab\xc3\xa9", 3) == "ab");  // never half a sequence
  CHECK(text::Utf8Prefix("ab\xc3\xa9", 4) == "ab\xc3\xa9");
  CHECK(text::Utf8Prefix("ab\xc3\xa9z", 4) == "ab\xc3\xa9");
  CHECK(text::Utf8Prefix("\xf0\x9f\x98\x80", 3).empty());
}

TEST_CASE("one fixed-point and one duration formatter for tables and progress lines", "[core]") {
  CHECK(text::Fixed(306.5625, 1) == "306.6");
  CHECK(text::Fixed(0.0434961766, 5) == "0.04350");
  CHECK(text::Fixed(-2.0, 0) == "-2");
  CHECK(text::Duration(0.4) == "0s");
  CHECK(text::Duration(59.6) == "1m00s");  // rounded to the second, then split
  CHECK(text::Duration(65) == "1m05s");
  CHECK(text::Duration(7500) == "2h05m");
  CHECK(text::Duration(-1) == "?");
  CHECK(text::Duration(std::nan("")) == "?");
}

TEST_CASE("the 64-bit hash is FNV-1a (stored fingerprints keep their values)", "[core]") {
  // the published FNV-1a 64 test vectors.
  CHECK(HashHex("") == "cbf29ce484222325");
  CHECK(HashHex("a") == "af63dc4c8601ec8c");
  CHECK(HashHex("foobar") == "85944171f73967e8");
  // continued hashing equals hashing the concatenation; one byte changes the value.
  CHECK(Hash64("bar", Hash64("foo")) == Hash64("foobar"));
  CHECK(HashHex("design.yaml\n") != HashHex("design.yaml"));
  CHECK(Hex64(0x0123456789abcdefULL) == "0123456789abcdef");
  CHECK(Hex64(0) == "0000000000000000");
  static_assert(Hash64("a") == 0xaf63dc4c8601ec8cULL);
}

}  // namespace lemca
