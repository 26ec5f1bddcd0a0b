#include "studies/io/csv_table.hpp"

namespace clutchopt {

CsvTable ParseCsvTable(const std::string& text) {
  std::vector<std::vector<std::string>> records;
  std::vector<std::string> record;
  std::string field;
  bool quoted = false;      // inside a quoted field
  bool line_empty = true;   // nothing but the line break seen on this line
  auto end_record = [&] {
    if (!line_empty) {
      record.push_back(field);
      records.push_back(std::move(record));
    }
    record.clear();
    field.clear();
    line_empty = true;
  };
  for (std::size_t k = 0; k < text.size(); ++k) {
    const char c = text[k];
    if (quoted) {
      if (c == '"' && k + 1 < text.size() && text[k + 1] == '"') {
        field += '"';
        ++k;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
      continue;
    }
    if (c == '\r') continue;
    if (c == '\n') {
      end_record();
      continue;
    }
    line_empty = false;
    if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      record.push_back(field);
      field.clear();
    } else {
      field += c;
    }
  }
  end_record();
  CsvTable table;
  if (records.empty()) return table;
  table.columns = std::move(records.front());
  for (std::size_t r = 1; r < records.size(); ++r) {
    records[r].resize(table.columns.size());
    table.rows.push_back(std::move(records[r]));
  }
  return table;
}

}  // namespace clutchopt
