// Text helpers for every file lemca reads or writes (designs, prompts, replies, configs):
// UTF-8 checks, lines, blanks and case. One of each, here; callers do not keep their own.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace lemca::text {

// Whether `s` is well-formed UTF-8 (no overlong forms, no surrogates, nothing past
// U+10FFFF); on failure *bad_offset is the offset of the first byte of the bad sequence.
bool IsUtf8(std::string_view s, size_t* bad_offset = nullptr);

// The longest prefix of `s` of at most `max_bytes` bytes that does not end inside a UTF-8
// sequence (for cutting long text to a limit).
std::string_view Utf8Prefix(std::string_view s, size_t max_bytes);

// Lines of `s` without their '\n' (a final newline does not add an empty line).
std::vector<std::string> SplitLines(std::string_view s);

// Joins lines with '\n' after each line.
std::string JoinLines(const std::vector<std::string>& lines);

// `parts` with `separator` between them ("a, b, c").
std::string Join(const std::vector<std::string>& parts, std::string_view separator = ", ");

// `s` with "\r\n" and lone "\r" turned into "\n".
std::string NormalizeNewlines(std::string_view s);

// Blanks are space, tab, '\r' and '\n'.
std::string Trim(std::string_view s);       // blanks off both ends
std::string TrimRight(std::string_view s);  // blanks off the end
size_t Indent(std::string_view line);       // leading spaces and tabs

// ASCII lower case; other bytes (UTF-8 included) unchanged.
std::string Lower(std::string_view s);

// `v` with `decimals` digits after the point ("306.6"), for tables and progress lines. The
// one other number formatter is FormatNumber (yaml_io.h): the shortest text that reads back
// as `v`, for files, fingerprints and messages.
std::string Fixed(double v, int decimals);

// A duration rounded to the second: "42s", "3m07s", "2h05m"; "?" when negative or not finite.
std::string Duration(double seconds);

}  // namespace lemca::text
