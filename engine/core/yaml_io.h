// Strict YAML for every file a user or a designer writes: designs, run configs, budgets.
// yaml-cpp parses; these helpers refuse what a config never needs (anchors, aliases, tags,
// duplicate keys, deep nesting, huge files, binary data) and turn every problem into
// "file:line:col: message" with 1-based positions.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace YAML {
class Node;
}

namespace lemca {

// A position in a source file (1-based line and column; 0 = unknown).
struct Mark {
  int line = 0;
  int column = 0;
};

struct YamlLimits {
  size_t max_bytes = size_t{1} << 20;  // 1 MiB
  int max_depth = 32;                  // nested mappings/sequences
  size_t max_nodes = 100000;           // scalars + containers
};

// Parses one YAML document. Rejects, with file:line:col where known: text over
// limits.max_bytes, invalid UTF-8 or control characters, yaml syntax errors, anchors and
// aliases (so no alias bomb can expand), explicit tags, duplicate or non-scalar mapping keys,
// nesting deeper than limits.max_depth, more than limits.max_nodes nodes, and a second
// document. An empty document (or only comments) gives a null node.
YAML::Node ParseYaml(std::string_view text, const std::string& file, const YamlLimits& limits = {});

// Reads a regular file of at most max_bytes (size checked before reading, so /dev/zero or a
// 10 GB file is refused at once). Throws "path: no such file", "path: not a regular file",
// "path: file is N bytes; the limit is M bytes".
std::string ReadTextFile(const std::filesystem::path& path, size_t max_bytes);

// ReadTextFile + ParseYaml; the file name in messages is path.string().
YAML::Node LoadYamlFile(const std::filesystem::path& path, const YamlLimits& limits = {});

// 1-based position of a node; {0, 0} for an undefined node or one without a position.
Mark MarkOf(const YAML::Node& node);

// Where a scalar's characters begin in `text` (the text it was parsed from): one past the
// quote of a quoted scalar, the first character of a block scalar's first line.
Mark ContentMark(const YAML::Node& scalar, std::string_view text);

// "file:line:col: message", or "file: message" when the mark is unknown.
std::string Located(const std::string& file, Mark mark, std::string_view message);

// Throws lemca::Error(Located(file, MarkOf(node), message)).
[[noreturn]] void FailAt(const std::string& file, const YAML::Node& node, std::string_view message);

// Shape checks; `what` names the node in the message ("modes.approach: expected a mapping,
// got a sequence").
void RequireMap(const YAML::Node& node, const std::string& file, std::string_view what);
void RequireSequence(const YAML::Node& node, const std::string& file, std::string_view what);
void RequireScalar(const YAML::Node& node, const std::string& file, std::string_view what);

// "a mapping", "a sequence", "a scalar", "nothing".
std::string DescribeNode(const YAML::Node& node);

// True for a scalar written without quotes (only those can be numbers or booleans).
bool IsPlainScalar(const YAML::Node& node);

// How a scalar's text reads as a number: decimal or scientific notation, optional sign.
enum class NumberText { kNumber, kNotNumber, kOutOfRange, kNotFinite };
NumberText ScanNumber(std::string_view text, double* value);

// Shortest text that reads back as exactly `value` ("0.05", "8", "1e-07").
std::string FormatNumber(double value);

// Typed reads of plain scalars with domain checks; each throws
// "file:line:col: <what>: <problem>" (not a number, out of range, NaN/inf, outside [lo, hi],
// not an integer, not true/false).
double ReadDouble(const YAML::Node& node, const std::string& file, std::string_view what,
                  double lo = -std::numeric_limits<double>::max(),
                  double hi = std::numeric_limits<double>::max());
int64_t ReadInt(const YAML::Node& node, const std::string& file, std::string_view what,
                int64_t lo = -(int64_t{1} << 53), int64_t hi = int64_t{1} << 53);
std::string ReadString(const YAML::Node& node, const std::string& file, std::string_view what);
bool ReadBool(const YAML::Node& node, const std::string& file, std::string_view what);

// A key name: 1..64 letters, digits, '_', '-' or '.'.
bool IsKeyName(std::string_view key);

// Requires `node` to be a mapping whose keys are all in `required` or `optional` and that has
// every `required` key. Throws at the first unknown key (with did-you-mean) or missing key.
// An unknown key that is no key name is described by its length, never quoted (the file may
// be a secret reached through a symlink). A non-empty `what` prefixes the message.
void CheckKeys(const YAML::Node& node, const std::string& file,
               const std::vector<std::string>& required, const std::vector<std::string>& optional,
               std::string_view what = "");

}  // namespace lemca
