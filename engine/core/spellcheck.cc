#include "engine/core/spellcheck.h"

#include <algorithm>
#include <cctype>

#include "engine/core/text.h"

namespace lemca {

namespace {

using text::Join;
using text::Lower;

}  // namespace

int EditDistance(std::string_view a, std::string_view b) {
  // three rolling rows of the dynamic programme: two back (for transpositions), previous, current.
  const size_t n = b.size();
  std::vector<int> before(n + 1), prev(n + 1), cur(n + 1);
  for (size_t j = 0; j <= n; ++j) prev[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = static_cast<int>(i);
    for (size_t j = 1; j <= n; ++j) {
      const int substitute = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, substitute});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        cur[j] = std::min(cur[j], before[j - 2] + 1);
      }
    }
    std::swap(before, prev);
    std::swap(prev, cur);
  }
  return prev[n];
}

std::string DidYouMean(std::string_view word, const std::vector<std::string>& known) {
  const int limit = word.size() <= 1 ? 0 : word.size() <= 3 ? 1 : word.size() <= 6 ? 2 : 3;
  const std::string lower = Lower(word);
  const std::string* best = nullptr;
  int best_distance = limit + 1;
  for (const std::string& name : known) {
    // the distance is at least the difference in length: skip hopeless names cheaply.
    const size_t gap =
        name.size() > word.size() ? name.size() - word.size() : word.size() - name.size();
    if (gap > static_cast<size_t>(limit)) continue;
    const int distance = EditDistance(lower, Lower(name));
    if (distance < best_distance) {
      best_distance = distance;
      best = &name;
    }
  }
  if (best == nullptr) return "";
  return " (did you mean '" + *best + "'?)";
}

std::string UnknownName(std::string_view what, std::string_view word,
                        const std::vector<std::string>& known) {
  constexpr size_t kMaxListed = 40;
  constexpr size_t kMaxWord = 64;  // a hostile 100 kB name is cut in the message
  std::string shown(word.substr(0, kMaxWord));
  if (word.size() > kMaxWord) shown += "...";
  std::string out = "unknown " + std::string(what) + " '" + shown + "'";
  out += DidYouMean(word, known);
  if (known.empty()) return out + "; none are defined";
  std::vector<std::string> listed(known.begin(),
                                  known.begin() + std::min(known.size(), kMaxListed));
  out += "; known: " + Join(listed);
  if (known.size() > kMaxListed) out += ", ...";
  return out;
}

}  // namespace lemca
