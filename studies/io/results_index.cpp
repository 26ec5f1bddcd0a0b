#include "studies/io/results_index.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "studies/io/input_error.hpp"
#include "studies/io/report_page.hpp"
#include "studies/io/report_page_assets.hpp"
#include "studies/io/json.hpp"
#include "studies/io/text.hpp"
#include "studies/io/version.hpp"

namespace clutchopt {
namespace fs = std::filesystem;

namespace {

constexpr const char* kIndexMarker = "<!-- results index written by clutchopt page --index -->";

std::string ReadIndexSource(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

struct ReadmeRow {
  std::string heading;  // the "## ..." above the table
  std::vector<std::string> cells;
};

// Cells of a Markdown table line "| a | b |" (no '|' inside cells, as in results/README.md).
std::vector<std::string> TableCells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  for (std::size_t k = 1; k < line.size(); ++k) {
    if (line[k] == '|') {
      cells.push_back(Trim(cell));
      cell.clear();
    } else {
      cell += line[k];
    }
  }
  return cells;
}

// The folder the first cell links into: "[name](name/...)" gives "name".
std::string LinkedFolder(const std::string& cell) {
  const auto open = cell.find("](");
  if (open == std::string::npos) return "";
  const auto slash = cell.find('/', open + 2);
  const auto close = cell.find(')', open + 2);
  if (slash == std::string::npos || (close != std::string::npos && close < slash)) return "";
  return cell.substr(open + 2, slash - open - 2);
}

}  // namespace

std::string MarkdownInlineHtml(const std::string& markdown) {
  std::string html;
  std::size_t k = 0;
  while (k < markdown.size()) {
    const char c = markdown[k];
    if (c == '`') {
      const auto end = markdown.find('`', k + 1);
      if (end != std::string::npos) {
        html += "<code>" + HtmlEscape(markdown.substr(k + 1, end - k - 1)) + "</code>";
        k = end + 1;
        continue;
      }
    } else if (c == '*' && markdown.compare(k, 2, "**") == 0) {
      const auto end = markdown.find("**", k + 2);
      if (end != std::string::npos) {
        html += "<strong>" + MarkdownInlineHtml(markdown.substr(k + 2, end - k - 2)) + "</strong>";
        k = end + 2;
        continue;
      }
    } else if (c == '[' || (c == '!' && k + 1 < markdown.size() && markdown[k + 1] == '[')) {
      const std::size_t open = c == '!' ? k + 1 : k;
      const auto middle = markdown.find("](", open);
      const auto close = middle == std::string::npos ? std::string::npos : markdown.find(')', middle + 2);
      if (close != std::string::npos) {
        const std::string text = markdown.substr(open + 1, middle - open - 1);
        const std::string target = markdown.substr(middle + 2, close - middle - 2);
        html += "<a href=\"" + HtmlEscape(target) + "\">" + MarkdownInlineHtml(text) + "</a>";
        k = close + 1;
        continue;
      }
    }
    html += HtmlEscape(std::string(1, c));
    ++k;
  }
  return html;
}

std::string ResultsIndexHtml(const fs::path& results, const std::vector<fs::path>& pages_to_come) {
  // The studies: every sub-folder with a study summary.
  struct Study {
    std::string folder, description;
    int exit_status = 0;
    bool has_page = false;
    double wall_time_s = 0;
  };
  std::map<std::string, Study> studies;
  for (const auto& entry : fs::directory_iterator(results)) {
    if (!entry.is_directory() || entry.path().filename().string().starts_with(".")) continue;
    const fs::path summary_path = entry.path() / "summary.json";
    if (!fs::is_regular_file(summary_path)) continue;
    const std::string text = ReadIndexSource(summary_path);
    Json summary;
    try {
      summary = Json::parse(text);
    } catch (const Json::parse_error&) {
      continue;
    }
    if (!summary.is_object() || summary.value("kind", "") != "study") continue;
    Study study;
    study.folder = entry.path().filename().string();
    study.description = summary.value("description", "");
    study.exit_status = StudyExitStatus(text);
    study.has_page = fs::is_regular_file(entry.path() / "index.html") ||
                     std::any_of(pages_to_come.begin(), pages_to_come.end(), [&](const fs::path& folder) {
                       std::error_code ignored;
                       return fs::equivalent(folder, entry.path(), ignored);
                     });
    if (const auto sections = summary.find("sections"); sections != summary.end() && sections->is_array())
      for (const auto& section : *sections)
        if (section.contains("wall_time_s") && section["wall_time_s"].is_number()) study.wall_time_s += section["wall_time_s"].get<double>();
    studies[study.folder] = study;
  }
  // The README's rows, by the folder their first cell links.
  std::vector<std::pair<std::string, ReadmeRow>> rows;
  const fs::path readme = results / "README.md";
  std::string intro;
  if (fs::is_regular_file(readme)) {
    std::istringstream lines(ReadIndexSource(readme));
    std::string line, heading;
    while (std::getline(lines, line)) {
      if (line.starts_with("## ")) heading = line.substr(3);
      if (!line.starts_with("|")) continue;
      const auto cells = TableCells(line);
      if (cells.empty()) continue;
      const std::string folder = LinkedFolder(cells[0]);
      if (!folder.empty() && studies.count(folder)) rows.push_back({folder, {heading, cells}});
    }
  }
  auto link_of = [&](const Study& study) {
    return study.folder + (study.has_page ? "/index.html" : "/summary.json");
  };
  auto row_html = [&](const Study& study, const ReadmeRow* row) {
    std::string html = "<tr data-study=\"" + HtmlEscape(study.folder) + "\"><td><a class=\"study-link\" href=\"" + HtmlEscape(link_of(study)) +
                       "\">" + HtmlEscape(study.folder) + "</a>";
    html += study.exit_status == 0 ? "" : " <span class=\"bad\">exit " + std::to_string(study.exit_status) + "</span>";
    html += "</td><td>" + HtmlEscape(study.description) + "</td>";
    html += "<td>" + (row && row->cells.size() > 1 ? MarkdownInlineHtml(row->cells[1]) : std::string()) + "</td>";
    html += "<td>" + (row && row->cells.size() > 2 ? MarkdownInlineHtml(row->cells[2]) : std::string()) + "</td>";
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%.1f s", study.wall_time_s);
    html += std::string("<td class=\"num\">") + seconds + "</td></tr>\n";
    return html;
  };
  const std::string head = "<table class=\"data\"><thead><tr><th>study</th><th>description (summary.json)</th><th>what it answers (README)</th>"
                           "<th>key figures (README)</th><th>sections' time</th></tr></thead><tbody>\n";
  std::string body;
  std::string current;
  std::map<std::string, bool> listed;
  for (const auto& [folder, row] : rows) {
    if (listed[folder]) continue;
    if (row.heading != current || body.empty()) {
      if (!body.empty()) body += "</tbody></table>\n";
      current = row.heading;
      body += "<h2>" + MarkdownInlineHtml(current) + "</h2>\n" + head;
    }
    body += row_html(studies.at(folder), &row);
    listed[folder] = true;
  }
  if (!body.empty()) body += "</tbody></table>\n";
  std::string others;
  for (const auto& [folder, study] : studies)
    if (!listed[folder]) others += row_html(study, nullptr);
  if (!others.empty()) body += "<h2>Other studies</h2>\n" + head + others + "</tbody></table>\n";

  std::string html = std::string("<!DOCTYPE html>\n") + kIndexMarker + "\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += "<title>clutchopt results</title>\n<style>\n" + std::string(ReportPageStyle()) + "</style>\n</head>\n<body>\n";
  html += "<header class=\"study\"><h1>Results of the shipped studies</h1>\n";
  html += "<p>Each study's page shows its sections interactively; it opens from the file system with no network. ";
  html += "The answers and figures are those of <a href=\"README.md\">README.md</a>; every number on a study's page is read from that study's summary.json and CSVs.</p>";
  html += "<p class=\"muted\">written by clutchopt " + std::string(kVersion) + " (<code>clutchopt page --index</code>)</p></header>\n<main>\n";
  html += body + "</main>\n</body>\n</html>\n";
  return html;
}

void CheckResultsIndexTarget(const fs::path& results) {
  if (!fs::is_directory(results)) throw InputError(PathInMessage(results.string()) + NotAFolder(results));
  const fs::path target = results / "index.html";
  std::error_code error;
  const fs::file_status status = fs::symlink_status(target, error);
  if (fs::exists(status) && status.type() != fs::file_type::regular)
    throw InputError(PathInMessage(target.string()) + ": exists and is not a regular file (a folder, link or pipe); it is not replaced");
  if (fs::exists(status)) {
    std::ifstream in(target, std::ios::binary);
    std::string first, second;
    std::getline(in, first);
    std::getline(in, second);
    if (second != kIndexMarker)
      throw InputError(PathInMessage(target.string()) + ": exists and was not written by `clutchopt page --index`; it is not replaced");
  }
}

void WriteResultsIndex(const fs::path& results) {
  CheckResultsIndexTarget(results);
  WriteTextFileAtomically(results / "index.html", ResultsIndexHtml(results));
}

}  // namespace clutchopt
