// One namespace rule (engine/README.md): bare lemca is the vocabulary every layer is written
// in (engine/core, engine/design, engine/sim, and tasks/: the task registry and the TaskInfo
// and TaskEnv classes it registers); every other library is lemca::<library>, a task's own
// code lemca::<task>; a library may nest namespaces inside its own. Tests are in the
// namespace of what they test, their helpers may add lemca::testing.
#include <catch2/catch.hpp>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "engine/core/atomic_file.h"
#include "engine/core/text.h"

namespace lemca::jobs {
namespace {

namespace fs = std::filesystem;

struct Rule {
  std::string prefix;    // a folder of the source tree
  std::string space;     // the namespace its code is in (nested ones allowed)
  bool vocabulary_only;  // bare lemca: nothing nested but its own (no other library's)
};

// the namespace of each folder, the longest prefix wins. tests/<module> is the module's.
const std::vector<Rule>& Rules() {
  static const std::vector<Rule> rules = [] {
    std::vector<Rule> r = {
        {"engine/core", "lemca", true},
        {"engine/design", "lemca", true},
        {"engine/sim", "lemca", true},
        {"engine/nn", "lemca::nn", false},
        {"engine/io", "lemca::io", false},
        {"engine/llm", "lemca::llm", false},
        {"engine/eval", "lemca::eval", false},
        {"engine/rl", "lemca::rl", false},
        {"engine/planners", "lemca::planners", false},
        {"tasks", "lemca", true},
        {"tasks/cartpole-swingup", "lemca::cartpole", false},
        {"tasks/cup-catch", "lemca::cup", false},
        {"tasks/finger-spin", "lemca::finger", false},
        {"tasks/point-to-disk", "lemca::p2d", false},
        {"tasks/rf-dmc", "lemca::rfdmc", false},
        {"tasks/clutter-nav", "lemca::nav", false},
        {"jobs", "lemca::jobs", false},
        {"jobs/bo", "lemca::jobs::bo", false},
        {"jobs/cli", "lemca::cli", false},
    };
    const size_t sources = r.size();
    for (size_t i = 0; i < sources; ++i) r.push_back({"tests/" + r[i].prefix, r[i].space, false});
    r.push_back({"tests/bench", "lemca::bench", false});
    r.push_back({"tests/support", "lemca::llm", false});  // the llm fakes
    return r;
  }();
  return rules;
}

const Rule* RuleOf(const std::string& path) {
  const Rule* best = nullptr;
  for (const Rule& rule : Rules()) {
    const bool inside = path.rfind(rule.prefix + "/", 0) == 0;
    if (inside && (best == nullptr || rule.prefix.size() > best->prefix.size())) best = &rule;
  }
  return best;
}

bool Within(const std::string& space, const std::string& outer) {
  return space == outer || space.rfind(outer + "::", 0) == 0;
}

// the namespaces a file opens, each as its full name ("lemca::nav"); an unnamed one adds
// nothing to its parent's name. braces are counted outside comments, strings and characters.
std::vector<std::string> NamespacesOf(const std::string& text) {
  std::vector<std::string> opened;
  std::vector<std::pair<std::string, int>> stack;  // full name, brace depth outside it
  int depth = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (text.compare(i, 2, "//") == 0) {
      i = text.find('\n', i);
      if (i == std::string::npos) break;
    } else if (text.compare(i, 2, "/*") == 0) {
      i = text.find("*/", i + 2) + 1;
    } else if (text.compare(i, 3, "R\"(") == 0) {
      i = text.find(")\"", i + 3) + 1;
    } else if (c == '"' || c == '\'') {
      for (++i; i < text.size() && text[i] != c; ++i) i += text[i] == '\\';
    } else if (c == '{') {
      ++depth;
    } else if (c == '}') {
      --depth;
      if (!stack.empty() && stack.back().second == depth) stack.pop_back();
    } else if ((i == 0 || text[i - 1] == '\n') && text.compare(i, 10, "namespace ") == 0) {
      const size_t brace = text.find_first_of("{;=", i);
      if (brace == std::string::npos || text[brace] != '{') continue;  // an alias
      const std::string name = text::Trim(text.substr(i + 10, brace - i - 10));
      const std::string parent = stack.empty() ? "" : stack.back().first;
      const std::string full = name.empty() ? parent : parent.empty() ? name : parent + "::" + name;
      if (!name.empty()) opened.push_back(full);
      stack.push_back({full, depth});
      ++depth;
      i = brace;
    }
  }
  return opened;
}

// why a file's namespace breaks the rule; empty when it keeps it.
std::string Violation(const std::string& path, const std::string& space) {
  const bool test = path.rfind("tests/", 0) == 0;
  if (test && Within(space, "lemca::testing")) return "";
  const Rule* rule = RuleOf(path);
  if (rule == nullptr) return "no namespace rule for this folder";
  // a task's folder also holds the classes the registry registers, in lemca.
  const bool task = rule->space != "lemca" &&
                    (path.rfind("tasks/", 0) == 0 || path.rfind("tests/tasks/", 0) == 0);
  if (task && space == "lemca") return "";
  if (!Within(space, rule->space)) return "is " + space + ", not " + rule->space;
  if (rule->vocabulary_only) {
    for (const Rule& other : Rules()) {
      if (other.space != rule->space && Within(space, other.space)) {
        return "is " + space + ", the namespace of " + other.prefix;
      }
    }
  }
  return "";
}

TEST_CASE("every source keeps the namespace rule", "[layering]") {
  const fs::path root = LEMCA_SOURCE_DIR;
  int files = 0;
  for (const char* top : {"engine", "tasks", "jobs", "tests"}) {
    for (const auto& entry : fs::recursive_directory_iterator(root / top)) {
      const std::string ext = entry.path().extension().string();
      if (ext != ".h" && ext != ".cc") continue;
      ++files;
      const std::string file = entry.path().lexically_relative(root).generic_string();
      for (const std::string& space : NamespacesOf(ReadFile(entry.path()))) {
        if (!Within(space, "lemca")) continue;  // another project's (mu:: of muparser)
        INFO(file << ": namespace " << space);
        CHECK(Violation(file, space) == "");
      }
    }
  }
  CHECK(files >= 400);
}

TEST_CASE("the namespace check finds a file in another library's namespace", "[layering]") {
  CHECK(Violation("engine/rl/trainer.cc", "lemca::rl") == "");
  CHECK(Violation("engine/rl/msc_checkpoint.h", "lemca::rl::ckpt") == "");
  CHECK(Violation("engine/core/text.h", "lemca::text") == "");
  CHECK(Violation("engine/llm/reply.h", "lemca") == "is lemca, not lemca::llm");
  CHECK(Violation("engine/rl/msc_checkpoint.h", "lemca") == "is lemca, not lemca::rl");
  CHECK(Violation("engine/core/text.h", "lemca::io") == "is lemca::io, the namespace of engine/io");
  CHECK(Violation("jobs/bo/gp.h", "lemca::jobs") == "is lemca::jobs, not lemca::jobs::bo");
  CHECK(Violation("tasks/clutter-nav/clutter_nav_env.h", "lemca::nav") == "");
  CHECK(Violation("tasks/clutter-nav/clutter_nav_info.h", "lemca") == "");
  CHECK(Violation("tasks/clutter-nav/clutter_nav_env.h", "lemca::p2d") ==
        "is lemca::p2d, not lemca::nav");
  CHECK(Violation("tests/jobs/tree_test.cc", "lemca::jobs") == "");
  CHECK(Violation("tests/small_fs.h", "lemca::testing") == "");
  CHECK(Violation("scripts/x.cc", "lemca") == "no namespace rule for this folder");
  CHECK(NamespacesOf("namespace lemca {\nclass TaskInfo;\n}\nnamespace lemca::rl {\n"
                     "namespace {\nvoid F() { const char* s = \"}\"; }  // }\n}  // namespace\n"
                     "namespace ckpt {\n}\n}  // namespace lemca::rl\nnamespace fs = std;\n"
                     "namespace mu {\n}\n") ==
        std::vector<std::string>{"lemca", "lemca::rl", "lemca::rl::ckpt", "mu"});
}

}  // namespace
}  // namespace lemca::jobs
