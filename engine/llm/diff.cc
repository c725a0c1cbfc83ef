#include "engine/llm/diff.h"

#include <algorithm>
#include <cstdint>
#include <vector>

#include "engine/llm/text.h"

namespace lemca {
namespace {

constexpr size_t kMaxTableCells = 4'000'000;

struct Op {
  char kind;  // ' ' kept, '-' only in a, '+' only in b
  const std::string* line;
};

// lcs edit script of two line ranges, appended to `ops`.
void DiffMiddle(const std::vector<std::string>& a, size_t a0, size_t a1,
                const std::vector<std::string>& b, size_t b0, size_t b1, std::vector<Op>* ops) {
  const size_t n = a1 - a0;
  const size_t m = b1 - b0;
  if (n == 0 || m == 0 || n * m > kMaxTableCells) {
    for (size_t i = a0; i < a1; ++i) ops->push_back({'-', &a[i]});
    for (size_t j = b0; j < b1; ++j) ops->push_back({'+', &b[j]});
    return;
  }
  // len[i][j] = lcs of a[a0+i..a1) and b[b0+j..b1), filled from the back.
  std::vector<uint32_t> len((n + 1) * (m + 1), 0);
  auto at = [&](size_t i, size_t j) -> uint32_t& { return len[i * (m + 1) + j]; };
  for (size_t i = n; i-- > 0;) {
    for (size_t j = m; j-- > 0;) {
      at(i, j) =
          a[a0 + i] == b[b0 + j] ? at(i + 1, j + 1) + 1 : std::max(at(i + 1, j), at(i, j + 1));
    }
  }
  // walk forward: deletions before insertions where both are possible.
  size_t i = 0, j = 0;
  while (i < n || j < m) {
    if (i < n && j < m && a[a0 + i] == b[b0 + j]) {
      ops->push_back({' ', &a[a0 + i]});
      ++i;
      ++j;
    } else if (i < n && (j == m || at(i + 1, j) >= at(i, j + 1))) {
      ops->push_back({'-', &a[a0 + i]});
      ++i;
    } else {
      ops->push_back({'+', &b[b0 + j]});
      ++j;
    }
  }
}

std::string Range(size_t start, size_t count) {
  // unified diff convention: an empty range names the line before it.
  const size_t first = count == 0 ? start - 1 : start;
  return std::to_string(first) + "," + std::to_string(count);
}

}  // namespace

std::string UnifiedDiff(const std::string& a_text, const std::string& b_text,
                        const std::string& a_label, const std::string& b_label, int context) {
  if (a_text == b_text) return "";
  const std::vector<std::string> a = text::SplitLines(a_text);
  const std::vector<std::string> b = text::SplitLines(b_text);

  // common prefix and suffix, then the lcs of the middle.
  size_t prefix = 0;
  while (prefix < a.size() && prefix < b.size() && a[prefix] == b[prefix]) ++prefix;
  size_t suffix = 0;
  while (suffix < a.size() - prefix && suffix < b.size() - prefix &&
         a[a.size() - 1 - suffix] == b[b.size() - 1 - suffix]) {
    ++suffix;
  }
  std::vector<Op> ops;
  for (size_t i = 0; i < prefix; ++i) ops.push_back({' ', &a[i]});
  DiffMiddle(a, prefix, a.size() - suffix, b, prefix, b.size() - suffix, &ops);
  for (size_t i = a.size() - suffix; i < a.size(); ++i) ops.push_back({' ', &a[i]});

  // hunks: changes with `context` kept lines around them, merged when close.
  const size_t ctx = static_cast<size_t>(std::max(context, 0));
  std::string out = "--- " + a_label + "\n+++ " + b_label + "\n";
  size_t k = 0;
  size_t a_line = 1, b_line = 1;  // line numbers at ops[k]
  bool any_change = false;
  while (k < ops.size()) {
    if (ops[k].kind == ' ') {
      ++k;
      ++a_line;
      ++b_line;
      continue;
    }
    any_change = true;
    // start `ctx` kept lines back.
    size_t start = k;
    size_t back = 0;
    while (start > 0 && back < ctx && ops[start - 1].kind == ' ') {
      --start;
      ++back;
    }
    const size_t hunk_a = a_line - back, hunk_b = b_line - back;
    // extend until a run of more than 2*ctx kept lines (or the end).
    size_t end = k;
    while (end < ops.size()) {
      if (ops[end].kind != ' ') {
        ++end;
        continue;
      }
      size_t run = end;
      while (run < ops.size() && ops[run].kind == ' ') ++run;
      if (run == ops.size() || run - end > 2 * ctx) {
        end = std::min(run, end + ctx);
        break;
      }
      end = run;
    }
    size_t a_count = 0, b_count = 0;
    std::string body;
    for (size_t i = start; i < end; ++i) {
      if (ops[i].kind != '+') ++a_count;
      if (ops[i].kind != '-') ++b_count;
      body += ops[i].kind;
      body += *ops[i].line;
      body += '\n';
    }
    out += "@@ -" + Range(hunk_a, a_count) + " +" + Range(hunk_b, b_count) + " @@\n" + body;
    // advance line counters over the ops from k to end.
    for (size_t i = k; i < end; ++i) {
      if (ops[i].kind != '+') ++a_line;
      if (ops[i].kind != '-') ++b_line;
    }
    k = end;
  }
  // texts differing only in a final newline still show one change.
  if (!any_change) out += "@@ trailing newline differs @@\n";
  return out;
}

}  // namespace lemca
