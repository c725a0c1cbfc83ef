// The report pages' templates (report_util.h).
#include "jobs/report/report_util.h"

#include "engine/core/atomic_file.h"
#include "engine/core/check.h"
#include "engine/llm/prompt_template.h"

namespace lemca::jobs::report_util {

std::string ReadTemplate(const std::string& name) {
  const fs::path file = TemplatesDir() / name;
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw Error(file.string() + ": no such report template");
  return ReadFile(file);
}

std::string RenderPage(const std::string& name, std::map<std::string, std::string> vars) {
  vars["style"] = ReadTemplate("style.css");
  vars["page_head"] = kPageHead;
  vars["page_tail"] = kPageTail;
  return Fill(ReadTemplate(name), vars, name);
}

}  // namespace lemca::jobs::report_util
