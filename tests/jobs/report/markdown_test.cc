// The report's markdown renderer: the design log's and the feedback's tables become HTML
// tables, headings and lists their elements, and no text becomes markup.
#include "jobs/report/markdown.h"

#include <catch2/catch.hpp>

namespace lemca::jobs {
namespace {

TEST_CASE("markdown tables, headings, lists and code render as HTML", "[report][markdown]") {
  const std::string md =
      "# Design log after generation 1\n"
      "\n"
      "Task point-to-disk, target J >= 300.\n"
      "Evaluated so far: 5 designs.\n"
      "\n"
      "| J at least | cheapest design | R/step |\n"
      "|---|---|---|\n"
      "| 150 | `sector3` | 0.0435 |\n"
      "| 450 | none | |\n"
      "\n"
      "- split: 0/2\n"
      "- **merge**: 1/1\n"
      "```\n"
      "a | b <c>\n"
      "```\n";
  CHECK(MarkdownHtml(md) ==
        "<h3>Design log after generation 1</h3>\n"
        "<p>Task point-to-disk, target J &gt;= 300.\nEvaluated so far: 5 designs.</p>\n"
        "<table><tr><th>J at least</th><th>cheapest design</th><th>R/step</th></tr>\n"
        "<tr><td>150</td><td><code>sector3</code></td><td>0.0435</td></tr>\n"
        "<tr><td>450</td><td>none</td><td></td></tr>\n"
        "</table>\n"
        "<ul>\n<li>split: 0/2</li>\n<li><b>merge</b>: 1/1</li>\n</ul>\n"
        "<pre>a | b &lt;c&gt;\n</pre>\n");
}

TEST_CASE("markdown text never becomes markup", "[report][markdown]") {
  CHECK(MarkdownHtml("<script>alert(1)</script> & \"x\"\n") ==
        "<p>&lt;script&gt;alert(1)&lt;/script&gt; &amp; &quot;x&quot;</p>\n");
  // a pipe line without a separator below is text, not a table
  CHECK(MarkdownHtml("| a | b |\nplain\n") == "<p>| a | b |\nplain</p>\n");
}

}  // namespace
}  // namespace lemca::jobs
