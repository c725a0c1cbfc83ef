#include "engine/llm/prompt_template.h"

#include <algorithm>
#include <cstdlib>
#include <functional>

#include "engine/core/atomic_file.h"
#include "engine/core/check.h"
#include "engine/core/data_dirs.h"
#include "engine/core/hash.h"
#include "engine/core/text.h"

namespace lemca::llm {
namespace {

bool IsNameChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

// a placeholder found at `open` ("{{"): its name and the index just past "}}".
struct Placeholder {
  std::string name;
  size_t end = 0;
};

// parses "{{ name }}" at `open`; false when the text there is not a placeholder.
bool ParsePlaceholder(const std::string& t, size_t open, Placeholder* out) {
  size_t i = open + 2;
  while (i < t.size() && t[i] == ' ') ++i;
  const size_t name_begin = i;
  while (i < t.size() && IsNameChar(t[i])) ++i;
  if (i == name_begin) return false;
  // a name starts with a letter or '_'.
  if (t[name_begin] >= '0' && t[name_begin] <= '9') return false;
  const size_t name_end = i;
  while (i < t.size() && t[i] == ' ') ++i;
  if (t.compare(i, 2, "}}") != 0) return false;
  out->name = t.substr(name_begin, name_end - name_begin);
  out->end = i + 2;
  return true;
}

// calls `visit(name, offset)` for each placeholder and `text(chunk)` for the text between.
void Scan(const std::string& t, const std::function<void(const std::string&)>& text,
          const std::function<void(const std::string&, size_t)>& visit) {
  size_t pos = 0;
  while (pos < t.size()) {
    const size_t open = t.find("{{", pos);
    if (open == std::string::npos) {
      text(t.substr(pos));
      return;
    }
    Placeholder p;
    if (!ParsePlaceholder(t, open, &p)) {
      text(t.substr(pos, open + 1 - pos));
      pos = open + 1;
      continue;
    }
    text(t.substr(pos, open - pos));
    visit(p.name, open);
    pos = p.end;
  }
}

}  // namespace

std::string Fill(const std::string& tmpl, const std::map<std::string, std::string>& vars,
                 const std::string& template_name) {
  std::string out;
  out.reserve(tmpl.size());
  Scan(
      tmpl, [&](const std::string& chunk) { out += chunk; },
      [&](const std::string& name, size_t offset) {
        auto it = vars.find(name);
        if (it == vars.end()) {
          const long line = 1 + std::count(tmpl.begin(), tmpl.begin() + offset, '\n');
          throw Error("prompt template '" + template_name + "' line " + std::to_string(line) +
                      ": no value for {{" + name + "}}");
        }
        out += it->second;
      });
  return out;
}

std::set<std::string> Placeholders(const std::string& tmpl) {
  std::set<std::string> names;
  Scan(
      tmpl, [](const std::string&) {},
      [&](const std::string& name, size_t) { names.insert(name); });
  return names;
}

const std::string& PromptSet::Get(const std::string& stem) const {
  auto it = templates.find(stem);
  if (it == templates.end()) {
    throw Error("prompt folder " + dir.string() + " has no template " + stem + ".md");
  }
  return it->second;
}

std::string PromptSet::Render(const std::string& stem,
                              const std::map<std::string, std::string>& vars) const {
  return Fill(Get(stem), vars, stem + ".md");
}

const std::set<std::string>& RequiredPromptKinds() {
  static const std::set<std::string> kinds = {"system",         "improve",     "explore",
                                              "user",           "inspiration", "validation",
                                              "compact_system", "compact_user"};
  return kinds;
}

PromptSet LoadPromptDir(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw Error("prompt folder " + dir.string() + " does not exist or is not a folder");
  }
  PromptSet set;
  set.dir = dir;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    const fs::path& p = entry.path();
    if (p.extension() != ".md" || p.filename() == "README.md" || !entry.is_regular_file()) continue;
    std::string content = ReadFile(p);
    size_t bad = 0;
    if (!text::IsUtf8(content, &bad)) {
      throw Error(p.string() + ": not UTF-8 text (bad byte at offset " + std::to_string(bad) + ")");
    }
    set.templates[p.stem().string()] = text::NormalizeNewlines(content);
  }
  for (const std::string& kind : RequiredPromptKinds()) {
    if (!set.templates.count(kind)) {
      throw Error("prompt folder " + dir.string() + " lacks " + kind + ".md");
    }
  }
  // the hash covers names and contents in sorted order (std::map iteration).
  uint64_t h = Hash64("lemca-prompts-v1");
  for (const auto& [name, content] : set.templates) {
    h = Hash64(name, h);
    h = Hash64(std::string_view("\0", 1), h);
    h = Hash64(content, h);
    h = Hash64(std::string_view("\0", 1), h);
  }
  set.hash = Hex64(h);
  return set;
}

std::filesystem::path DefaultPromptDir() { return DataDir("LEMCA_PROMPTS_DIR", "prompts"); }

}  // namespace lemca::llm
