// Helpers the report pages share: HTML escaping, number text, the plot scripts' folder, the
// last generation of a run, the page style.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "engine/core/data_dirs.h"
#include "jobs/scheduler/command_runner.h"
#include "jobs/scheduler/file_system.h"
#include "jobs/tree.h"

namespace lemca::jobs::report_util {

inline std::string Escape(const std::string& s) {
  std::string out;
  for (char ch : s) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += ch;
    }
  }
  return out;
}

inline std::string Num(double v, const char* format = "%.4g") {
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, v);
  return buf;
}

inline fs::path ScriptsDir() { return DataDir("LEMCA_SCRIPTS_DIR", "scripts"); }

// Runs `script DATA FOLDER` (python3) with FOLDER a fresh hidden folder in `out`, then
// renames every file it drew into `out`: a reader (or a killed lemca) never leaves a PNG
// half-written there. The folders of killed runs are removed first.
Captured DrawPlots(const fs::path& script, const fs::path& data, const fs::path& out);

inline int LastGeneration(const FileSystem& fs, const RunTree& tree) {
  int last = -1;
  while (fs.IsFile(tree.plan(last + 1))) ++last;
  return last;
}

// the report templates' folder (jobs/report/templates/; LEMCA_TEMPLATES_DIR overrides).
inline fs::path TemplatesDir() { return DataDir("LEMCA_TEMPLATES_DIR", "jobs/report/templates"); }

// the text of templates/<name>; a missing file is a lemca::Error naming it.
std::string ReadTemplate(const std::string& name);

// templates/<name> filled with `vars` (engine/llm/prompt_template.h: every {{name}} needs a
// value; values are inserted verbatim) and {{style}}, {{page_head}}, {{page_tail}}.
std::string RenderPage(const std::string& name, std::map<std::string, std::string> vars);

// The page's self-check, for the browser test: errors (a script error, a console.error, a
// resource that failed to load) are collected from the start (kPageHead), and after the load
// event (kPageTail) a hidden line id="lemca-check" (in the DOM, not shown) says how many
// images there are, which did not load, and the errors.
inline constexpr const char* kPageHead =
    "<script>window.lemcaErrors=[];addEventListener('error',function(e){lemcaErrors.push("
    "e.message||('failed to load '+(e.target&&(e.target.src||e.target.href))))},true);"
    "(function(){var f=console.error;console.error=function(){lemcaErrors.push("
    "Array.prototype.join.call(arguments,' '));f.apply(console,arguments)}})();</script>";
inline constexpr const char* kPageTail =
    "<script>addEventListener('load',function(){var bad=[];for(var i of document.images){"
    "if(!i.complete||i.naturalWidth===0)bad.push(i.getAttribute('src'))}"
    "var p=document.createElement('p');p.id='lemca-check';p.hidden=true;"
    "p.textContent='page check: '+document.images.length+' images, missing: ['+bad.join(', ')+"
    "'], errors: ['+lemcaErrors.join(' | ')+']';document.body.appendChild(p)})</script>\n";

}  // namespace lemca::jobs::report_util
