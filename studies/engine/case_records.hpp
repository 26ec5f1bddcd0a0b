// Small helpers for writing a many-case kind's products from the engine's records: the
// records in id order, cases.csv, CSV cells, the layout of multi-panel plots.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <ostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "studies/engine/case_section.hpp"
#include "studies/io/text.hpp"

namespace clutchopt {

/// Records ordered by id (the engine hands them so; a test loop may not).
inline std::vector<const engine::CaseRecord*> OrderedRecords(const std::vector<engine::CaseRecord>& records) {
  std::vector<const engine::CaseRecord*> ordered;
  for (const auto& r : records) ordered.push_back(&r);
  std::stable_sort(ordered.begin(), ordered.end(), [](const auto* a, const auto* b) { return a->id < b->id; });
  return ordered;
}

/// A done record with one value per input and output column.
inline bool RecordUsable(const engine::CaseRecord& r, std::size_t inputs, std::size_t outputs) {
  return r.done && r.outputs.size() == outputs && r.inputs.size() == inputs;
}

/// The header line of cases.csv: case_id, the inputs, the outputs, status, error.
inline void WriteCasesCsvHeader(std::ostream& csv, const std::vector<std::string>& input_columns,
                                const std::vector<std::string>& output_columns) {
  csv << "case_id";
  for (const auto& column : input_columns) csv << ',' << column;
  for (const auto& column : output_columns) csv << ',' << column;
  csv << ",status,error\n";
}

/// One line of cases.csv: the record's id, inputs, outputs (empty for a failed case),
/// status and error.
inline void WriteCasesCsvRow(std::ostream& csv, std::size_t inputs, std::size_t outputs, const engine::CaseRecord& r) {
  csv << r.id;
  for (std::size_t f = 0; f < inputs; ++f) csv << ',' << (f < r.inputs.size() ? FormatNumber(r.inputs[f]) : "");
  const bool usable = RecordUsable(r, inputs, outputs);
  for (std::size_t o = 0; o < outputs; ++o) csv << ',' << (usable ? FormatNumber(r.outputs[o]) : "");
  csv << ',' << (usable ? "done" : "failed") << ',';
  if (!usable) csv << CsvQuotedLine(r.error.empty() ? "outputs missing" : r.error);
  csv << '\n';
}

/// cases.csv: case_id, the inputs, the outputs (empty for a failed case), status, error;
/// one row per record in the given order.
inline std::string CasesCsv(const std::vector<std::string>& input_columns, const std::vector<std::string>& output_columns,
                            const std::vector<const engine::CaseRecord*>& ordered) {
  std::ostringstream csv;
  WriteCasesCsvHeader(csv, input_columns, output_columns);
  for (const auto* r : ordered) WriteCasesCsvRow(csv, input_columns.size(), output_columns.size(), *r);
  return csv.str();
}

/// Most rows of a streaming kind's cases.csv ([[montecarlo]]): above it the table is only in
/// the study's cases.sqlite (a 10^6-case cases.csv is about 400 MB of text repeating the
/// database) and CasesCsvExportNote tells how to export it.
inline constexpr std::int64_t kMaxCasesCsvRows = 100000;

/// The note written instead of cases.csv above `max_rows` (kMaxCasesCsvRows): why, and the one-line
/// export from cases.sqlite (one folder up from the section's) with the sqlite3 tool.
inline std::string CasesCsvExportNote(const std::string& section, std::int64_t cases, std::int64_t max_rows,
                                      const std::vector<std::string>& input_columns,
                                      const std::vector<std::string>& output_columns) {
  std::string columns = "case_id";
  const auto quoted = [](const std::string& name) {
    std::string q = "\"";
    for (char c : name) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  for (const auto* list : {&input_columns, &output_columns})
    for (const auto& column : *list) columns += ", " + quoted(column);
  columns += ", status, error";
  std::string literal = "'";
  for (char c : section) literal += c == '\'' ? std::string("''") : std::string(1, c);
  literal += "'";
  std::string sql = "SELECT " + columns + " FROM cases WHERE section = " + literal + " ORDER BY case_id";
  // In a shell's single quotes a ' is written '\''.
  std::string shell = "'";
  for (char c : sql) shell += c == '\'' ? std::string("'\\''") : std::string(1, c);
  shell += "'";
  return "cases.csv is not written for more than " + std::to_string(max_rows) + " cases (this section has " +
         std::to_string(cases) + "): the table would repeat the study's case database, cases.sqlite (one folder up),\n"
         "which holds every case (its inputs, outputs, status and error). Export it from this folder with\n\n"
         "  sqlite3 -header -csv ../cases.sqlite " + shell + " > cases.csv\n\n"
         "(sqlite3 writes numbers with up to 15 significant digits and leaves a failed case's outputs empty;\n"
         "clutchopt's own cases.csv writes the shortest text that reads back to the same double).\n";
}

/// A CSV cell: the number, or empty when it is not finite.
inline std::string CsvCell(double v) { return std::isfinite(v) ? FormatNumber(v) : std::string(); }

/// Rows and columns of a multiplot with `panels` panels, about square.
inline std::pair<int, int> PanelLayout(std::size_t panels) {
  const int columns = std::max(1, static_cast<int>(std::ceil(std::sqrt(double(panels)))));
  const int rows = std::max(1, static_cast<int>((panels + static_cast<std::size_t>(columns) - 1) / static_cast<std::size_t>(columns)));
  return {rows, columns};
}

}  // namespace clutchopt
