// The markdown the pipeline writes (the design log, the feedback table) as HTML for the
// report: headings, paragraphs, "- " lists, pipe tables and fenced code blocks, with `code`
// and **bold** inside a line. Everything is escaped first, so no text becomes markup.
#pragma once

#include <string>

namespace lemca::jobs {

std::string MarkdownHtml(const std::string& markdown);

}  // namespace lemca::jobs
