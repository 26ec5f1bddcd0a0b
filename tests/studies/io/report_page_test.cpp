// studies/io/report_page.hpp, csv_table.hpp, results_index.hpp: the sampling rule, the
// escaping that keeps the embedded data inside its <script> block, the CSV reader, and the
// page and index built from a small folder. The pages in a browser: tests/browser/.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "studies/io/input_error.hpp"
#include "studies/io/csv_table.hpp"
#include "studies/io/output_marker.hpp"
#include "studies/io/report_page.hpp"
#include "studies/io/results_index.hpp"
#include "tests/support/input_error_of.hpp"
#include "tests/support/temporary_directory.hpp"
#include "tests/support/text_file.hpp"

namespace report_page_test {

namespace fs = std::filesystem;
using namespace clutchopt;
using namespace clutchopt::testing;  // TemporaryDirectory, ReadTextFile, WriteTextFile

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}
// The JSON block of a page, parsed.
nlohmann::json PageData(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"clutchopt-data\">";
  const auto begin = html.find(open);
  REQUIRE(begin != std::string::npos);
  const auto end = html.find("</script>", begin);
  REQUIRE(end != std::string::npos);
  return nlohmann::json::parse(html.substr(begin + open.size(), end - begin - open.size()));
}

TEST_CASE("report page: SampleRowIndices keeps evenly spaced rows with the first and the last", "[report_page]") {
  CHECK(SampleRowIndices(5, 10) == std::vector<std::size_t>{0, 1, 2, 3, 4});
  CHECK(SampleRowIndices(5, 5) == std::vector<std::size_t>{0, 1, 2, 3, 4});
  CHECK(SampleRowIndices(10, 4) == std::vector<std::size_t>{0, 3, 6, 9});
  CHECK(SampleRowIndices(7, 1) == std::vector<std::size_t>{0});
  CHECK(SampleRowIndices(0, 3).empty());
  CHECK(SampleRowIndices(3, 0).empty());
  // Against the rule in floating point: row k is the nearest integer to k (n - 1) / (m - 1).
  for (const auto& [n, m] : std::vector<std::pair<std::size_t, std::size_t>>{{100000, 2500}, {4097, 1000}, {11, 10}, {1000, 2}}) {
    const auto kept = SampleRowIndices(n, m);
    REQUIRE(kept.size() == m);
    CHECK(kept.front() == 0);
    CHECK(kept.back() == n - 1);
    for (std::size_t k = 0; k < m; ++k) {
      const double exact = static_cast<double>(k) * static_cast<double>(n - 1) / static_cast<double>(m - 1);
      CHECK(std::abs(static_cast<double>(kept[k]) - exact) <= 0.5 + 1e-9);
      if (k) CHECK(kept[k] > kept[k - 1]);
    }
  }
}

TEST_CASE("report page: SampleGridRowIndices keeps a grid: every s-th value of both axes", "[report_page]") {
  // A 101 x 51 grid, x fastest: at most 1000 points leaves step 3 (34 x 17 = 578; step 2: 51 x 26 = 1326).
  std::vector<std::size_t> x, y;
  for (std::size_t j = 0; j < 51; ++j)
    for (std::size_t i = 0; i < 101; ++i) {
      x.push_back(i);
      y.push_back(j);
    }
  const auto kept = SampleGridRowIndices(x, y, 1000);
  CHECK(kept.size() == 34 * 17);
  for (std::size_t r : kept) {
    CHECK(x[r] % 3 == 0);
    CHECK(y[r] % 3 == 0);
  }
  CHECK(SampleGridRowIndices(x, y, 101 * 51).size() == 101 * 51);
  CHECK(SampleGridRowIndices(x, y, 1).size() == 1);
}

TEST_CASE("report page: RowsKeptPerTable caps each table and shares the page's cells in proportion", "[report_page]") {
  ReportPageLimits limits;
  limits.cells_per_table = 1000;
  limits.cells_per_page = 1500;
  limits.least_rows = 5;
  // Wanted cells: 1000 (capped from 4000), 1000 (capped), 100: 2100 > 1500, share 1500/2100.
  const auto kept = RowsKeptPerTable({{400, 10}, {2000, 1}, {10, 10}}, limits);
  REQUIRE(kept.size() == 3);
  CHECK(kept[0] == static_cast<std::size_t>(1000.0 * 1500 / 2100 / 10));  // 71
  CHECK(kept[1] == static_cast<std::size_t>(1000.0 * 1500 / 2100));       // 714
  CHECK(kept[2] == 7);                                                     // 100 cells x 0.714 / 10 columns
  // A table never keeps fewer than least_rows, nor more than it has.
  const auto small = RowsKeptPerTable({{3, 1000}, {100000, 1000}}, limits);
  CHECK(small[0] == 3);
  CHECK(small[1] == 5);
}

TEST_CASE("report page: IsJsonNumber follows JSON's number grammar", "[report_page]") {
  for (const char* yes : {"0", "-0", "12", "0.5", "-3.25e-7", "1E+21", "7820.4166704344025", "1e6"}) CHECK(IsJsonNumber(yes));
  for (const char* no : {"", "-", ".5", "5.", "01", "+1", "1e", "nan", "inf", "-inf", "0x10", "1 ", " 1", "1,5", "true"}) CHECK_FALSE(IsJsonNumber(no));
}

TEST_CASE("report page: JSON text for a script block cannot end the block and reads back unchanged", "[report_page]") {
  const std::vector<std::string> texts = {"plain", "a \"quoted\" \\ back", "</script><script>alert(1)</script>", "<!-- x -->",
                                          "tab\tnew\nline\r\x01\x1f\x7f", "caf\xC3\xA9 \xE2\x80\xA8 \xF0\x9F\x98\x80"};
  for (const auto& text : texts) {
    const std::string literal = JsonStringForScript(text);
    INFO(literal);
    CHECK(literal.find('<') == std::string::npos);
    CHECK(nlohmann::json::parse(literal).get<std::string>() == text);
  }
  // Bytes that are not UTF-8 become U+FFFD, one each; the rest stays.
  CHECK(nlohmann::json::parse(JsonStringForScript("a\xFF" "b\xC3")).get<std::string>() == "a\xEF\xBF\xBD" "b\xEF\xBF\xBD");
  const std::string json = R"({"k":"</script>","n":[1,2.5e-3],"<":"<!--"})";
  const std::string safe = JsonForScript(json);
  CHECK(safe.find('<') == std::string::npos);
  CHECK(nlohmann::json::parse(safe) == nlohmann::json::parse(json));
  // The summary's copy in the page: its layout gone, every token kept (strings with their
  // spaces, an escaped quote and backslash, numbers with all their digits).
  const std::string pretty = "{\n  \"a b\": \"x \\\" y\\\\\",\n\t\"n\": [ 0.0095489204307987411 , -1e+300 ],\r\n  \"t\": true\n}\n";
  CHECK(JsonWithoutLayout(pretty) == "{\"a b\":\"x \\\" y\\\\\",\"n\":[0.0095489204307987411,-1e+300],\"t\":true}");
  CHECK(nlohmann::json::parse(JsonWithoutLayout(pretty)) == nlohmann::json::parse(pretty));
  CHECK(CsvCellJson("") == "null");
  CHECK(CsvCellJson("0.0095489204307987411") == "0.0095489204307987411");  // the file's token, not a re-formatting
  CHECK(CsvCellJson("nan") == "\"nan\"");
  CHECK(CsvCellJson("a,b") == "\"a,b\"");
  CHECK(HtmlEscape("<a href=\"x\">&'</a>") == "&lt;a href=&quot;x&quot;&gt;&amp;&#39;&lt;/a&gt;");
}

TEST_CASE("report page: ParseCsvTable reads quoted fields, skips blank lines and pads short rows", "[report_page]") {
  const CsvTable table = ParseCsvTable("a,b,c\r\n1,\"x, \"\"y\"\"\",3\n\n\n4,\"two\nlines\"\n5,6,7,8\n\"\",,\n");
  REQUIRE(table.columns == std::vector<std::string>{"a", "b", "c"});
  REQUIRE(table.rows.size() == 4);
  CHECK(table.rows[0] == std::vector<std::string>{"1", "x, \"y\"", "3"});
  CHECK(table.rows[1] == std::vector<std::string>{"4", "two\nlines", ""});
  CHECK(table.rows[2] == std::vector<std::string>{"5", "6", "7"});
  CHECK(table.rows[3] == std::vector<std::string>{"", "", ""});
  CHECK(ParseCsvTable("").columns.empty());
}

TEST_CASE("report page: ForEachCsvRecord streams the records ParseCsvTable reads, unpadded", "[report_page]") {
  const std::string text = "a,b,c\r\n1,\"x, \"\"y\"\"\",3\n\n\n4,\"two\nlines\"\n5,6,7,8\n\"\",,\n\"end\"\"\"";
  std::istringstream in(text);
  std::vector<std::vector<std::string>> records;
  ForEachCsvRecord(in, [&](std::vector<std::string>& record) { records.push_back(record); });
  REQUIRE(records.size() == 6);
  CHECK(records[0] == std::vector<std::string>{"a", "b", "c"});
  CHECK(records[1] == std::vector<std::string>{"1", "x, \"y\"", "3"});
  CHECK(records[2] == std::vector<std::string>{"4", "two\nlines"});  // not padded
  CHECK(records[3] == std::vector<std::string>{"5", "6", "7", "8"});  // not cut
  CHECK(records[4] == std::vector<std::string>{"", "", ""});
  CHECK(records[5] == std::vector<std::string>{"end\""});  // a quote doubled at the very end of the file
  std::istringstream empty("");
  int calls = 0;
  ForEachCsvRecord(empty, [&](std::vector<std::string>&) { ++calls; });
  CHECK(calls == 0);
}

TEST_CASE("report page: StudyExitStatus is 3 for failed cases or unmet requirements, as clutchopt run exits", "[report_page]") {
  CHECK(StudyExitStatus(R"({"kind":"study"})") == 0);
  CHECK(StudyExitStatus(R"({"kind":"study","cases":10,"failed_cases":0,"requirements_not_met":[]})") == 0);
  CHECK(StudyExitStatus(R"({"kind":"study","cases":10,"failed_cases":2})") == 3);
  CHECK(StudyExitStatus(R"({"kind":"study","requirements_not_met":["r: not certified"]})") == 3);
}

// A study folder: summary.json, a section with a 3-column table of `rows` rows and a grid.
fs::path MakeStudyFolder(const TemporaryDirectory& scratch, std::size_t rows) {
  const fs::path folder = scratch.path() / "study";
  WriteTextFile(folder / ".clutchopt-output", "{}\n");
  WriteTextFile(folder / "summary.json",
            R"({"kind":"study","name":"tiny","description":"a </script> test & more","sections":[{"kind":"doe","folder":"s","wall_time_s":0.5}]})");
  std::string csv = "case_id,x_m,label\n";
  for (std::size_t r = 0; r < rows; ++r) csv += std::to_string(r) + "," + std::to_string(r) + ".125e-3,\"<b>" + std::to_string(r) + "</b>\"\n";
  WriteTextFile(folder / "s" / "cases.csv", csv);
  std::string grid = "x,y,v\n";
  for (int j = 0; j < 20; ++j) {
    for (int i = 0; i < 30; ++i) grid += std::to_string(i) + "," + std::to_string(j) + "," + std::to_string(i * j) + "\n";
    grid += "\n";
  }
  WriteTextFile(folder / "s" / "surface.csv", grid);
  WriteTextFile(folder / "s" / "plot.png", "not really a png");
  return folder;
}

TEST_CASE("report page: the page embeds the summary and every table's cells as written, sampled past the limits", "[report_page]") {
  const TemporaryDirectory scratch("report_page");
  const fs::path folder = MakeStudyFolder(scratch, 500);
  ReportPageLimits limits;
  limits.cells_per_table = 300;  // cases.csv: 100 of 500 rows; surface.csv: a grid of at most 100 points
  const std::string html = ReportPageHtml(folder, limits);
  // Two script blocks and nothing else closes one: the data's '<' are escaped.
  CHECK(Count(html, "</script>") == 2);
  CHECK(html.find("<title>tiny — a &lt;/script&gt; test &amp; more</title>") != std::string::npos);
  const nlohmann::json data = PageData(html);
  CHECK(data["summary"]["description"] == "a </script> test & more");
  CHECK(data["exit_status"] == 0);
  // Files: everything but hidden files, sorted, with sizes.
  std::vector<std::string> files;
  for (const auto& f : data["files"]) files.push_back(f[0]);
  CHECK(files == std::vector<std::string>{"s/cases.csv", "s/plot.png", "s/surface.csv", "summary.json"});
  CHECK(data["files"][1][1] == 16);
  const auto& cases = data["tables"]["s/cases.csv"];
  CHECK(cases["rows_in_file"] == 500);
  REQUIRE(cases["rows"].size() == 100);
  REQUIRE(cases["row_numbers"].size() == 100);
  CHECK(cases["row_numbers"][99] == 499);
  CHECK(cases["rows"][99][0] == 499);
  CHECK(cases["rows"][99][2] == "<b>499</b>");
  CHECK(html.find(",499.125e-3,") != std::string::npos);  // the cell's own text
  const auto& grid = data["tables"]["s/surface.csv"];
  CHECK(grid["rows_in_file"] == 600);
  // 30 x 20 at most 100 points: step 3 gives 10 x 7 = 70.
  CHECK(grid["rows"].size() == 70);
  for (const auto& row : grid["rows"]) {
    CHECK(row[0].get<int>() % 3 == 0);
    CHECK(row[1].get<int>() % 3 == 0);
  }
  // Under the default limits nothing is sampled.
  const nlohmann::json full = PageData(ReportPageHtml(folder));
  CHECK(full["tables"]["s/cases.csv"]["rows"].size() == 500);
  CHECK_FALSE(full["tables"]["s/cases.csv"].contains("row_numbers"));
}

TEST_CASE("report page: a page is written atomically only into a study folder clutchopt wrote", "[report_page]") {
  const TemporaryDirectory scratch("report_page_write");
  const fs::path folder = MakeStudyFolder(scratch, 3);
  WriteReportPage(folder);
  CHECK(ReadTextFile(folder / "index.html").starts_with("<!DOCTYPE html>"));
  for (const auto& entry : fs::directory_iterator(folder)) CHECK(entry.path().filename().string().find("partial") == std::string::npos);
  // The page does not list itself.
  CHECK(PageData(ReadTextFile(folder / "index.html"))["files"].size() == 4);
  WriteReportPage(folder);
  CHECK(PageData(ReadTextFile(folder / "index.html"))["files"].size() == 4);
  // Not clutchopt's folder, or no study summary: refused, nothing written.
  const fs::path other = scratch.path() / "other";
  WriteTextFile(other / "summary.json", R"({"kind":"study","name":"x"})");
  CHECK_THROWS_AS(WriteReportPage(other), InputError);
  CHECK_FALSE(fs::exists(other / "index.html"));
  WriteTextFile(other / ".clutchopt-output", "{}\n");
  WriteTextFile(other / "summary.json", R"({"kind":"fit"})");
  CHECK_THROWS_AS(WriteReportPage(other), InputError);
  CHECK_FALSE(fs::exists(other / "index.html"));
}

TEST_CASE("report page: a listing marker gets index.html added, and an index.html it does not list is kept", "[report_page][data-loss]") {
  const TemporaryDirectory scratch("report_page_listed");
  const fs::path folder = MakeStudyFolder(scratch, 3);
  WriteTextFile(folder / ".clutchopt-output", OutputMarkerText("clutchopt study tiny", OutputEntries(folder)));
  WriteReportPage(folder);
  CHECK(ReadTextFile(folder / "index.html").starts_with("<!DOCTYPE html>"));
  CHECK(RecordedOutputEntries(folder) == OutputEntries(folder));  // index.html listed with the rest
  const std::string marker = ReadTextFile(folder / ".clutchopt-output");
  WriteReportPage(folder);  // listed already: the marker stays as it is
  CHECK(ReadTextFile(folder / ".clutchopt-output") == marker);
  // An index.html the list does not name is someone else's: not replaced.
  WriteTextFile(folder / ".clutchopt-output", OutputMarkerText("clutchopt study tiny", {"s/", "s/cases.csv", "summary.json"}));
  WriteTextFile(folder / "index.html", "my page\n");
  CHECK(InputErrorOf([&] { WriteReportPage(folder); }) ==
        (folder / "index.html").string() + ": exists and clutchopt did not write it (the folder's .clutchopt-output does not "
        "list it); it is not replaced and no page was written; allowed: move it out of the folder or delete it, then run again");
  CHECK(ReadTextFile(folder / "index.html") == "my page\n");
}

TEST_CASE("report page: a summary without its sections list is refused", "[report_page]") {
  const TemporaryDirectory scratch("report_page_sections");
  const fs::path folder = MakeStudyFolder(scratch, 3);
  const std::string summary = (folder / "summary.json").string();
  const std::string rest = "; a study's summary lists its sections (clutchopt run writes it)";
  WriteTextFile(folder / "summary.json", R"({"kind":"study","name":"tiny"})");
  CHECK(InputErrorOf([&] { WriteReportPage(folder); }) == summary + ": sections: missing" + rest);
  WriteTextFile(folder / "summary.json", R"({"kind":"study","name":"tiny","sections":{"a":1}})");
  CHECK(InputErrorOf([&] { WriteReportPage(folder); }) == summary + ": sections: not a list of sections" + rest);
  WriteTextFile(folder / "summary.json", R"({"kind":"study","name":"tiny","sections":[1]})");
  CHECK(InputErrorOf([&] { WriteReportPage(folder); }) == summary + ": sections: not a list of sections" + rest);
  CHECK_FALSE(fs::exists(folder / "index.html"));
  WriteTextFile(folder / "summary.json", R"({"kind":"study","name":"tiny","sections":[]})");  // no sections: a page
  WriteReportPage(folder);
  CHECK(fs::is_regular_file(folder / "index.html"));
}

TEST_CASE("report page: the results index links each study with the README's answers", "[report_page]") {
  const TemporaryDirectory scratch("report_page_index");
  const fs::path results = scratch.path();
  MakeStudyFolder(scratch, 3);  // results/study
  WriteTextFile(results / "late" / "summary.json", R"({"kind":"study","name":"late","description":"not in the README","failed_cases":1})");
  WriteTextFile(results / "README.md",
            "# Results\n\n## The group\n\n| study | what it answers | key figures | plots |\n|---|---|---|---|\n"
            "| [study](study/summary.json) (`studies/x.toml`) | how **much** & why | 1 < 2, [plot](study/s/plot.png) | |\n");
  const std::string html = ResultsIndexHtml(results);
  CHECK(html.find("<h2>The group</h2>") != std::string::npos);
  CHECK(html.find("how <strong>much</strong> &amp; why") != std::string::npos);
  CHECK(html.find("1 &lt; 2, <a href=\"study/s/plot.png\">plot</a>") != std::string::npos);
  CHECK(html.find("href=\"study/summary.json\">study</a>") != std::string::npos);  // no page yet
  CHECK(html.find("<h2>Other studies</h2>") != std::string::npos);
  CHECK(html.find("exit 3") != std::string::npos);
  WriteReportPage(results / "study");
  WriteResultsIndex(results);
  CHECK(ReadTextFile(results / "index.html").find("href=\"study/index.html\">study</a>") != std::string::npos);
  WriteResultsIndex(results);  // its own file is replaced
  WriteTextFile(results / "index.html", "<html>someone else's</html>\n");
  CHECK_THROWS_AS(WriteResultsIndex(results), InputError);
  CHECK(ReadTextFile(results / "index.html") == "<html>someone else's</html>\n");
  CHECK(MarkdownInlineHtml("a `<x>` [b](c d.md) ![i](p.png)") == "a <code>&lt;x&gt;</code> <a href=\"c d.md\">b</a> <a href=\"p.png\">i</a>");
}

TEST_CASE("report page: ForEachWantedCsvRecord builds only the wanted records and counts them all", "[report_page]") {
  // The same records as a full read, across block boundaries (a quote pair split by the
  // 64 KiB block), with blank lines not counted.
  std::string text = "a,b\n";
  std::vector<std::vector<std::string>> expected = {{"a", "b"}};
  for (int k = 0; k < 9000; ++k) {
    const std::string cell = "\"x\"\"" + std::to_string(k) + "\n,\"";  // "x""k<newline>,"
    text += std::to_string(k) + "," + cell + "\r\n" + (k % 7 == 0 ? "\n" : "");
    expected.push_back({std::to_string(k), "x\"" + std::to_string(k) + "\n,"});
  }
  REQUIRE(text.size() > (std::size_t{1} << 17));
  std::istringstream all(text);
  std::vector<std::vector<std::string>> full;
  ForEachCsvRecord(all, [&](std::vector<std::string>& record) { full.push_back(record); });
  CHECK(full == expected);
  std::istringstream some(text);
  std::vector<std::size_t> asked;
  std::vector<std::vector<std::string>> kept;
  const std::size_t count = ForEachWantedCsvRecord(
      some,
      [&](std::size_t index) {
        asked.push_back(index);
        return index % 1000 == 3;
      },
      [&](std::vector<std::string>& record) { kept.push_back(record); });
  CHECK(count == expected.size());
  REQUIRE(asked.size() == expected.size() + 1);  // once per record, and once past the last
  for (std::size_t k = 0; k < asked.size(); ++k) CHECK(asked[k] == k);
  REQUIRE(kept.size() == 9);
  for (std::size_t k = 0; k < kept.size(); ++k) CHECK(kept[k] == expected[1000 * k + 3]);
}

}  // namespace report_page_test
