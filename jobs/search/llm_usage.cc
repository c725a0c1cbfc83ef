#include "jobs/search/llm_usage.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <system_error>
#include <vector>

#include "engine/core/atomic_file.h"
#include "engine/core/check.h"
#include "engine/core/text.h"

namespace lemca::jobs {
namespace {

using json = nlohmann::json;

// the largest count a usage.json may hold (far beyond any real run; 1e308 is not one).
constexpr long long kMaxSavedCount = 1'000'000'000'000LL;

void AddTo(llm::UsageTotals* sum, const llm::UsageTotals& u) {
  sum->calls += u.calls;
  sum->prompt_tokens += u.prompt_tokens;
  sum->completion_tokens += u.completion_tokens;
  sum->total_tokens += u.total_tokens;
  sum->usd += u.usd;
}

// sub-folders of `dir` in name order (none when it does not exist).
std::vector<fs::path> SubDirs(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.is_directory(ec)) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// the usage.json files of one generation: each design's proposal/, then summary/.
std::vector<fs::path> UsageFiles(const RunTree& tree, int g) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const fs::path& d : SubDirs(tree.designs(g))) {
    const fs::path f = d / "proposal" / "usage.json";
    if (fs::is_regular_file(f, ec)) files.push_back(f);
  }
  const fs::path summary = tree.gen(g) / "summary" / "usage.json";
  if (fs::is_regular_file(summary, ec)) files.push_back(summary);
  return files;
}

// generation numbers of the run's gen_<ggg> folders, ascending.
std::vector<int> Generations(const RunTree& tree) {
  std::vector<int> gens;
  for (const fs::path& d : SubDirs(tree.run())) {
    const std::string name = d.filename().string();
    int g = -1;
    char rest = 0;
    if (name.rfind("gen_", 0) == 0 && std::sscanf(name.c_str() + 4, "%d%c", &g, &rest) == 1 &&
        g >= 0 && RunTree::GenName(g) == name) {
      gens.push_back(g);
    }
  }
  std::sort(gens.begin(), gens.end());
  return gens;
}

// publishes `text` unless the file already holds exactly it.
void WriteIfChanged(const fs::path& path, const std::string& text) {
  std::error_code ec;
  if (fs::is_regular_file(path, ec) && ReadFile(path) == text) return;
  WriteFileAtomic(path, text);
}

}  // namespace

namespace {

// the totals of one usage object (a usage.json, a ledger line); `source` names it.
llm::UsageTotals UsageOf(const json& j, const std::string& source) {
  if (!j.is_object()) throw Error(source + ": not a usage.json (not an object)");
  // a count outside [0, kMaxSavedCount] (written by older code from an endpoint's numbers)
  // is clamped with a warning instead of stopping every later run on this file.
  auto count = [&](const char* key) -> long long {
    if (!j.contains(key)) return 0;
    const json& v = j[key];
    if (v.is_number_integer() && v.get<long long>() >= 0 && v.get<long long>() <= kMaxSavedCount) {
      return v.get<long long>();
    }
    const double d = v.is_number() ? v.get<double>() : 0.0;
    const long long kept =
        std::isnan(d) ? 0 : static_cast<long long>(std::clamp(d, 0.0, double(kMaxSavedCount)));
    std::fprintf(stderr, "warning: %s: '%s' = %s is not a count in [0, %lld]; counted %lld\n",
                 source.c_str(), key, v.dump().substr(0, 40).c_str(), kMaxSavedCount, kept);
    return kept;
  };
  llm::UsageTotals u;
  u.calls = count("calls");
  u.prompt_tokens = count("prompt_tokens");
  u.completion_tokens = count("completion_tokens");
  u.total_tokens = count("total_tokens");
  if (j.contains("usd")) {
    const double usd = j["usd"].is_number() ? j["usd"].get<double>() : -1.0;
    if (std::isfinite(usd) && usd >= 0.0) {
      u.usd = usd;
    } else {
      std::fprintf(stderr, "warning: %s: 'usd' = %s is not a non-negative number; counted 0\n",
                   source.c_str(), j["usd"].dump().substr(0, 40).c_str());
    }
  }
  return u;
}

// the usage.json files of generation g summed; `files` gets how many.
llm::UsageTotals FileUsage(const RunTree& tree, int generation, int* files) {
  llm::UsageTotals sum;
  const std::vector<fs::path> found = UsageFiles(tree, generation);
  for (const fs::path& f : found) AddTo(&sum, ReadUsage(f));
  if (files) *files = static_cast<int>(found.size());
  return sum;
}

json UsageObject(const llm::UsageTotals& u) {
  json j = json::object();
  j["calls"] = u.calls;
  j["prompt_tokens"] = u.prompt_tokens;
  j["completion_tokens"] = u.completion_tokens;
  j["total_tokens"] = u.total_tokens;
  j["usd"] = u.usd;
  return j;
}

// appends `line` and a newline to `file` in one write (O_APPEND: lines of parallel
// proposals do not interleave), then fsyncs; `create` makes the file, false when it exists.
bool AppendLine(const fs::path& file, const std::string& line, bool create) {
  const int flags = O_WRONLY | O_APPEND | O_CLOEXEC | (create ? O_CREAT | O_EXCL : 0);
  const int fd = ::open(file.c_str(), flags, 0644);
  if (fd < 0) {
    if (create && errno == EEXIST) return false;
    throw Error(file.string() + ": cannot open the LLM call ledger: " + std::strerror(errno));
  }
  const std::string text = line + "\n";
  const ssize_t n = ::write(fd, text.data(), text.size());
  const int write_errno = errno;
  const bool synced = ::fsync(fd) == 0;
  ::close(fd);
  if (n != static_cast<ssize_t>(text.size()) || !synced) {
    throw Error(file.string() + ": cannot append to the LLM call ledger: " +
                std::strerror(n < 0 ? write_errno : errno));
  }
  return true;
}

}  // namespace

llm::UsageTotals ReadUsage(const fs::path& usage_json) {
  json j;
  try {
    j = json::parse(ReadFile(usage_json));
  } catch (const json::exception& e) {
    throw Error(usage_json.string() + ": not a usage.json (" + e.what() + ")");
  }
  return UsageOf(j, usage_json.string());
}

fs::path CallLedger(const RunTree& tree, int generation) {
  return tree.gen(generation) / "llm_calls.jsonl";
}

void AppendCallUsage(const RunTree& tree, int generation, const std::string& where,
                     const llm::UsageTotals& call) {
  const fs::path file = CallLedger(tree, generation);
  std::error_code ec;
  fs::create_directories(file.parent_path(), ec);
  if (!fs::exists(file, ec)) {
    // a new ledger starts with what older code's usage.json files of this generation hold.
    json earlier = UsageObject(FileUsage(tree, generation, nullptr));
    earlier["where"] = "earlier calls (usage.json files)";
    AppendLine(file, earlier.dump(), /*create=*/true);
  }
  json line = UsageObject(call);
  line["where"] = where;
  AppendLine(file, line.dump(), /*create=*/false);
}

std::string UsageJson(const llm::UsageTotals& u) { return UsageObject(u).dump(2) + "\n"; }

llm::UsageTotals GenerationUsage(const RunTree& tree, int generation, int* files) {
  const fs::path ledger = CallLedger(tree, generation);
  std::error_code ec;
  if (!fs::is_regular_file(ledger, ec)) return FileUsage(tree, generation, files);
  llm::UsageTotals sum;
  const std::vector<std::string> lines = text::SplitLines(ReadFile(ledger));
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string where = ledger.string() + ":" + std::to_string(i + 1);
    // a line cut short by a crash mid-append is the last one: it counts as nothing.
    if (i + 1 == lines.size() && !json::accept(lines[i])) {
      std::fprintf(stderr, "warning: %s: an incomplete line; counted 0\n", where.c_str());
      continue;
    }
    json j;
    try {
      j = json::parse(lines[i]);
    } catch (const json::exception& e) {
      throw Error(where + ": not a usage line (" + e.what() + ")");
    }
    AddTo(&sum, UsageOf(j, where));
  }
  if (files) *files = 1;
  return sum;
}

llm::UsageTotals RunUsage(const RunTree& tree, int* files) {
  llm::UsageTotals sum;
  int n = 0;
  for (int g : Generations(tree)) {
    int k = 0;
    AddTo(&sum, GenerationUsage(tree, g, &k));
    n += k;
  }
  if (files) *files = n;
  return sum;
}

void WriteUsageTotals(const RunTree& tree, int generation, bool always) {
  int gen_files = 0, run_files = 0;
  const llm::UsageTotals gen = GenerationUsage(tree, generation, &gen_files);
  const llm::UsageTotals run = RunUsage(tree, &run_files);
  std::error_code ec;
  if ((always || gen_files > 0) && fs::is_directory(tree.gen(generation), ec)) {
    WriteIfChanged(tree.gen(generation) / "usage.json", UsageJson(gen));
  }
  if (always || run_files > 0) WriteIfChanged(tree.run() / "usage.json", UsageJson(run));
}

std::string DescribeUsage(const llm::UsageTotals& u) {
  std::string text =
      std::to_string(u.total_tokens) + " tokens in " + std::to_string(u.calls) + " calls";
  if (u.usd > 0.0) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), ", %.4g USD", u.usd);
    text += buf;
  }
  return text;
}

}  // namespace lemca::jobs
