#include "studies/io/report_page.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "studies/io/input_error.hpp"
#include "studies/io/csv_table.hpp"
#include "studies/io/report_page_assets.hpp"
#include "studies/io/json.hpp"
#include "studies/io/output_directory.hpp"
#include "studies/io/output_marker.hpp"
#include "studies/io/text.hpp"
#include "studies/io/version.hpp"

namespace clutchopt {
namespace fs = std::filesystem;

namespace {

std::string ReadWholeTextFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A table's (row's) rank on one axis: the position of its cell among the axis's distinct
// values sorted as numbers (text order for cells that are not numbers).
std::vector<std::size_t> AxisRanks(const CsvTable& table, std::size_t column) {
  auto key = [](const std::string& cell) {
    char* end = nullptr;
    const double value = std::strtod(cell.c_str(), &end);
    const bool number = !cell.empty() && end && *end == '\0' && std::isfinite(value);
    return std::make_pair(number ? value : 0.0, number ? std::string() : cell);
  };
  std::map<std::pair<double, std::string>, std::size_t> distinct;
  for (const auto& row : table.rows) distinct.emplace(key(row[column]), 0);
  std::size_t rank = 0;
  for (auto& [value, position] : distinct) position = rank++;
  std::vector<std::size_t> ranks;
  ranks.reserve(table.rows.size());
  for (const auto& row : table.rows) ranks.push_back(distinct.at(key(row[column])));
  return ranks;
}

// The grid axes of a table the page draws as a heat map, or nothing (see the header).
std::optional<std::pair<std::size_t, std::size_t>> GridColumns(const fs::path& relative, const CsvTable& table) {
  const std::string name = relative.filename().string();
  if (name == "surface.csv" && table.columns.size() >= 3) return std::make_pair(std::size_t{0}, std::size_t{1});
  if (name == "cells.csv") {
    const auto i = std::find(table.columns.begin(), table.columns.end(), "i");
    const auto j = std::find(table.columns.begin(), table.columns.end(), "j");
    if (i != table.columns.end() && j != table.columns.end())
      return std::make_pair(static_cast<std::size_t>(i - table.columns.begin()),
                            static_cast<std::size_t>(j - table.columns.begin()));
  }
  return std::nullopt;
}

struct FolderTable {
  std::string path;  // relative to the folder, '/'-separated
  fs::path file;
  // The header, and the rows read: every row of a grid table (its sample needs the axes of
  // all), else only those shown (ReadShownRows), so a 10^5-row cases.csv is never held as text.
  CsvTable table;
  std::size_t rows_in_file = 0;
  bool grid = false;  // GridColumns found the table's axes
  bool all_rows = false;  // table.rows holds every row of the file
};

// The first pass over a CSV file: its header and number of rows; a grid table is read whole.
FolderTable ScanCsvFile(const std::string& relative, const fs::path& file) {
  FolderTable entry{relative, file, {}, 0, false, false};
  {
    std::ifstream in(file, std::ios::binary);
    const std::size_t records = ForEachWantedCsvRecord(
        in, [](std::size_t index) { return index == 0; },
        [&](std::vector<std::string>& record) { entry.table.columns = std::move(record); });
    entry.rows_in_file = records > 0 ? records - 1 : 0;
  }
  if (GridColumns(entry.path, entry.table)) {
    entry.table = ParseCsvTable(ReadWholeTextFile(file));
    entry.rows_in_file = entry.table.rows.size();
    entry.grid = true;
    entry.all_rows = true;
  }
  return entry;
}

// The rows of the file the page shows (`kept` of rows_in_file, evenly spaced), read in a
// second pass; for a grid table nothing (all its rows are in).
void ReadShownRows(FolderTable& entry, std::size_t kept_rows) {
  if (entry.grid) return;
  const bool sampled = kept_rows < entry.rows_in_file;
  const std::vector<std::size_t> shown = sampled ? SampleRowIndices(entry.rows_in_file, kept_rows) : std::vector<std::size_t>();
  std::ifstream in(entry.file, std::ios::binary);
  std::size_t next = 0;  // the first of `shown` not yet passed
  const auto wanted = [&](std::size_t index) {
    if (index == 0) return false;  // the header, read by ScanCsvFile
    const std::size_t row = index - 1;
    if (!sampled) return true;
    while (next < shown.size() && shown[next] < row) ++next;
    return next < shown.size() && shown[next] == row;
  };
  ForEachWantedCsvRecord(in, wanted, [&](std::vector<std::string>& record) {
    record.resize(entry.table.columns.size());
    entry.table.rows.push_back(std::move(record));
  });
  entry.all_rows = !sampled;
}

std::string TableJson(const FolderTable& entry, std::size_t kept_rows) {
  const CsvTable& table = entry.table;
  std::vector<std::size_t> kept;
  std::string sampling;
  if (kept_rows < entry.rows_in_file) {
    if (entry.grid) {
      const auto grid = GridColumns(entry.path, table);
      kept = SampleGridRowIndices(AxisRanks(table, grid->first), AxisRanks(table, grid->second), kept_rows);
      sampling = "grid: every s-th value of each axis";
    } else {
      kept = SampleRowIndices(entry.rows_in_file, kept_rows);
      sampling = "evenly spaced rows, the first and the last kept";
    }
  }
  std::string json = "{\"columns\":[";
  for (std::size_t c = 0; c < table.columns.size(); ++c) json += (c ? "," : "") + JsonStringForScript(table.columns[c]);
  json += "],\"rows_in_file\":" + std::to_string(entry.rows_in_file);
  const bool sampled = !sampling.empty();
  if (sampled) json += ",\"sampling\":" + JsonStringForScript(sampling);
  json += ",\"rows\":[";
  const std::size_t count = sampled ? kept.size() : table.rows.size();
  for (std::size_t k = 0; k < count; ++k) {
    // A grid table holds every row; any other only the rows shown, in file order.
    const auto& row = table.rows[sampled && entry.all_rows ? kept[k] : k];
    json += k ? ",[" : "[";
    for (std::size_t c = 0; c < row.size(); ++c) json += (c ? "," : "") + CsvCellJson(row[c]);
    json += "]";
  }
  json += "]";
  if (sampled) {
    json += ",\"row_numbers\":[";
    for (std::size_t k = 0; k < kept.size(); ++k) json += (k ? "," : "") + std::to_string(kept[k]);
    json += "]";
  }
  return json + "}";
}

// Appends U+FFFD for one invalid byte.
void AppendReplacement(std::string& out) { out += "\xEF\xBF\xBD"; }

}  // namespace

std::vector<std::size_t> SampleRowIndices(std::size_t rows, std::size_t kept) {
  std::vector<std::size_t> indices;
  if (rows == 0 || kept == 0) return indices;
  if (kept >= rows) {
    for (std::size_t r = 0; r < rows; ++r) indices.push_back(r);
    return indices;
  }
  if (kept == 1) return {0};
  indices.reserve(kept);
  // Row k of the sample: round(k (rows - 1) / (kept - 1)), in integers (rows - 1 >= kept - 1,
  // so successive rows differ by at least one).
  const std::size_t span = rows - 1, steps = kept - 1;
  for (std::size_t k = 0; k < kept; ++k) indices.push_back((k * span * 2 + steps) / (steps * 2));
  return indices;
}

std::vector<std::size_t> SampleGridRowIndices(const std::vector<std::size_t>& x_rank,
                                              const std::vector<std::size_t>& y_rank, std::size_t kept) {
  const std::size_t rows = std::min(x_rank.size(), y_rank.size());
  std::size_t nx = 0, ny = 0;
  for (std::size_t r = 0; r < rows; ++r) {
    nx = std::max(nx, x_rank[r] + 1);
    ny = std::max(ny, y_rank[r] + 1);
  }
  auto ceil_div = [](std::size_t a, std::size_t b) { return (a + b - 1) / b; };
  std::size_t step = 1;
  if (kept > 0)
    while (ceil_div(nx, step) * ceil_div(ny, step) > kept) ++step;
  std::vector<std::size_t> indices;
  if (kept == 0) return indices;
  for (std::size_t r = 0; r < rows; ++r)
    if (x_rank[r] % step == 0 && y_rank[r] % step == 0) indices.push_back(r);
  return indices;
}

std::vector<std::size_t> RowsKeptPerTable(const std::vector<std::pair<std::size_t, std::size_t>>& shapes,
                                          const ReportPageLimits& limits) {
  std::vector<double> wanted;
  double total = 0;
  for (const auto& [rows, columns] : shapes) {
    const double cells = static_cast<double>(rows) * static_cast<double>(std::max<std::size_t>(columns, 1));
    wanted.push_back(std::min(cells, static_cast<double>(limits.cells_per_table)));
    total += wanted.back();
  }
  const double share = total > static_cast<double>(limits.cells_per_page) ? static_cast<double>(limits.cells_per_page) / total : 1.0;
  std::vector<std::size_t> kept;
  for (std::size_t t = 0; t < shapes.size(); ++t) {
    const auto [rows, columns] = shapes[t];
    const double budget = wanted[t] * share;
    std::size_t rows_kept = static_cast<std::size_t>(std::floor(budget / static_cast<double>(std::max<std::size_t>(columns, 1)) + 1e-9));
    rows_kept = std::max(rows_kept, limits.least_rows);
    kept.push_back(std::min(rows_kept, rows));
  }
  return kept;
}

bool IsJsonNumber(const std::string& text) {
  std::size_t k = 0;
  const std::size_t n = text.size();
  auto digit = [&](std::size_t at) { return at < n && text[at] >= '0' && text[at] <= '9'; };
  if (k < n && text[k] == '-') ++k;
  if (!digit(k)) return false;
  if (text[k] == '0') {
    ++k;
  } else {
    while (digit(k)) ++k;
  }
  if (k < n && text[k] == '.') {
    ++k;
    if (!digit(k)) return false;
    while (digit(k)) ++k;
  }
  if (k < n && (text[k] == 'e' || text[k] == 'E')) {
    ++k;
    if (k < n && (text[k] == '+' || text[k] == '-')) ++k;
    if (!digit(k)) return false;
    while (digit(k)) ++k;
  }
  return k == n;
}

std::string JsonStringForScript(const std::string& text) {
  std::string out = "\"";
  std::size_t k = 0;
  while (k < text.size()) {
    const std::size_t bad = FirstInvalidUtf8(text.substr(k));
    const std::size_t good_end = bad == std::string::npos ? text.size() : k + bad;
    for (; k < good_end; ++k) {
      const unsigned char c = static_cast<unsigned char>(text[k]);
      if (c == '"') {
        out += "\\\"";
      } else if (c == '\\') {
        out += "\\\\";
      } else if (c == '<') {
        out += "\\u003c";
      } else if (c == '\n') {
        out += "\\n";
      } else if (c == '\t') {
        out += "\\t";
      } else if (c < 0x20 || c == 0x7F) {
        char buffer[8];
        std::snprintf(buffer, sizeof buffer, "\\u%04x", static_cast<unsigned>(c));
        out += buffer;
      } else {
        out += static_cast<char>(c);
      }
    }
    if (k < text.size()) {  // one invalid byte
      AppendReplacement(out);
      ++k;
    }
  }
  return out + "\"";
}

std::string CsvCellJson(const std::string& cell) {
  if (cell.empty()) return "null";
  if (IsJsonNumber(cell)) return cell;
  return JsonStringForScript(cell);
}

std::string JsonForScript(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (char c : json) {
    if (c == '<')
      out += "\\u003c";
    else
      out += c;
  }
  return out;
}

// The page's copy of the summary keeps every token as summary.json has it, on one line: the
// indentation is for people reading summary.json, and in the page it would only repeat every
// summary's layout in every page.
std::string JsonWithoutLayout(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  bool in_string = false, escaped = false;
  for (char c : json) {
    if (in_string) {
      out += c;
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
    } else if (c != ' ' && c != '\n' && c != '\t' && c != '\r') {
      out += c;
      in_string = c == '"';
    }
  }
  return out;
}

std::string HtmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

int StudyExitStatus(const std::string& summary_json) {
  const Json summary = Json::parse(summary_json);
  const auto failed = summary.find("failed_cases");
  if (failed != summary.end() && failed->is_number() && failed->get<double>() > 0) return 3;
  const auto unmet = summary.find("requirements_not_met");
  if (unmet != summary.end() && unmet->is_array() && !unmet->empty()) return 3;
  return 0;
}

std::string ReportPageHtml(const fs::path& folder, const ReportPageLimits& limits) {
  const fs::path summary_path = folder / "summary.json";
  if (!fs::is_regular_file(summary_path))
    throw InputError(PathInMessage(summary_path.string()) + ": no such file; a report page is made from a study's output folder (clutchopt run)");
  const std::string summary_text = ReadWholeTextFile(summary_path);
  Json summary;
  try {
    summary = Json::parse(summary_text);
  } catch (const Json::parse_error& error) {
    throw InputError(PathInMessage(summary_path.string()) + ": not JSON (" + error.what() + ")");
  }
  if (!summary.is_object() || summary.value("kind", "") != "study")
    throw InputError(PathInMessage(summary_path.string()) + ": kind: not \"study\"; a report page is made from a study's output folder (clutchopt run)");
  // The page lists the sections; a summary without them is not one clutchopt wrote (its page
  // was written, empty, with exit 0).
  if (const auto sections = summary.find("sections"); sections == summary.end())
    throw InputError(PathInMessage(summary_path.string()) + ": sections: missing; a study's summary lists its sections (clutchopt run writes it)");
  else if (!sections->is_array() || !std::all_of(sections->begin(), sections->end(), [](const Json& s) { return s.is_object(); }))
    throw InputError(PathInMessage(summary_path.string()) + ": sections: not a list of sections; a study's summary lists its sections (clutchopt run writes it)");

  // Every file below the folder except hidden ones (the marker, work files) and the page.
  std::vector<std::pair<std::string, std::uintmax_t>> files;
  std::vector<FolderTable> tables;
  for (auto it = fs::recursive_directory_iterator(folder); it != fs::recursive_directory_iterator(); ++it) {
    const std::string name = it->path().filename().string();
    if (name.starts_with(".")) {
      if (it->is_directory()) it.disable_recursion_pending();
      continue;
    }
    if (!it->is_regular_file()) continue;
    const std::string relative = it->path().lexically_relative(folder).generic_string();
    if (relative == "index.html") continue;
    std::error_code unreadable;
    const std::uintmax_t size = fs::file_size(it->path(), unreadable);
    files.emplace_back(relative, unreadable ? 0 : size);
    if (it->path().extension() == ".csv") tables.push_back(ScanCsvFile(relative, it->path()));
  }
  std::sort(files.begin(), files.end());
  std::sort(tables.begin(), tables.end(), [](const FolderTable& a, const FolderTable& b) { return a.path < b.path; });
  std::vector<std::pair<std::size_t, std::size_t>> shapes;
  for (const auto& entry : tables) shapes.emplace_back(entry.rows_in_file, entry.table.columns.size());
  const std::vector<std::size_t> kept = RowsKeptPerTable(shapes, limits);
  for (std::size_t t = 0; t < tables.size(); ++t) ReadShownRows(tables[t], kept[t]);

  const std::string title = summary.value("name", "study") + (summary.value("description", "").empty() ? "" : " — " + summary.value("description", ""));
  std::string data = "{\"format\":\"clutchopt report page 1\"";
  data += ",\"generated_by\":" + JsonStringForScript(std::string("clutchopt ") + kVersion);
  data += ",\"exit_status\":" + std::to_string(StudyExitStatus(summary_text));
  data += ",\"limits\":{\"cells_per_table\":" + std::to_string(limits.cells_per_table) +
          ",\"cells_per_page\":" + std::to_string(limits.cells_per_page) + ",\"least_rows\":" + std::to_string(limits.least_rows) + "}";
  data += ",\"summary\":" + JsonForScript(JsonWithoutLayout(summary_text));
  data += ",\"files\":[";
  for (std::size_t k = 0; k < files.size(); ++k)
    data += (k ? ",[" : "[") + JsonStringForScript(files[k].first) + "," + std::to_string(files[k].second) + "]";
  data += "],\"tables\":{";
  for (std::size_t t = 0; t < tables.size(); ++t)
    data += (t ? "," : "") + JsonStringForScript(tables[t].path) + ":" + TableJson(tables[t], kept[t]);
  data += "}}";

  std::string html;
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += "<meta name=\"generator\" content=\"clutchopt " + std::string(kVersion) + "\">\n";
  html += "<title>" + HtmlEscape(title) + "</title>\n<style>\n" + ReportPageStyle() + "</style>\n</head>\n<body>\n";
  html += "<noscript><p>This page draws its views with JavaScript; the folder's files are listed in summary.json.</p></noscript>\n";
  html += "<div id=\"app\"></div>\n";
  html += "<script type=\"application/json\" id=\"clutchopt-data\">" + data + "</script>\n";
  html += "<script>\n" + std::string(ReportPageScript()) + "</script>\n</body>\n</html>\n";
  return html;
}

std::string NotAFolder(const fs::path& path) {
  std::error_code error;
  const fs::file_status status = fs::status(path, error);  // a link to a folder is a folder
  if (!fs::exists(status)) return ": no such folder";
  return status.type() == fs::file_type::regular ? ": is a file, not a folder" : ": is not a folder (a pipe, device or socket)";
}

std::string ReportPageOfOutput(const fs::path& folder, const ReportPageLimits& limits) {
  if (!IsClutchoptOutput(folder))
    throw InputError(PathInMessage(folder.string()) + ": not an output folder of clutchopt (no " + kOutputMarkerName +
                     " marker); its index.html is not written");
  return ReportPageHtml(folder, limits);
}

std::vector<std::pair<fs::path, std::string>> ReportPageFilesOfOutput(const fs::path& folder, const ReportPageLimits& limits) {
  std::string html = ReportPageOfOutput(folder, limits);
  std::vector<std::pair<fs::path, std::string>> files;
  const fs::path page = folder / "index.html";
  if (const auto listed = RecordedOutputEntries(folder)) {
    std::error_code error;
    if (fs::exists(fs::symlink_status(page, error)) && !std::binary_search(listed->begin(), listed->end(), "index.html"))
      throw InputError(PathInMessage(page.string()) + ": exists and clutchopt did not write it (the folder's " + kOutputMarkerName +
                       " does not list it); it is not replaced and no page was written; allowed: move it out of the folder "
                       "or delete it, then run again");
    // First: should the page's rename then fail, the list names a page that is not there, harmless.
    if (auto marker = OutputMarkerWithEntry(folder, "index.html")) files.emplace_back(folder / kOutputMarkerName, std::move(*marker));
  }
  files.emplace_back(page, std::move(html));
  return files;
}

void WriteReportPage(const fs::path& folder, const ReportPageLimits& limits) {
  WriteTextFilesAtomically(ReportPageFilesOfOutput(folder, limits));
}

void WriteTextFileAtomically(const fs::path& target, const std::string& text) { WriteTextFilesAtomically({{target, text}}); }

void WriteTextFilesAtomically(const std::vector<std::pair<fs::path, std::string>>& files) {
  const auto temporary_of = [](const fs::path& target) {
    return target.parent_path() / ("." + target.filename().string() + ".partial-" + std::to_string(::getpid()));
  };
  std::vector<fs::path> written;
  const auto remove_written = [&written] {
    for (const fs::path& temporary : written) {
      std::error_code ignored;
      fs::remove(temporary, ignored);
    }
  };
  for (const auto& [target, text] : files) {
    const fs::path temporary = temporary_of(target);
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (out) written.push_back(temporary);  // created: removed again on failure
    out << text;
    out.flush();
    if (!out) {
      out.close();
      std::error_code ignored;
      fs::remove(temporary, ignored);
      remove_written();
      throw InputError(PathInMessage(temporary.string()) + ": cannot be written" +
                       (files.size() > 1 ? "; none of the pages was replaced" : ""));
    }
  }
  for (std::size_t k = 0; k < files.size(); ++k) {
    std::error_code error;
    fs::rename(written[k], files[k].first, error);
    if (error) {
      written.erase(written.begin(), written.begin() + static_cast<std::ptrdiff_t>(k));
      remove_written();
      throw InputError(PathInMessage(files[k].first.string()) + ": cannot be written (" + error.message() + ")" +
                       (k > 0 ? "; the " + std::to_string(k) + " page(s) before it were replaced" : ""));
    }
  }
}

}  // namespace clutchopt
