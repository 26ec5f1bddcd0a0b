// Small helpers for writing a many-case kind's products from the engine's records: the
// records in id order, cases.csv, CSV cells, the layout of multi-panel plots.
#pragma once

#include <algorithm>
#include <cmath>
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

/// cases.csv: case_id, the inputs, the outputs (empty for a failed case), status, error;
/// one row per record in the given order.
inline std::string CasesCsv(const std::vector<std::string>& input_columns, const std::vector<std::string>& output_columns,
                            const std::vector<const engine::CaseRecord*>& ordered) {
  std::ostringstream csv;
  csv << "case_id";
  for (const auto& column : input_columns) csv << ',' << column;
  for (const auto& column : output_columns) csv << ',' << column;
  csv << ",status,error\n";
  for (const auto* r : ordered) {
    csv << r->id;
    for (std::size_t f = 0; f < input_columns.size(); ++f) csv << ',' << (f < r->inputs.size() ? FormatNumber(r->inputs[f]) : "");
    const bool usable = RecordUsable(*r, input_columns.size(), output_columns.size());
    for (std::size_t o = 0; o < output_columns.size(); ++o) csv << ',' << (usable ? FormatNumber(r->outputs[o]) : "");
    csv << ',' << (usable ? "done" : "failed") << ',';
    if (!usable) csv << CsvQuotedLine(r->error.empty() ? "outputs missing" : r->error);
    csv << '\n';
  }
  return csv.str();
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
