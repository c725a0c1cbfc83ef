// Small text helpers shared by the prompt and reply code.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace lemca::text {

// Whether `s` is well-formed UTF-8; on failure *bad_offset is the first bad byte.
bool IsUtf8(std::string_view s, size_t* bad_offset = nullptr);

// Lines of `s` without their '\n' (a final newline does not add an empty line).
std::vector<std::string> SplitLines(std::string_view s);

// Joins lines with '\n' after each line.
std::string JoinLines(const std::vector<std::string>& lines);

// `s` with "\r\n" and lone "\r" turned into "\n".
std::string NormalizeNewlines(std::string_view s);

std::string Trim(std::string_view s);       // blanks off both ends
std::string TrimRight(std::string_view s);  // blanks off the end
size_t Indent(std::string_view line);       // leading spaces and tabs

// FNV-1a 64-bit, continued from `h`.
uint64_t Fnv1a(std::string_view s, uint64_t h = 0xcbf29ce484222325ULL);
std::string Hex64(uint64_t v);  // 16 lowercase hex digits

}  // namespace lemca::text
