// Template filling, the prompts/ folder, and the designer conversations built from it.
#include "engine/llm/prompt_template.h"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "engine/core/atomic_file.h"
#include "engine/llm/designer_prompts.h"

namespace lemca::llm {
namespace {

namespace fs = std::filesystem;

PromptSet RepoPrompts() { return LoadPromptDir(fs::path(LEMCA_SOURCE_DIR) / "prompts"); }

TEST_CASE("fill replaces placeholders verbatim", "[llm][prompt]") {
  CHECK(Fill("a {{x}} b {{ y }} {{x}}", {{"x", "1"}, {"y", "{{x}}"}}, "t.md") == "a 1 b {{x}} 1");
  // not placeholders: left alone.
  CHECK(Fill("{{ 1 }} {{}} {x} {{a b}} {{", {}, "t.md") == "{{ 1 }} {{}} {x} {{a b}} {{");
  // values for no placeholder are ignored.
  CHECK(Fill("plain", {{"unused", "v"}}, "t.md") == "plain");
  CHECK(Placeholders("{{a}} {{ b }} {{a}} {{ 2 }}") == std::set<std::string>{"a", "b"});
}

TEST_CASE("a missing value names the template, line and variable", "[llm][prompt]") {
  CHECK_THROWS_WITH(Fill("# title\n\n{{parent_yaml}}\n", {}, "user.md"),
                    "prompt template 'user.md' line 3: no value for {{parent_yaml}}");
}

TEST_CASE("the prompts folder loads with a stable content hash", "[llm][prompt]") {
  const PromptSet a = RepoPrompts();
  for (const std::string& kind : RequiredPromptKinds()) CHECK(a.templates.count(kind) == 1);
  CHECK(a.templates.count("README") == 0);
  CHECK(a.hash.size() == 16);
  CHECK(RepoPrompts().hash == a.hash);

  // a copy with one character changed hashes differently; a missing kind is named.
  const fs::path dir = fs::temp_directory_path() / ("lemca_prompts_" + a.hash);
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const auto& [name, content] : a.templates) WriteFileAtomic(dir / (name + ".md"), content);
  CHECK(LoadPromptDir(dir).hash == a.hash);
  WriteFileAtomic(dir / "explore.md", a.templates.at("explore") + " ");
  CHECK(LoadPromptDir(dir).hash != a.hash);
  fs::remove(dir / "validation.md");
  CHECK_THROWS_WITH(LoadPromptDir(dir), "prompt folder " + dir.string() + " lacks validation.md");
  fs::remove_all(dir);
  CHECK_THROWS_WITH(LoadPromptDir(dir), Catch::EndsWith("does not exist or is not a folder"));
}

TaskBrief Brief() {
  return {"point-to-disk", "TASK-CARD-TEXT", "CostlyGPS", "COST-MODEL-TEXT",
          "J >= 300 steps inside the disk"};
}

TEST_CASE("proposal messages carry every input", "[llm][prompt]") {
  const PromptSet prompts = RepoPrompts();
  ProposalInputs in;
  in.task = Brief();
  in.parent = {"gen_001/d02", "parent-name", "task: point-to-disk\nname: parent-name\n",
               FormatMetrics({{"J_mean", 312.5}, {"R_per_step", 0.0804}})};
  in.inspirations = {{"gen_000/s0", "insp-a", "name: insp-a\n", "- J_mean: 100\n"},
                     {"gen_000/s1", "insp-b", "name: insp-b\n", ""}};
  in.design_log = "LOG-TEXT";

  const std::vector<ChatMessage> improve = BuildProposalMessages(prompts, in);
  REQUIRE(improve.size() == 2);
  CHECK(improve[0].role == "system");
  for (const char* s : {"TASK-CARD-TEXT", "COST-MODEL-TEXT", "CostlyGPS", "point-to-disk",
                        "J >= 300 steps inside the disk", "<<<<<<< SEARCH", "NAME:"}) {
    CHECK_THAT(improve[0].content, Catch::Contains(s));
  }
  CHECK(improve[0].content.find("{{") == std::string::npos);
  CHECK(improve[1].role == "user");
  for (const char* s : {"LOG-TEXT", "parent-name", "- J_mean: 312.5", "- R_per_step: 0.0804",
                        "insp-a", "insp-b", "(not evaluated)", "name: insp-b"}) {
    CHECK_THAT(improve[1].content, Catch::Contains(s));
  }
  CHECK(improve[1].content.find("{{") == std::string::npos);

  // the explore objective replaces the improve one.
  in.explore = true;
  const std::vector<ChatMessage> explore = BuildProposalMessages(prompts, in);
  const std::string improve_text = Fill(prompts.Get("improve"), {{"target", in.task.target}}, "");
  const std::string explore_text = Fill(prompts.Get("explore"), {{"target", in.task.target}}, "");
  CHECK(improve[0].content.find(improve_text.substr(0, 40)) != std::string::npos);
  CHECK(explore[0].content.find(explore_text.substr(0, 40)) != std::string::npos);
  CHECK(explore[0].content.find(improve_text.substr(0, 40)) == std::string::npos);
}

TEST_CASE("retry and compaction messages", "[llm][prompt]") {
  const PromptSet prompts = RepoPrompts();
  std::vector<ChatMessage> messages = {{"system", "s"}, {"user", "u"}};
  AppendRetry(prompts, "bad reply", "design.yaml:7:5: unknown mode 'insde'", &messages);
  REQUIRE(messages.size() == 4);
  CHECK(messages[2].role == "assistant");
  CHECK(messages[2].content == "bad reply");
  CHECK_THAT(messages[3].content, Catch::Contains("design.yaml:7:5: unknown mode 'insde'"));

  CompactInputs in;
  in.task = Brief();
  in.generation = 4;
  in.design_log = "OLD-LOG";
  in.new_designs = {{"gen_004/d00", "child-a", "name: child-a\n", "- J_mean: 290\n"}};
  const std::vector<ChatMessage> compact = BuildCompactMessages(prompts, in);
  REQUIRE(compact.size() == 2);
  CHECK_THAT(compact[0].content, Catch::Contains("TASK-CARD-TEXT"));
  CHECK(compact[0].content.find("{{") == std::string::npos);
  for (const char* s : {"OLD-LOG", "generation 4", "child-a", "gen_004/d00", "- J_mean: 290",
                        "```yaml\nname: child-a\n```"}) {
    CHECK_THAT(compact[1].content, Catch::Contains(s));
  }
}

TEST_CASE("every template variable is documented in prompts/README.md", "[llm][prompt]") {
  const PromptSet prompts = RepoPrompts();
  const std::string readme = ReadFile(fs::path(LEMCA_SOURCE_DIR) / "prompts" / "README.md");
  for (const auto& [name, content] : prompts.templates) {
    CHECK_THAT(readme, Catch::Contains("`" + name + ".md`"));
    for (const std::string& var : Placeholders(content)) {
      INFO(name << ".md uses {{" << var << "}}");
      CHECK_THAT(readme, Catch::Contains("`{{" + var + "}}`"));
    }
  }
}

}  // namespace
}  // namespace lemca::llm
