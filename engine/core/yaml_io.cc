#include "engine/core/yaml_io.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "engine/core/check.h"
#include "engine/core/spellcheck.h"
#include "engine/core/text.h"

namespace lemca {

namespace {

Mark ToMark(const YAML::Mark& mark) {
  if (mark.line < 0 || mark.column < 0) return {};
  return {mark.line + 1, mark.column + 1};
}

// 1-based line and column of byte `pos` in `text` (columns count bytes).
Mark MarkAtByte(std::string_view text, size_t pos) {
  Mark mark{1, 1};
  for (size_t i = 0; i < pos && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++mark.line;
      mark.column = 1;
    } else {
      ++mark.column;
    }
  }
  return mark;
}

std::string Hex(unsigned char c) {
  static const char* digits = "0123456789abcdef";
  return std::string("0x") + digits[c >> 4] + digits[c & 15];
}

// text files only: well-formed utf-8 (text::IsUtf8) and no control characters other than
// tab, newline and carriage return; the first problem in the file is reported.
void CheckText(std::string_view text, const std::string& file) {
  size_t bad = text.size();
  const bool utf8 = text::IsUtf8(text, &bad);
  // control characters are ascii, so never part of a valid multi-byte sequence.
  for (size_t i = 0; i < bad; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f) {
      throw Error(
          Located(file, MarkAtByte(text, i), "not a text file: control character " + Hex(c)));
    }
  }
  if (!utf8) {
    const auto c = static_cast<unsigned char>(text[bad]);
    throw Error(Located(file, MarkAtByte(text, bad), "invalid UTF-8 (byte " + Hex(c) + ")"));
  }
}

// The first pass over the event stream: everything a config never needs is refused here,
// before yaml-cpp builds a node tree (so an alias bomb or a million-node file costs nothing).
class GuardHandler : public YAML::EventHandler {
 public:
  GuardHandler(const std::string& file, const YamlLimits& limits) : file_(file), limits_(limits) {}

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    Node(mark, anchor, kNull, nullptr);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    Fail(mark, "YAML anchors and aliases are not allowed");
  }
  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                const std::string& value) override {
    CheckTag(mark, tag);
    Node(mark, anchor, kScalar, &value);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    CheckTag(mark, tag);
    Node(mark, anchor, kSequence, nullptr);
  }
  void OnSequenceEnd() override { End(); }
  void OnMapStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    CheckTag(mark, tag);
    Node(mark, anchor, kMap, nullptr);
  }
  void OnMapEnd() override { End(); }
  void OnAnchor(const YAML::Mark& mark, const std::string&) override {
    Fail(mark, "YAML anchors and aliases are not allowed");
  }

 private:
  enum Kind { kNull, kScalar, kSequence, kMap };
  struct Frame {
    bool is_map = false;
    bool expect_key = true;
    std::set<std::string> keys;
  };

  [[noreturn]] void Fail(const YAML::Mark& mark, const std::string& message) const {
    throw Error(Located(file_, ToMark(mark), message));
  }

  void CheckTag(const YAML::Mark& mark, const std::string& tag) const {
    if (!tag.empty() && tag != "?" && tag != "!") {
      Fail(mark, "YAML tags are not allowed (found '" + tag + "')");
    }
  }

  void Node(const YAML::Mark& mark, YAML::anchor_t anchor, Kind kind, const std::string* value) {
    if (anchor != YAML::NullAnchor) Fail(mark, "YAML anchors and aliases are not allowed");
    if (++nodes_ > limits_.max_nodes) {
      Fail(mark, "more than " + std::to_string(limits_.max_nodes) + " YAML nodes");
    }
    if (!frames_.empty() && frames_.back().is_map && frames_.back().expect_key) {
      // a bad key is reported once the document parsed: an unclosed '[' also reads as a
      // key, and then the syntax error is the better message.
      if (kind == kScalar) {
        if (!frames_.back().keys.insert(*value).second)
          Fail(mark, "duplicate key '" + *value + "'");
      } else if (pending_.empty()) {
        pending_mark_ = mark;
        pending_ = kind == kNull ? "empty mapping key" : "mapping keys must be plain names";
      }
    }
    if (kind == kSequence || kind == kMap) {
      if (static_cast<int>(frames_.size()) >= limits_.max_depth) {
        Fail(mark, "YAML nested deeper than " + std::to_string(limits_.max_depth) + " levels");
      }
      frames_.push_back(Frame{kind == kMap, true, {}});
    } else {
      Completed();
    }
  }

  void End() {
    frames_.pop_back();
    Completed();
  }

  // a child of the innermost mapping is complete: keys and values alternate.
  void Completed() {
    if (!frames_.empty() && frames_.back().is_map) {
      frames_.back().expect_key = !frames_.back().expect_key;
    }
  }

 public:
  // throws the first bad key, if any (call after the document parsed).
  void Finish() const {
    if (!pending_.empty()) Fail(pending_mark_, pending_);
  }

 private:
  const std::string& file_;
  const YamlLimits& limits_;
  size_t nodes_ = 0;
  std::vector<Frame> frames_;
  std::string pending_;
  YAML::Mark pending_mark_;
};

std::string ShortText(const std::string& text) {
  constexpr size_t kMax = 40;
  if (text.size() <= kMax) return text;
  return text.substr(0, kMax) + "...";
}

std::string Prefix(std::string_view what) {
  return what.empty() ? std::string() : std::string(what) + ": ";
}

}  // namespace

YAML::Node ParseYaml(std::string_view text, const std::string& file, const YamlLimits& limits) {
  if (text.size() > limits.max_bytes) {
    throw Error(file + ": file is " + std::to_string(text.size()) + " bytes; the limit is " +
                std::to_string(limits.max_bytes) + " bytes");
  }
  CheckText(text, file);
  const std::string owned(text);
  try {
    // guard pass: one document at most, everything refused above checked on the events.
    std::istringstream stream(owned);
    YAML::Parser parser(stream);
    GuardHandler guard(file, limits);
    if (parser.HandleNextDocument(guard)) {
      guard.Finish();
      GuardHandler second(file, limits);
      if (parser.HandleNextDocument(second)) {
        throw Error(file + ": more than one YAML document (a '---' separator)");
      }
    }
    return YAML::Load(owned);
  } catch (const YAML::ParserException& e) {
    if (e.msg == YAML::ErrorMsg::UNKNOWN_ANCHOR) {
      throw Error(Located(file, ToMark(e.mark), "YAML anchors and aliases are not allowed"));
    }
    throw Error(Located(file, ToMark(e.mark), "invalid YAML: " + e.msg));
  } catch (const YAML::Exception& e) {
    throw Error(Located(file, ToMark(e.mark), "invalid YAML: " + e.msg));
  }
}

std::string ReadTextFile(const std::filesystem::path& path, size_t max_bytes) {
  const std::string file = path.string();
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw Error(file + ": no such file");
  if (!std::filesystem::is_regular_file(status)) throw Error(file + ": not a regular file");
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > max_bytes) {
    throw Error(file + ": file is " + std::to_string(size) + " bytes; the limit is " +
                std::to_string(max_bytes) + " bytes");
  }
  // read at most one byte past the limit, in case the file grows while we read it.
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(file + ": cannot open");
  std::string text(max_bytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw Error(file + ": read failed");
  text.resize(static_cast<size_t>(in.gcount()));
  if (text.size() > max_bytes) {
    throw Error(file + ": file is more than " + std::to_string(max_bytes) + " bytes");
  }
  return text;
}

YAML::Node LoadYamlFile(const std::filesystem::path& path, const YamlLimits& limits) {
  return ParseYaml(ReadTextFile(path, limits.max_bytes), path.string(), limits);
}

Mark MarkOf(const YAML::Node& node) {
  if (!node.IsDefined()) return {};
  return ToMark(node.Mark());
}

Mark ContentMark(const YAML::Node& scalar, std::string_view text) {
  if (!scalar.IsDefined()) return {};
  const YAML::Mark mark = scalar.Mark();
  if (mark.pos < 0 || static_cast<size_t>(mark.pos) >= text.size()) return ToMark(mark);
  const size_t pos = static_cast<size_t>(mark.pos);
  const char c = text[pos];
  if (c == '"' || c == '\'') return {mark.line + 1, mark.column + 2};
  if (c == '|' || c == '>') {
    // block scalar: the first non-blank line after the indicator line.
    size_t at = text.find('\n', pos);
    while (at != std::string_view::npos) {
      size_t first = at + 1;
      while (first < text.size() && text[first] == ' ') ++first;
      if (first < text.size() && text[first] != '\n') return MarkAtByte(text, first);
      at = text.find('\n', at + 1);
    }
  }
  return ToMark(mark);
}

std::string Located(const std::string& file, Mark mark, std::string_view message) {
  std::string out = file;
  if (mark.line > 0) out += ":" + std::to_string(mark.line) + ":" + std::to_string(mark.column);
  if (!out.empty()) out += ": ";
  return out + std::string(message);
}

void FailAt(const std::string& file, const YAML::Node& node, std::string_view message) {
  throw Error(Located(file, MarkOf(node), message));
}

std::string DescribeNode(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsMap()) return "a mapping";
  if (node.IsSequence()) return "a sequence";
  return "a scalar";
}

void RequireMap(const YAML::Node& node, const std::string& file, std::string_view what) {
  if (!node.IsMap())
    FailAt(file, node, Prefix(what) + "expected a mapping, got " + DescribeNode(node));
}

void RequireSequence(const YAML::Node& node, const std::string& file, std::string_view what) {
  if (!node.IsSequence()) {
    FailAt(file, node, Prefix(what) + "expected a sequence, got " + DescribeNode(node));
  }
}

void RequireScalar(const YAML::Node& node, const std::string& file, std::string_view what) {
  if (!node.IsScalar())
    FailAt(file, node, Prefix(what) + "expected a scalar, got " + DescribeNode(node));
}

bool IsPlainScalar(const YAML::Node& node) { return node.IsScalar() && node.Tag() == "?"; }

NumberText ScanNumber(std::string_view text, double* value) {
  std::string_view digits = text;
  if (!digits.empty() && digits[0] == '+') digits.remove_prefix(1);
  if (digits.empty() || (digits[0] == '-' && text[0] == '+')) return NumberText::kNotNumber;
  // yaml's and C's spellings of infinity and not-a-number.
  std::string lower = text::Lower(digits);
  if (!lower.empty() && lower[0] == '-') lower.erase(0, 1);
  if (lower == ".inf" || lower == ".nan" || lower == "inf" || lower == "nan" ||
      lower == "infinity") {
    return NumberText::kNotFinite;
  }
  const char first = digits[0] == '-' && digits.size() > 1 ? digits[1] : digits[0];
  if (!(std::isdigit(static_cast<unsigned char>(first)) || first == '.')) {
    return NumberText::kNotNumber;
  }
  double parsed = 0.0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), parsed,
                                         std::chars_format::general);
  if (end != digits.data() + digits.size()) return NumberText::kNotNumber;
  if (ec == std::errc::result_out_of_range) return NumberText::kOutOfRange;
  if (ec != std::errc()) return NumberText::kNotNumber;
  if (!std::isfinite(parsed)) return NumberText::kNotFinite;
  *value = parsed;
  return NumberText::kNumber;
}

std::string FormatNumber(double value) {
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, ec == std::errc() ? end : buffer);
}

double ReadDouble(const YAML::Node& node, const std::string& file, std::string_view what, double lo,
                  double hi) {
  const std::string where = Prefix(what);
  if (!node.IsScalar()) FailAt(file, node, where + "expected a number, got " + DescribeNode(node));
  const std::string& text = node.Scalar();
  if (!IsPlainScalar(node)) {
    FailAt(file, node, where + "expected a number, got the string \"" + ShortText(text) + "\"");
  }
  double value = 0.0;
  switch (ScanNumber(text, &value)) {
    case NumberText::kNumber:
      break;
    case NumberText::kNotNumber:
      FailAt(file, node, where + "expected a number, got '" + ShortText(text) + "'");
    case NumberText::kOutOfRange:
      FailAt(file, node, where + "number '" + ShortText(text) + "' is out of range");
    case NumberText::kNotFinite:
      FailAt(file, node, where + "'" + ShortText(text) + "' is not a finite number");
  }
  if (value < lo || value > hi) {
    FailAt(file, node,
           where + FormatNumber(value) + " is outside [" + FormatNumber(lo) + ", " +
               FormatNumber(hi) + "]");
  }
  return value;
}

int64_t ReadInt(const YAML::Node& node, const std::string& file, std::string_view what, int64_t lo,
                int64_t hi) {
  const double value = ReadDouble(node, file, what);
  if (value != std::floor(value) || std::abs(value) > 9007199254740992.0) {
    FailAt(file, node, Prefix(what) + "expected an integer, got " + FormatNumber(value));
  }
  const auto integer = static_cast<int64_t>(value);
  if (integer < lo || integer > hi) {
    FailAt(file, node,
           Prefix(what) + std::to_string(integer) + " is outside [" + std::to_string(lo) + ", " +
               std::to_string(hi) + "]");
  }
  return integer;
}

std::string ReadString(const YAML::Node& node, const std::string& file, std::string_view what) {
  if (!node.IsScalar())
    FailAt(file, node, Prefix(what) + "expected a string, got " + DescribeNode(node));
  return node.Scalar();
}

bool ReadBool(const YAML::Node& node, const std::string& file, std::string_view what) {
  if (IsPlainScalar(node)) {
    if (node.Scalar() == "true") return true;
    if (node.Scalar() == "false") return false;
  }
  const std::string got =
      node.IsScalar() ? "'" + ShortText(node.Scalar()) + "'" : DescribeNode(node);
  FailAt(file, node, Prefix(what) + "expected true or false, got " + got);
}

bool IsKeyName(std::string_view key) {
  if (key.empty() || key.size() > 64) return false;
  return std::all_of(key.begin(), key.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.';
  });
}

void CheckKeys(const YAML::Node& node, const std::string& file,
               const std::vector<std::string>& required, const std::vector<std::string>& optional,
               std::string_view what) {
  RequireMap(node, file, what);
  std::vector<std::string> known = required;
  known.insert(known.end(), optional.begin(), optional.end());
  for (const auto& entry : node) {
    const std::string key = entry.first.as<std::string>();
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      // a key that is no key name is some other file's content (a secret's first line, a
      // symlinked file): it is described, never quoted.
      if (!IsKeyName(key)) {
        FailAt(file, entry.first,
               Prefix(what) + "unknown key (not shown: " + std::to_string(key.size()) +
                   " characters that are not a key name); known: " + text::Join(known));
      }
      FailAt(file, entry.first, Prefix(what) + UnknownName("key", key, known));
    }
  }
  for (const std::string& key : required) {
    if (!node[key].IsDefined())
      FailAt(file, node, Prefix(what) + "missing required key '" + key + "'");
  }
}

}  // namespace lemca
