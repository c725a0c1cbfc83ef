// Prompt templates: markdown files under prompts/ with {{name}} placeholders, one file per
// message kind. Values are inserted verbatim (never expanded again), so design YAML and
// logs with braces are safe to pass.
#pragma once

#include <filesystem>
#include <map>
#include <set>
#include <string>

namespace lemca::llm {

// Replaces every {{name}} (name: letters, digits, '_'; blanks inside the braces allowed) by
// vars.at(name). A placeholder without a value throws lemca::Error:
//   prompt template 'user.md' line 3: no value for {{parent_yaml}}
// Values given for no placeholder are ignored. Text that is not a well-formed placeholder
// ("{{", "{{ 1 }}") stays as it is.
std::string Fill(const std::string& tmpl, const std::map<std::string, std::string>& vars,
                 const std::string& template_name);

// The placeholder names a template uses.
std::set<std::string> Placeholders(const std::string& tmpl);

// The designer's templates, keyed by file stem ("system", "improve", ...).
struct PromptSet {
  std::filesystem::path dir;
  std::map<std::string, std::string> templates;  // stem -> text
  std::string hash;  // 16 hex digits over every file name and content, for fingerprints

  // The template called `stem`; throws lemca::Error naming the folder when absent.
  const std::string& Get(const std::string& stem) const;
  // Fill(Get(stem), vars, "<stem>.md").
  std::string Render(const std::string& stem, const std::map<std::string, std::string>& vars) const;
};

// The message kinds a prompt folder must provide (file <kind>.md each).
const std::set<std::string>& RequiredPromptKinds();

// Loads every *.md of `dir` except README.md. Throws lemca::Error naming the folder or file
// when it cannot be read, a required kind is missing, or a file is not UTF-8 text.
PromptSet LoadPromptDir(const std::filesystem::path& dir);

// The prompts/ folder of the checkout or install this binary runs from (engine/core/
// data_dirs.h; LEMCA_PROMPTS_DIR overrides).
std::filesystem::path DefaultPromptDir();

}  // namespace lemca::llm
