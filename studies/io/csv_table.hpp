// Reads the CSV tables clutchopt writes back as text cells, for the report page
// (studies/io/report_page.hpp): a header line, then one row per line; RFC 4180 quoting
// (a field in double quotes may hold commas, line breaks and "" for a quote); blank lines,
// which gnuplot's grid files put between scans, are skipped. The cells stay the exact text
// of the file: the page shows the numbers the run wrote, not a re-formatting of them.
#pragma once

#include <cstddef>
#include <functional>
#include <istream>
#include <string>
#include <vector>

namespace clutchopt {

struct CsvTable {
  std::vector<std::string> columns;           ///< the header's names
  std::vector<std::vector<std::string>> rows;  ///< each row's cells, padded or cut to columns.size()
};

/// Parses `text` (a whole CSV file). An empty text gives a table with no columns.
CsvTable ParseCsvTable(const std::string& text);

/// Reads the records of a CSV file one at a time, by the rules of ParseCsvTable (the header
/// is the first record; rows are not padded): `visit` gets each record's cells, which it may
/// move from. For a file too large to hold as text cells (a 10^5-row cases.csv).
void ForEachCsvRecord(std::istream& in, const std::function<void(std::vector<std::string>& record)>& visit);

/// As ForEachCsvRecord, for the records whose index (0: the header) `wanted` accepts; the
/// others are scanned without building their cells. `wanted` is asked once per record, in
/// order. Returns the number of records in the file (blank lines not counted).
std::size_t ForEachWantedCsvRecord(std::istream& in, const std::function<bool(std::size_t index)>& wanted,
                                   const std::function<void(std::vector<std::string>& record)>& visit);

}  // namespace clutchopt
