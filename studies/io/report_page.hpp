// The interactive report page of a study: `index.html` in the study's output folder, one
// self-contained file a browser opens from the file system with no network and no server
// (docs/report-page.md).
//
// One writer: the page holds no number of its own. It embeds, as JSON in a
// <script type="application/json" id="clutchopt-data"> block, the study's summary.json
// verbatim and the cells of every CSV table of the folder as the text the run wrote (a
// cell that is a JSON number goes in as that very token, any other as a string), plus the
// list of the folder's files; the page's script (studies/io/report_page_assets/report.js,
// compiled in) draws every view from that block. Nothing is recomputed on the way.
//
// Large tables are sampled so that a page stays openable (a 10^5-case DOE): a table keeps
// at most `cells_per_table` cells, all tables of a page together at most `cells_per_page`
// (each table's share shrunk in proportion), never fewer than `least_rows` rows. The kept
// rows are evenly spaced over the file, the first and the last kept (SampleRowIndices); a
// grid (surface.csv: its first two columns; cells.csv: its i and j) keeps every s-th value
// of each axis instead, so that it stays a grid (SampleGridRowIndices). A sampled table
// carries its rows' numbers in the file and the page says so beside each view drawn from it.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace clutchopt {

struct ReportPageLimits {
  std::size_t cells_per_table = 40000;
  std::size_t cells_per_page = 120000;
  std::size_t least_rows = 50;
};

/// `kept` row indices of a table of `rows` rows, evenly spaced, the first and the last
/// included, increasing; all rows when rows <= kept. kept == 1 keeps the first row only.
std::vector<std::size_t> SampleRowIndices(std::size_t rows, std::size_t kept);

/// The rows of a grid to keep: `x_rank[r]`, `y_rank[r]` are row r's positions on the two
/// axes (0, 1, ... in axis order). Keeps the rows whose x and y ranks are both multiples of
/// the least step s >= 1 with ceil(nx / s) * ceil(ny / s) <= kept (all rows when the grid
/// has at most `kept` points), in file order.
std::vector<std::size_t> SampleGridRowIndices(const std::vector<std::size_t>& x_rank,
                                              const std::vector<std::size_t>& y_rank, std::size_t kept);

/// How many rows each table keeps, given each table's (rows, columns), under `limits`.
std::vector<std::size_t> RowsKeptPerTable(const std::vector<std::pair<std::size_t, std::size_t>>& shapes,
                                          const ReportPageLimits& limits);

/// True when `text` is a number by JSON's grammar (-?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?).
bool IsJsonNumber(const std::string& text);

/// `text` as a JSON string literal safe inside an HTML <script> block: quotes, backslashes
/// and control characters escaped, '<' written as \u003c (so "</script>" and "<!--" cannot
/// occur), bytes that are not valid UTF-8 replaced by U+FFFD.
std::string JsonStringForScript(const std::string& text);

/// A CSV cell as JSON: the cell itself when it is a JSON number, null when it is empty,
/// else JsonStringForScript(cell).
std::string CsvCellJson(const std::string& cell);

/// Valid JSON text made safe inside an HTML <script> block: every '<' (which JSON allows only
/// inside strings) written as \u003c. The value is unchanged.
std::string JsonForScript(const std::string& json);

/// Valid JSON text without the whitespace between its tokens: every token as written (a
/// number keeps its digits; strings, with their spaces and escapes, are untouched).
std::string JsonWithoutLayout(const std::string& json);

/// `text` with & < > " ' written as HTML character references.
std::string HtmlEscape(const std::string& text);

/// The exit status `clutchopt run` gives a study with this summary.json text (the rule of
/// studies/cli/command_run.cpp): 3 when a case failed ("failed_cases" > 0) or a requirement was
/// not met ("requirements_not_met" not empty), else 0.
int StudyExitStatus(const std::string& summary_json);

/// The page of the study output folder `folder` (its summary.json, CSVs and file list).
/// Throws InputError when `folder` has no summary.json of a study ("kind": "study").
std::string ReportPageHtml(const std::filesystem::path& folder, const ReportPageLimits& limits = {});

/// ReportPageHtml(folder) of a folder clutchopt wrote: InputError when `folder` is not
/// clutchopt's output (no marker, studies/io/output_directory.hpp) or has no study summary.
/// Nothing is written.
std::string ReportPageOfOutput(const std::filesystem::path& folder, const ReportPageLimits& limits = {});

/// The files `clutchopt page FOLDER` writes: (folder/index.html, ReportPageOfOutput(folder)),
/// and before it the folder's marker with index.html added to its list of entries
/// (studies/io/output_marker.hpp) when it has a list without it. Throws InputError when the
/// marker has a list and an index.html it does not list exists (a file clutchopt did not
/// write is not replaced), and as ReportPageOfOutput. Nothing is written.
std::vector<std::pair<std::filesystem::path, std::string>> ReportPageFilesOfOutput(const std::filesystem::path& folder,
                                                                                   const ReportPageLimits& limits = {});

/// ": no such folder", ": is a file, not a folder" or ": is not a folder (...)" for a path
/// that is not a folder (a link to a folder is one), to follow the path in a message.
std::string NotAFolder(const std::filesystem::path& path);

/// Writes ReportPageFilesOfOutput(folder) atomically (hidden files in the folder renamed onto
/// index.html and the marker). Throws InputError when `folder` is not clutchopt's output or
/// has no study summary.
void WriteReportPage(const std::filesystem::path& folder, const ReportPageLimits& limits = {});

/// Writes `text` as `target` atomically: into the hidden file `.NAME.partial-PID` beside it,
/// then renamed onto it (a reader sees the old file or the new one, never a part). Throws
/// InputError when the folder is not writable.
void WriteTextFileAtomically(const std::filesystem::path& target, const std::string& text);

/// Writes each (target, text) as WriteTextFileAtomically does, all or none as far as a file
/// system allows: every hidden file is written first, and only when all are written are they
/// renamed onto their targets, one after the other. A file that cannot be written removes
/// the hidden files written so far (no target touched; InputError). A rename failing after
/// others succeeded (the targets' folders changed meanwhile) leaves those replaced and is
/// reported (InputError naming the target).
void WriteTextFilesAtomically(const std::vector<std::pair<std::filesystem::path, std::string>>& files);

}  // namespace clutchopt
