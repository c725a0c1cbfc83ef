// ParseReply, ParseDesignLog, StripReasoning: from reply text to its parts.
#include <algorithm>
#include <regex>
#include <set>

#include "engine/core/text.h"
#include "engine/llm/reply.h"

namespace lemca::llm {
namespace {

// marker lines, tolerant of blanks and of 5 to 9 marker characters.
const std::regex kSearchLine(R"(^\s*<{5,9}\s*SEARCH\s*$)");
const std::regex kDividerLine(R"(^\s*={5,9}\s*$)");
const std::regex kReplaceLine(R"(^\s*>{5,9}\s*REPLACE\s*$)");
const std::regex kFenceLine(R"(^\s*(`{3,}|~{3,})\s*([A-Za-z0-9_+.-]*)\s*.*$)");

// "NAME: x", "**NAME:** x", "- Name: x" outside blocks and fences.
const std::regex kKeyLine(
    R"(^\s*[-*_>#`\s]*(NAME|DESCRIPTION|Name|Description|name|description)\s*[*_`]*\s*:\s*[*_`]*\s*(.*)$)");

// lines that name a file: "File: x", "### x.py", "`src/a.cc`", "--- a/x", "+++ b/x", "diff --git".
const std::regex kFileKeyLine(
    R"(^\s*[*_`]*(?:File|Filename|File name|Path|file|filename|path)\s*[*_`]*\s*:\s*[*_`]*\s*([^\s*`]+)[*_`]*\s*$)");
const std::regex kBarePathLine(
    R"(^\s*(?:#+\s*)?[*_`]*([A-Za-z0-9_./\\-]*[A-Za-z_][A-Za-z0-9_./\\-]*\.[A-Za-z][A-Za-z0-9]{0,5})[*_`]*:?\s*$)");
const std::regex kDiffHeaderLine(
    R"(^(?:---|\+\+\+)\s+(?:[ab]/(\S+)|(\S+\.[A-Za-z][A-Za-z0-9]{0,5}))(?:\s+.*)?$|^diff --git\s+a/(\S+).*$)");

const std::set<std::string> kShellLanguages = {"bash", "sh",  "shell", "zsh",        "console",
                                               "fish", "ksh", "csh",   "powershell", "ps1",
                                               "pwsh", "cmd", "bat",   "batch",      "terminal"};

bool IsDesignFile(const std::string& path) {
  std::string base = path;
  const size_t slash = base.find_last_of("/\\");
  if (slash != std::string::npos) base = base.substr(slash + 1);
  return base == "design.yaml" || base == "design.yml";
}

// strips markdown emphasis and backticks around a captured value.
std::string Unquote(std::string v) {
  v = text::Trim(v);
  while (!v.empty() && (v.back() == '*' || v.back() == '_' || v.back() == '`')) v.pop_back();
  while (!v.empty() && (v.front() == '*' || v.front() == '_' || v.front() == '`')) v.erase(0, 1);
  return text::Trim(v);
}

// std::regex recurses per character: lines longer than this are never markers, fences or
// headers, and are not given to it (a 200 kB line would overflow the stack).
constexpr size_t kMaxPatternLine = 1024;

bool Matches(const std::string& line, std::smatch& m, const std::regex& re) {
  return line.size() <= kMaxPatternLine && std::regex_match(line, m, re);
}

bool Matches(const std::string& line, const std::regex& re) {
  return line.size() <= kMaxPatternLine && std::regex_match(line, re);
}

// the path of a diff header match.
std::string DiffPath(const std::smatch& m) {
  for (int g = 1; g <= 3; ++g) {
    if (m[g].matched) return m[g].str();
  }
  return "";
}

// the file a line names, or "" when it names none.
std::string NamedFile(const std::string& line) {
  std::smatch m;
  if (Matches(line, m, kFileKeyLine)) return m[1].str();
  if (Matches(line, m, kDiffHeaderLine)) return DiffPath(m);
  if (Matches(line, m, kBarePathLine)) return m[1].str();
  return "";
}

// checks the reply is small, text, and free of control bytes.
void CheckText(const std::string& reply, const char* what) {
  if (reply.size() > kMaxReplyBytes) {
    throw ReplyError(std::string(what) + " is " + std::to_string(reply.size()) +
                     " bytes, more than the " + std::to_string(kMaxReplyBytes) + "-byte limit");
  }
  size_t bad = 0;
  if (!text::IsUtf8(reply, &bad)) {
    throw ReplyError(std::string(what) + " is not text: invalid UTF-8 at byte " +
                     std::to_string(bad));
  }
  for (size_t i = 0; i < reply.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(reply[i]);
    if ((c < 0x20 && c != '\n' && c != '\r' && c != '\t') || c == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof(hex), "0x%02x", c);
      throw ReplyError(std::string(what) + " is not text: control byte " + hex + " at byte " +
                       std::to_string(i));
    }
  }
}

std::string Quote(const std::string& line) {
  std::string t = text::Trim(line);
  if (t.size() > 120) t = t.substr(0, 117) + "...";
  return "`" + t + "`";
}

struct Fence {
  std::string lang;         // lowercase info string ("" when bare)
  int line = 0;             // reply line of the opening fence
  bool has_blocks = false;  // a SEARCH/REPLACE block sits inside
  std::vector<std::string> lines;
};

}  // namespace

std::string StripReasoning(const std::string& reply) {
  std::string s = text::NormalizeNewlines(reply);
  for (const char* tag : {"think", "thinking", "reasoning"}) {
    const std::string open = std::string("<") + tag + ">";
    const std::string close = std::string("</") + tag + ">";
    for (size_t pos = s.find(open); pos != std::string::npos; pos = s.find(open, pos)) {
      const size_t end = s.find(close, pos + open.size());
      if (end == std::string::npos) {
        s.erase(pos);
        break;
      }
      s.erase(pos, end + close.size() - pos);
    }
  }
  return s;
}

ParsedReply ParseReply(const std::string& reply) {
  CheckText(reply, "reply");
  const std::vector<std::string> lines = text::SplitLines(StripReasoning(reply));
  ParsedReply out;

  enum class State { kOutside, kSearch, kReplace };
  State state = State::kOutside;
  std::vector<std::string> search, replace;
  int block_line = 0;
  std::optional<Fence> fence;
  std::vector<Fence> fences;
  std::string* open_description = nullptr;  // a DESCRIPTION: that may continue
  auto block_id = [&](int line) {
    return "block " + std::to_string(out.blocks.size() + 1) + " (reply line " +
           std::to_string(line) + ")";
  };

  for (size_t idx = 0; idx < lines.size(); ++idx) {
    const std::string& line = lines[idx];
    const int lineno = static_cast<int>(idx) + 1;
    const bool is_search = Matches(line, kSearchLine);
    const bool is_divider = Matches(line, kDividerLine);
    const bool is_replace = Matches(line, kReplaceLine);

    // inside a block: collect until the next marker.
    if (state == State::kSearch) {
      if (is_divider) {
        state = State::kReplace;
      } else if (is_search || is_replace) {
        throw ReplyError(block_id(block_line) + ": " + (is_search ? "a new SEARCH" : "REPLACE") +
                         " marker at reply line " + std::to_string(lineno) +
                         " before this block's =======");
      } else {
        search.push_back(line);
      }
      continue;
    }
    if (state == State::kReplace) {
      if (is_replace) {
        out.blocks.push_back({text::JoinLines(search), text::JoinLines(replace), block_line});
        // joined with a newline after each line; the block text has none at its end.
        for (std::string* s : {&out.blocks.back().search, &out.blocks.back().replace}) {
          if (!s->empty()) s->pop_back();
        }
        search.clear();
        replace.clear();
        if (fence) fence->has_blocks = true;
        state = State::kOutside;
      } else if (is_search || is_divider) {
        throw ReplyError(
            block_id(block_line) + ": " + (is_search ? "a new SEARCH marker" : "a second =======") +
            " at reply line " + std::to_string(lineno) + " before this block's >>>>>>> REPLACE");
      } else {
        replace.push_back(line);
      }
      continue;
    }

    // outside blocks: a block start, after checking the lines above it name no other file.
    if (is_search) {
      for (size_t back = 1; back <= 3 && back <= idx; ++back) {
        const std::string& above = lines[idx - back];
        if (text::Trim(above).empty() || Matches(above, kFenceLine)) continue;
        const std::string named = NamedFile(above);
        if (!named.empty() && !IsDesignFile(named)) {
          throw ReplyError(block_id(lineno) + " names another file (" + Quote(above) +
                           "); only the design file may be changed");
        }
        break;
      }
      state = State::kSearch;
      block_line = lineno;
      open_description = nullptr;
      continue;
    }
    if (is_divider || is_replace) {
      throw ReplyError("reply line " + std::to_string(lineno) + ": " + Quote(line) +
                       " outside a block (no <<<<<<< SEARCH before it)");
    }

    // fences: shell blocks are refused, yaml blocks are candidates for a full design.
    std::smatch m;
    if (Matches(line, m, kFenceLine)) {
      if (!fence) {
        fence.emplace();
        fence->lang = text::Lower(m[2].str());
        fence->line = lineno;
        if (kShellLanguages.count(fence->lang)) {
          throw ReplyError("reply line " + std::to_string(lineno) + " opens a ```" + fence->lang +
                           " block: shell commands are never run; reply only with edits to the "
                           "design file");
        }
      } else {
        fences.push_back(std::move(*fence));
        fence.reset();
      }
      open_description = nullptr;
      continue;
    }
    if (fence) {
      fence->lines.push_back(line);
      continue;
    }
    if (Matches(line, m, kDiffHeaderLine)) {
      const std::string named = DiffPath(m);
      if (!IsDesignFile(named)) {
        throw ReplyError("reply line " + std::to_string(lineno) +
                         " starts a diff of another file (" + Quote(line) +
                         "); only the design file may be changed");
      }
    }

    // NAME: and DESCRIPTION: lines (the first of each), descriptions may run on.
    if (Matches(line, m, kKeyLine)) {
      const std::string key = text::Lower(m[1].str());
      std::string* field = key == "name" ? &out.name : &out.description;
      open_description = nullptr;
      if (field->empty()) {
        *field = Unquote(m[2].str());
        if (key == "description") open_description = field;
      }
      continue;
    }
    if (open_description != nullptr) {
      if (text::Trim(line).empty() || open_description->size() > 2000) {
        open_description = nullptr;
      } else {
        *open_description += (open_description->empty() ? "" : " ") + text::Trim(line);
      }
    }
  }

  // unfinished structures mean a truncated reply.
  if (state != State::kOutside) {
    throw ReplyError(block_id(block_line) + ": no " +
                     (state == State::kSearch ? std::string("=======") : ">>>>>>> REPLACE") +
                     " before the reply ends (truncated reply?)");
  }
  if (fence) {
    if (fence->has_blocks || !out.blocks.empty()) {
      out.notes.push_back("the fence opened at reply line " + std::to_string(fence->line) +
                          " is not closed");
    } else if (fence->lang == "yaml" || fence->lang == "yml") {
      throw ReplyError("the ```yaml block opened at reply line " + std::to_string(fence->line) +
                       " is not closed (truncated reply?)");
    } else {
      fences.push_back(std::move(*fence));
    }
  }

  // full design: one yaml fence without blocks (a bare fence counts when it holds modes:).
  std::vector<const Fence*> yaml_fences;
  for (const Fence& f : fences) {
    if (f.has_blocks) continue;
    if (f.lang == "yaml" || f.lang == "yml") yaml_fences.push_back(&f);
  }
  if (yaml_fences.empty()) {
    for (const Fence& f : fences) {
      if (f.has_blocks || !f.lang.empty()) continue;
      for (const std::string& l : f.lines) {
        if (l.rfind("modes:", 0) == 0) {
          yaml_fences.push_back(&f);
          break;
        }
      }
    }
  }
  if (!out.blocks.empty()) {
    for (const Fence* f : yaml_fences) {
      out.notes.push_back("ignored the ```yaml block at reply line " + std::to_string(f->line) +
                          "; the SEARCH/REPLACE blocks were applied");
    }
    return out;
  }
  if (yaml_fences.size() > 1) {
    throw ReplyError("reply has " + std::to_string(yaml_fences.size()) +
                     " ```yaml blocks and no SEARCH/REPLACE block; send exactly one full design");
  }
  if (yaml_fences.empty()) {
    throw ReplyError(
        "reply has no SEARCH/REPLACE block and no ```yaml block: send edits as <<<<<<< SEARCH "
        "/ ======= / >>>>>>> REPLACE blocks, or the whole design in one ```yaml block");
  }
  std::vector<std::string> body = yaml_fences[0]->lines;
  while (!body.empty() && text::Trim(body.back()).empty()) body.pop_back();
  while (!body.empty() && text::Trim(body.front()).empty()) body.erase(body.begin());
  for (std::string& l : body) l = text::TrimRight(l);
  if (body.empty()) {
    throw ReplyError("the ```yaml block at reply line " + std::to_string(yaml_fences[0]->line) +
                     " is empty");
  }
  out.full_yaml = text::JoinLines(body);
  return out;
}

std::string ParseDesignLog(const std::string& reply) {
  CheckText(reply, "design-log reply");
  std::vector<std::string> lines = text::SplitLines(StripReasoning(reply));
  while (!lines.empty() && text::Trim(lines.back()).empty()) lines.pop_back();
  while (!lines.empty() && text::Trim(lines.front()).empty()) lines.erase(lines.begin());
  // one fence around the whole log is a wrapper, not content.
  std::smatch m;
  if (lines.size() >= 2 && Matches(lines.front(), m, kFenceLine) &&
      (m[2].str().empty() || text::Lower(m[2].str()) == "markdown" ||
       text::Lower(m[2].str()) == "md") &&
      Matches(lines.back(), kFenceLine)) {
    lines.erase(lines.begin());
    lines.pop_back();
  }
  for (std::string& l : lines) l = text::TrimRight(l);
  std::string log = text::Trim(text::JoinLines(lines));
  if (log.empty()) throw ReplyError("design-log reply is empty");
  return log + "\n";
}

}  // namespace lemca::llm
