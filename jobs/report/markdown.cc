// A small markdown renderer for the report (markdown.h).
#include "jobs/report/markdown.h"

#include <regex>
#include <sstream>
#include <vector>

#include "jobs/report/report_util.h"

namespace lemca::jobs {
namespace {

using report_util::Escape;

// `code` and **bold** of one escaped line.
std::string Inline(const std::string& line) {
  static const std::regex code("`([^`]+)`");
  static const std::regex bold("\\*\\*([^*]+)\\*\\*");
  std::string out = std::regex_replace(Escape(line), code, "<code>$1</code>");
  return std::regex_replace(out, bold, "<b>$1</b>");
}

// the cells of a pipe-table row, trimmed ("| a | b |" -> {a, b}).
std::vector<std::string> Cells(const std::string& line) {
  std::string s = line;
  if (!s.empty() && s.front() == '|') s.erase(0, 1);
  if (!s.empty() && s.back() == '|') s.pop_back();
  std::vector<std::string> cells;
  std::stringstream in(s);
  std::string cell;
  while (std::getline(in, cell, '|')) {
    const size_t a = cell.find_first_not_of(' ');
    const size_t b = cell.find_last_not_of(' ');
    cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
  }
  return cells;
}

bool IsTableRow(const std::string& line) { return line.size() > 1 && line.front() == '|'; }

bool IsSeparator(const std::string& line) {
  static const std::regex sep("\\|?\\s*:?-+:?\\s*(\\|\\s*:?-+:?\\s*)*\\|?\\s*");
  return std::regex_match(line, sep);
}

}  // namespace

std::string MarkdownHtml(const std::string& markdown) {
  std::vector<std::string> lines;
  std::stringstream in(markdown);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  std::string html, paragraph;
  auto flush = [&] {
    if (!paragraph.empty()) html += "<p>" + paragraph + "</p>\n";
    paragraph.clear();
  };
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    static const std::regex heading("(#{1,6}) +(.*)");
    std::smatch m;
    if (line.rfind("```", 0) == 0) {
      flush();
      std::string code;
      for (++i; i < lines.size() && lines[i].rfind("```", 0) != 0; ++i) code += lines[i] + "\n";
      html += "<pre>" + Escape(code) + "</pre>\n";
    } else if (std::regex_match(line, m, heading)) {
      flush();
      // the page's own headings are h1 and h2: the document's start at h3.
      const std::string level = std::to_string(std::min<size_t>(6, m[1].length() + 2));
      html += "<h" + level + ">" + Inline(m[2].str()) + "</h" + level + ">\n";
    } else if (IsTableRow(line) && i + 1 < lines.size() && IsSeparator(lines[i + 1])) {
      flush();
      html += "<table><tr>";
      for (const std::string& c : Cells(line)) html += "<th>" + Inline(c) + "</th>";
      html += "</tr>\n";
      for (i += 2; i < lines.size() && IsTableRow(lines[i]); ++i) {
        html += "<tr>";
        for (const std::string& c : Cells(lines[i])) html += "<td>" + Inline(c) + "</td>";
        html += "</tr>\n";
      }
      --i;
      html += "</table>\n";
    } else if (line.rfind("- ", 0) == 0) {
      flush();
      html += "<ul>\n";
      for (; i < lines.size() && lines[i].rfind("- ", 0) == 0; ++i) {
        html += "<li>" + Inline(lines[i].substr(2)) + "</li>\n";
      }
      --i;
      html += "</ul>\n";
    } else if (line.find_first_not_of(' ') == std::string::npos) {
      flush();
    } else {
      paragraph += (paragraph.empty() ? "" : "\n") + Inline(line);
    }
  }
  flush();
  return html;
}

}  // namespace lemca::jobs
