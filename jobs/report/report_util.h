// Helpers the report pages share: HTML escaping, number text, the plot scripts' folder, the
// last generation of a run, the page style.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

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

inline fs::path ScriptsDir() {
  if (const char* env = std::getenv("LEMCA_SCRIPTS_DIR"); env && *env) return env;
  return LEMCA_SCRIPTS_DIR;
}

inline int LastGeneration(const FileSystem& fs, const RunTree& tree) {
  int last = -1;
  while (fs.IsFile(tree.plan(last + 1))) ++last;
  return last;
}

inline constexpr const char* kStyle =
    R"(body{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}
table{border-collapse:collapse;font-size:13px}td,th{border:1px solid #ccc;padding:3px 7px}
th{background:#eee}pre{background:#f6f6f6;padding:8px;overflow-x:auto;font-size:12px}
span.a{color:#0a0}span.d{color:#c00}span.h{color:#666}img{max-width:100%}
.ok{color:#060}.bad{color:#a00}details{margin:.6em 0})";

// The page's self-check, for people and for the browser test: errors (a script error, a
// console.error, a resource that failed to load) are collected from the start (kPageHead),
// and after the load event (kPageTail) a line id="lemca-check" says how many images there are,
// which did not load, and the errors.
inline constexpr const char* kPageHead =
    "<script>window.lemcaErrors=[];addEventListener('error',function(e){lemcaErrors.push("
    "e.message||('failed to load '+(e.target&&(e.target.src||e.target.href))))},true);"
    "(function(){var f=console.error;console.error=function(){lemcaErrors.push("
    "Array.prototype.join.call(arguments,' '));f.apply(console,arguments)}})();</script>";
inline constexpr const char* kPageTail =
    "<script>addEventListener('load',function(){var bad=[];for(var i of document.images){"
    "if(!i.complete||i.naturalWidth===0)bad.push(i.getAttribute('src'))}"
    "var p=document.createElement('p');p.id='lemca-check';p.className='h';"
    "p.textContent='page check: '+document.images.length+' images, missing: ['+bad.join(', ')+"
    "'], errors: ['+lemcaErrors.join(' | ')+']';document.body.appendChild(p)})</script>\n";

}  // namespace lemca::jobs::report_util
