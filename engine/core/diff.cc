#include "engine/core/diff.h"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace lemca {
namespace {

constexpr size_t kMaxTableCells = 4'000'000;  // 16 MB of lcs table

// lines with their '\n' (the last one may lack it), so "x" and "x\n" differ.
std::vector<std::string_view> Lines(std::string_view s) {
  std::vector<std::string_view> lines;
  size_t start = 0;
  while (start < s.size()) {
    const size_t end = s.find('\n', start);
    const size_t stop = end == std::string_view::npos ? s.size() : end + 1;
    lines.push_back(s.substr(start, stop - start));
    start = stop;
  }
  return lines;
}

struct Op {
  char kind;  // ' ' kept, '-' only in a, '+' only in b
  std::string_view line;
};

// lcs edit script of a[a0, a1) -> b[b0, b1), appended to `ops`; deletions come before
// insertions where both are possible.
void DiffMiddle(const std::vector<std::string_view>& a, size_t a0, size_t a1,
                const std::vector<std::string_view>& b, size_t b0, size_t b1,
                std::vector<Op>* ops) {
  const size_t n = a1 - a0, m = b1 - b0;
  if (n == 0 || m == 0 || n * m > kMaxTableCells) {
    for (size_t i = a0; i < a1; ++i) ops->push_back({'-', a[i]});
    for (size_t j = b0; j < b1; ++j) ops->push_back({'+', b[j]});
    return;
  }
  // len[i][j] = lcs of a[a0 + i, a1) and b[b0 + j, b1), filled from the back.
  std::vector<uint32_t> len((n + 1) * (m + 1), 0);
  auto at = [&](size_t i, size_t j) -> uint32_t& { return len[i * (m + 1) + j]; };
  for (size_t i = n; i-- > 0;) {
    for (size_t j = m; j-- > 0;) {
      at(i, j) =
          a[a0 + i] == b[b0 + j] ? at(i + 1, j + 1) + 1 : std::max(at(i + 1, j), at(i, j + 1));
    }
  }
  size_t i = 0, j = 0;
  while (i < n || j < m) {
    if (i < n && j < m && a[a0 + i] == b[b0 + j]) {
      ops->push_back({' ', a[a0 + i]});
      ++i;
      ++j;
    } else if (i < n && (j == m || at(i + 1, j) >= at(i, j + 1))) {
      ops->push_back({'-', a[a0 + i]});
      ++i;
    } else {
      ops->push_back({'+', b[b0 + j]});
      ++j;
    }
  }
}

// "start,count"; an empty range names the line before it (the unified diff convention).
std::string Range(size_t start, size_t count) {
  return std::to_string(count == 0 ? start - 1 : start) + "," + std::to_string(count);
}

void AppendLine(char kind, std::string_view line, std::string* out) {
  *out += kind;
  *out += line;
  if (line.empty() || line.back() != '\n') *out += "\n\\ No newline at end of file\n";
}

}  // namespace

std::string UnifiedDiff(std::string_view a_text, std::string_view b_text, std::string_view a_label,
                        std::string_view b_label, int context) {
  if (a_text == b_text) return "";
  const std::vector<std::string_view> a = Lines(a_text), b = Lines(b_text);

  // common prefix and suffix, then the lcs of the middle.
  size_t prefix = 0;
  while (prefix < a.size() && prefix < b.size() && a[prefix] == b[prefix]) ++prefix;
  size_t suffix = 0;
  while (suffix < a.size() - prefix && suffix < b.size() - prefix &&
         a[a.size() - 1 - suffix] == b[b.size() - 1 - suffix]) {
    ++suffix;
  }
  std::vector<Op> ops;
  for (size_t i = 0; i < prefix; ++i) ops.push_back({' ', a[i]});
  DiffMiddle(a, prefix, a.size() - suffix, b, prefix, b.size() - suffix, &ops);
  for (size_t i = a.size() - suffix; i < a.size(); ++i) ops.push_back({' ', a[i]});

  // a_at[k], b_at[k]: 1-based line numbers in a and b where ops[k] stands.
  std::vector<size_t> a_at(ops.size() + 1), b_at(ops.size() + 1);
  a_at[0] = b_at[0] = 1;
  for (size_t k = 0; k < ops.size(); ++k) {
    a_at[k + 1] = a_at[k] + (ops[k].kind != '+');
    b_at[k + 1] = b_at[k] + (ops[k].kind != '-');
  }

  // hunks: runs of changes no more than 2 * ctx kept lines apart, with ctx lines around.
  const size_t ctx = static_cast<size_t>(std::max(context, 0));
  std::string out = "--- " + std::string(a_label) + "\n+++ " + std::string(b_label) + "\n";
  size_t k = 0;
  while (k < ops.size()) {
    if (ops[k].kind == ' ') {
      ++k;
      continue;
    }
    size_t last = k;  // the last change of this hunk
    for (size_t next = k + 1; next < ops.size() && next - last <= 2 * ctx + 1; ++next) {
      if (ops[next].kind != ' ') last = next;
    }
    const size_t start = k - std::min(k, ctx);
    const size_t end = std::min(ops.size(), last + 1 + ctx);
    out += "@@ -" + Range(a_at[start], a_at[end] - a_at[start]) + " +" +
           Range(b_at[start], b_at[end] - b_at[start]) + " @@\n";
    for (size_t i = start; i < end; ++i) AppendLine(ops[i].kind, ops[i].line, &out);
    k = end;
  }
  return out;
}

}  // namespace lemca
