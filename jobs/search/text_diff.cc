#include "jobs/search/text_diff.h"

#include <algorithm>
#include <vector>

namespace lemca::jobs {
namespace {

std::vector<std::string> Lines(std::string_view text) {
  std::vector<std::string> lines;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    lines.emplace_back(text.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

struct Edit {
  char kind;  // ' ', '-', '+'
  int a;      // line index in before (for ' ' and '-')
  int b;      // line index in after (for ' ' and '+')
};

// longest common subsequence table; design files are tens of lines.
std::vector<Edit> Script(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  const int n = static_cast<int>(a.size()), m = static_cast<int>(b.size());
  std::vector<std::vector<int>> lcs(n + 1, std::vector<int>(m + 1, 0));
  for (int i = n - 1; i >= 0; --i) {
    for (int j = m - 1; j >= 0; --j) {
      lcs[i][j] = a[i] == b[j] ? lcs[i + 1][j + 1] + 1 : std::max(lcs[i + 1][j], lcs[i][j + 1]);
    }
  }
  std::vector<Edit> edits;
  int i = 0, j = 0;
  while (i < n || j < m) {
    if (i < n && j < m && a[i] == b[j]) {
      edits.push_back({' ', i++, j++});
    } else if (i < n && (j == m || lcs[i + 1][j] >= lcs[i][j + 1])) {
      edits.push_back({'-', i++, j});
    } else {
      edits.push_back({'+', i, j++});
    }
  }
  return edits;
}

}  // namespace

std::string UnifiedDiff(std::string_view before, std::string_view after,
                        const std::string& before_name, const std::string& after_name) {
  const auto a = Lines(before), b = Lines(after);
  const auto edits = Script(a, b);
  const int kContext = 3;
  const int n = static_cast<int>(edits.size());
  std::string out;
  int k = 0;
  while (k < n) {
    // the next hunk: changes within 2 * context of each other, with context around.
    while (k < n && edits[k].kind == ' ') ++k;
    if (k == n) break;
    const int start = std::max(0, k - kContext);
    int end = k;
    int last_change = k;
    while (end < n) {
      if (edits[end].kind != ' ') last_change = end;
      if (end - last_change > 2 * kContext) break;
      ++end;
    }
    end = std::min(n, last_change + kContext + 1);
    int a_start = -1, b_start = -1, a_len = 0, b_len = 0;
    std::string body;
    for (int e = start; e < end; ++e) {
      const Edit& ed = edits[e];
      if (a_start < 0) a_start = ed.a, b_start = ed.b;
      if (ed.kind != '+') ++a_len;
      if (ed.kind != '-') ++b_len;
      const std::string& line = ed.kind == '+' ? b[ed.b] : a[ed.a];
      body += std::string(1, ed.kind) + line + "\n";
    }
    if (out.empty()) out = "--- " + before_name + "\n+++ " + after_name + "\n";
    out += "@@ -" + std::to_string(a_len ? a_start + 1 : a_start) + "," + std::to_string(a_len) +
           " +" + std::to_string(b_len ? b_start + 1 : b_start) + "," + std::to_string(b_len) +
           " @@\n" + body;
    k = end;
  }
  return out;
}

}  // namespace lemca::jobs
