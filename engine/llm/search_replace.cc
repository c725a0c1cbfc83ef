// ApplySearchReplace and ApplyReply: SEARCH/REPLACE blocks onto the parent design text.
#include <yaml-cpp/yaml.h>

#include <algorithm>

#include "engine/core/text.h"
#include "engine/llm/reply.h"

namespace lemca::llm {
namespace {

// a line compared loosely: indentation cut, inner runs of blanks collapsed, trailing cut.
std::string Loose(const std::string& line) {
  std::string out;
  bool blank = false;
  for (char c : text::Trim(line)) {
    if (c == ' ' || c == '\t') {
      blank = true;
      continue;
    }
    if (blank && !out.empty()) out += ' ';
    blank = false;
    out += c;
  }
  return out;
}

std::string FirstLine(const std::string& search) {
  for (const std::string& l : text::SplitLines(search)) {
    if (!text::Trim(l).empty()) return text::Trim(l);
  }
  return "";
}

std::string Quote(const std::string& s) {
  std::string t = s.size() > 120 ? s.substr(0, 117) + "..." : s;
  return "`" + t + "`";
}

// 2 * lcs / (|a| + |b|) over characters: how alike two lines are, in [0, 1].
double Similarity(const std::string& a, const std::string& b) {
  if (a.empty() && b.empty()) return 1.0;
  const std::string x = a.substr(0, 200), y = b.substr(0, 200);
  std::vector<int> prev(y.size() + 1, 0), cur(y.size() + 1, 0);
  for (size_t i = 1; i <= x.size(); ++i) {
    for (size_t j = 1; j <= y.size(); ++j) {
      cur[j] = x[i - 1] == y[j - 1] ? prev[j - 1] + 1 : std::max(prev[j], cur[j - 1]);
    }
    std::swap(prev, cur);
  }
  return 2.0 * prev[y.size()] / static_cast<double>(x.size() + y.size());
}

// the design line most like `wanted`, as " (closest design line N: `...`)", or "".
std::string ClosestLine(const std::vector<std::string>& lines, const std::string& wanted) {
  const std::string w = Loose(wanted);
  double best = 0.0;
  size_t best_i = 0;
  for (size_t i = 0; i < lines.size(); ++i) {
    const double s = Similarity(Loose(lines[i]), w);
    if (s > best) {
      best = s;
      best_i = i;
    }
  }
  if (best < 0.6) return "";
  return "; closest design line " + std::to_string(best_i + 1) + ": " +
         Quote(text::Trim(lines[best_i]));
}

std::string LineList(const std::vector<size_t>& starts) {
  std::string out;
  for (size_t i = 0; i < starts.size() && i < 5; ++i) {
    out += (i == 0 ? "" : i + 1 == starts.size() ? " and " : ", ") + std::to_string(starts[i] + 1);
  }
  if (starts.size() > 5) out += ", ...";
  return out;
}

// one block onto `doc`; returns true when the loose pass was needed.
bool ApplyBlock(std::string* doc, const SearchReplaceBlock& block, int number) {
  const std::string id = "block " + std::to_string(number);
  const std::string first = FirstLine(block.search);
  if (first.empty()) {
    throw ReplyError(id + ": SEARCH text is empty; quote the design lines to replace");
  }

  // exact: the SEARCH text occurs once as written.
  std::vector<size_t> hits;
  for (size_t pos = doc->find(block.search); pos != std::string::npos;
       pos = doc->find(block.search, pos + 1)) {
    hits.push_back(pos);
  }
  if (hits.size() == 1) {
    size_t begin = hits[0], end = hits[0] + block.search.size();
    // an empty REPLACE of whole lines removes the lines, not just their text.
    if (block.replace.empty() && (begin == 0 || (*doc)[begin - 1] == '\n') && end < doc->size() &&
        (*doc)[end] == '\n') {
      ++end;
    }
    doc->replace(begin, end - begin, block.replace);
    return false;
  }
  std::vector<std::string> lines = text::SplitLines(*doc);
  if (hits.size() > 1) {
    std::vector<size_t> starts;
    for (size_t h : hits) starts.push_back(std::count(doc->begin(), doc->begin() + h, '\n'));
    throw ReplyError(id + ": SEARCH text matches " + std::to_string(hits.size()) +
                     " places in the design (lines " + LineList(starts) + "; first line: " +
                     Quote(first) + "); add neighbouring lines so it matches once");
  }

  // loose: line by line, one indentation shift for the whole block.
  std::vector<std::string> want = text::SplitLines(block.search);
  while (!want.empty() && text::Trim(want.back()).empty()) want.pop_back();
  while (!want.empty() && text::Trim(want.front()).empty()) want.erase(want.begin());
  std::vector<std::string> want_loose;
  for (const std::string& w : want) want_loose.push_back(Loose(w));
  struct Match {
    size_t start;
    long shift;  // design indent - search indent
  };
  std::vector<std::string> lines_loose;
  for (const std::string& l : lines) lines_loose.push_back(Loose(l));
  std::vector<Match> matches;
  for (size_t s = 0; s + want.size() <= lines.size(); ++s) {
    bool ok = true;
    bool have_shift = false;
    long shift = 0;
    for (size_t k = 0; k < want.size() && ok; ++k) {
      const std::string& have = lines[s + k];
      if (lines_loose[s + k] != want_loose[k]) {
        ok = false;
      } else if (!want_loose[k].empty()) {
        const long d =
            static_cast<long>(text::Indent(have)) - static_cast<long>(text::Indent(want[k]));
        if (!have_shift) {
          shift = d;
          have_shift = true;
        } else if (d != shift) {
          ok = false;
        }
      }
    }
    if (ok) matches.push_back({s, shift});
  }
  if (matches.empty()) {
    throw ReplyError(id + ": SEARCH text not found in the design (first line: " + Quote(first) +
                     ClosestLine(lines, first) +
                     "); copy the lines exactly from the current design");
  }
  if (matches.size() > 1) {
    std::vector<size_t> starts;
    for (const Match& m : matches) starts.push_back(m.start);
    throw ReplyError(id + ": SEARCH text matches " + std::to_string(matches.size()) +
                     " places in the design when whitespace is ignored (lines " + LineList(starts) +
                     "; first line: " + Quote(first) +
                     "); add neighbouring lines so it matches once");
  }

  // replace the matched lines with REPLACE, shifted by the same indentation.
  const Match& m = matches[0];
  std::vector<std::string> with;
  for (const std::string& r : text::SplitLines(block.replace)) {
    std::string line = text::TrimRight(r);
    if (!line.empty()) {
      if (m.shift > 0) {
        line.insert(0, static_cast<size_t>(m.shift), ' ');
      } else if (m.shift < 0) {
        line.erase(0, std::min(static_cast<size_t>(-m.shift), text::Indent(line)));
      }
    }
    with.push_back(line);
  }
  const bool had_final_newline = !doc->empty() && doc->back() == '\n';
  lines.erase(lines.begin() + m.start, lines.begin() + m.start + want.size());
  lines.insert(lines.begin() + m.start, with.begin(), with.end());
  *doc = text::JoinLines(lines);
  if (!had_final_newline && !doc->empty()) doc->pop_back();
  return true;
}

// a top-level string field of a YAML text, or "" (bad YAML is the validator's to report).
std::string TopLevelString(const std::string& yaml, const char* key) {
  try {
    YAML::Node root = YAML::Load(yaml);
    if (root.IsMap() && root[key] && root[key].IsScalar()) return text::Trim(root[key].Scalar());
  } catch (const YAML::Exception&) {
  }
  return "";
}

}  // namespace

std::string ApplySearchReplace(const std::string& parent,
                               const std::vector<SearchReplaceBlock>& blocks,
                               std::vector<std::string>* notes) {
  std::string doc = text::NormalizeNewlines(parent);
  for (size_t i = 0; i < blocks.size(); ++i) {
    const int number = static_cast<int>(i) + 1;
    if (ApplyBlock(&doc, blocks[i], number) && notes != nullptr) {
      notes->push_back("block " + std::to_string(number) +
                       " matched with whitespace tolerance (first line: " +
                       Quote(FirstLine(blocks[i].search)) + ")");
    }
  }
  return doc;
}

ProposalResult ApplyReply(const std::string& parent_yaml, const std::string& reply) {
  ParsedReply parsed = ParseReply(reply);
  ProposalResult result;
  result.notes = std::move(parsed.notes);
  const std::string parent = text::NormalizeNewlines(parent_yaml);
  if (parsed.full_yaml) {
    result.new_yaml = *parsed.full_yaml;
    result.full_rewrite = true;
  } else {
    result.new_yaml = ApplySearchReplace(parent, parsed.blocks, &result.notes);
    result.blocks_applied = static_cast<int>(parsed.blocks.size());
  }
  if (result.new_yaml.empty() || result.new_yaml.back() != '\n') result.new_yaml += '\n';
  std::string parent_nl = parent;
  if (parent_nl.empty() || parent_nl.back() != '\n') parent_nl += '\n';
  if (result.new_yaml == parent_nl) {
    throw ReplyError(
        "the reply's edits leave the design unchanged; change at least one mode, sensor, "
        "transition or initial rule");
  }
  // the name and description: the reply's lines, else the design's own fields.
  result.name = parsed.name.empty() ? TopLevelString(result.new_yaml, "name") : parsed.name;
  result.description = parsed.description.empty() ? TopLevelString(result.new_yaml, "rationale")
                                                  : parsed.description;
  return result;
}

}  // namespace lemca::llm
