// The report pages' templates (report_util.h).
#include "jobs/report/report_util.h"

#include <unistd.h>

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
  return llm::Fill(ReadTemplate(name), vars, name);
}

Captured DrawPlots(const fs::path& script, const fs::path& data, const fs::path& out) {
  static const std::string kPrefix = ".plots.";
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out, ec)) {
    if (e.path().filename().string().rfind(kPrefix, 0) == 0) fs::remove_all(e.path(), ec);
  }
  const fs::path drawing = out / (kPrefix + std::to_string(::getpid()));
  fs::create_directories(drawing);
  const Captured plot =
      RunAndCapture({"/usr/bin/python3", script.string(), data.string(), drawing.string()});
  for (const auto& e : fs::directory_iterator(drawing)) {
    fs::rename(e.path(), out / e.path().filename());
  }
  fs::remove_all(drawing);
  return plot;
}

}  // namespace lemca::jobs::report_util
