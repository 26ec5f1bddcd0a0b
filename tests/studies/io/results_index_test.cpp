// studies/io/results_index.hpp in a unique temporary folder: only folders whose summary says
// "kind": "study" are listed (hidden folders, other kinds and broken JSON left out), the
// sections' wall times summed, README rows under their headings in the README's order and a
// study listed twice shown once, the exact refusal of a foreign index.html, and
// MarkdownInlineHtml's links, code and bold with the rest escaped.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "studies/io/input_error.hpp"
#include "studies/io/results_index.hpp"
#include "studies/io/version.hpp"
#include "tests/support/temporary_directory.hpp"

namespace studies_results_index_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;
namespace fs = std::filesystem;

void WriteIndexInput(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

std::size_t CountOf(const std::string& text, const std::string& part) {
  std::size_t count = 0;
  for (auto at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++count;
  return count;
}

TEST_CASE("MarkdownInlineHtml converts links code and bold and escapes the rest", "[results_index]") {
  CHECK(MarkdownInlineHtml("plain & <b>") == "plain &amp; &lt;b&gt;");
  CHECK(MarkdownInlineHtml("see [fig 13](fig13/index.html)") == "see <a href=\"fig13/index.html\">fig 13</a>");
  CHECK(MarkdownInlineHtml("**3 N** and `x \"y\"`") == "<strong>3 N</strong> and <code>x &quot;y&quot;</code>");
  CHECK(MarkdownInlineHtml("[**bold** link](a.md)") == "<a href=\"a.md\"><strong>bold</strong> link</a>");
  CHECK(MarkdownInlineHtml("unclosed `tick and [bracket") == "unclosed `tick and [bracket");
}

TEST_CASE("ResultsIndexHtml lists the study folders with the README rows", "[results_index]") {
  const testing::TemporaryDirectory results("results_index");
  WriteIndexInput(results / "beta" / "summary.json",
                  R"({"kind":"study","description":"beta study","sections":[{"wall_time_s":1.5},{"wall_time_s":2}]})");
  WriteIndexInput(results / "beta" / "index.html", "<html></html>");
  WriteIndexInput(results / "alpha" / "summary.json", R"({"kind":"study","description":"alpha study"})");
  WriteIndexInput(results / "gamma" / "summary.json", R"({"kind":"study","description":"gamma study"})");
  WriteIndexInput(results / "fit_only" / "summary.json", R"({"kind":"fit"})");
  WriteIndexInput(results / "broken" / "summary.json", "{not json");
  WriteIndexInput(results / ".hidden" / "summary.json", R"({"kind":"study","description":"hidden"})");
  WriteIndexInput(results / "README.md",
                  "# Results\n\n## Shifting\n\n| study | answers | figures |\n|---|---|---|\n"
                  "| [beta](beta/index.html) | how fast | **0.3 s** |\n"
                  "| [alpha](alpha/summary.json) | how far | 2 mm |\n"
                  "\n## Again\n\n| [beta](beta/x.png) | twice | - |\n");
  const std::string html = ResultsIndexHtml(results.path());
  INFO(html);
  CHECK(html.find("<h2>Shifting</h2>") != std::string::npos);
  CHECK(html.find("<h2>Again</h2>") == std::string::npos);  // beta is listed once, under its first row
  CHECK(CountOf(html, "data-study=\"beta\"") == 1);
  CHECK(html.find("href=\"beta/index.html\">beta</a>") != std::string::npos);
  CHECK(html.find("href=\"alpha/summary.json\">alpha</a>") != std::string::npos);  // no page: its summary
  CHECK(html.find("<td>how fast</td><td><strong>0.3 s</strong></td><td class=\"num\">3.5 s</td>") != std::string::npos);
  CHECK(html.find("data-study=\"beta\"") < html.find("data-study=\"alpha\""));  // the README's order
  CHECK(html.find("<h2>Other studies</h2>") < html.find("data-study=\"gamma\""));
  CHECK(CountOf(html, "data-study=") == 3);  // not fit_only, broken or .hidden
  CHECK(html.find("data-study=\".hidden\"") == std::string::npos);
  CHECK(html.find(std::string("written by clutchopt ") + kVersion) != std::string::npos);
}

TEST_CASE("WriteResultsIndex writes its own index and refuses another", "[results_index]") {
  const testing::TemporaryDirectory results("results_index");
  WriteIndexInput(results / "a" / "summary.json", R"({"kind":"study"})");
  WriteResultsIndex(results.path());
  CHECK(fs::is_regular_file(results / "index.html"));
  WriteResultsIndex(results.path());  // its own: replaced
  WriteIndexInput(results / "index.html", "<!DOCTYPE html>\n<html>mine</html>\n");
  const std::string index = (results / "index.html").string();
  CHECK_THROWS_WITH(WriteResultsIndex(results.path()),
                    index + ": exists and was not written by `clutchopt page --index`; it is not replaced");
  CHECK_THROWS_WITH(WriteResultsIndex(results / "missing"), (results / "missing").string() + ": no such folder");
}

}  // namespace studies_results_index_test
