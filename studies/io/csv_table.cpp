#include "studies/io/csv_table.hpp"

#include <sstream>

namespace clutchopt {

std::size_t ForEachWantedCsvRecord(std::istream& in, const std::function<bool(std::size_t index)>& wanted,
                                   const std::function<void(std::vector<std::string>& record)>& visit) {
  // By hand rather than a CSV library: the page needs the file's exact cell text and a scan
  // that skips unwanted records without building their cells (a 10^5-row cases.csv is read
  // twice per page), over blocks of the file rather than one virtual call per byte.
  std::vector<std::string> record;
  std::string field;
  std::size_t records = 0;     // records ended so far: the index of the one being read
  bool keep = wanted(0);       // the cells of this record are built
  bool quoted = false;         // inside a quoted field
  bool quote_pending = false;  // a quote inside a quoted field: the end of it, or the first of ""
  bool line_empty = true;      // nothing but the line break seen on this line
  const auto end_record = [&] {
    if (!line_empty) {
      if (keep) {
        record.push_back(field);
        visit(record);
      }
      keep = wanted(++records);
    }
    record.clear();
    field.clear();
    line_empty = true;
  };
  std::vector<char> block(std::size_t{1} << 16);
  while (in) {
    in.read(block.data(), static_cast<std::streamsize>(block.size()));
    const std::streamsize got = in.gcount();
    for (std::streamsize k = 0; k < got; ++k) {
      const char c = block[static_cast<std::size_t>(k)];
      if (quote_pending) {
        quote_pending = false;
        if (c == '"') {  // "" inside quotes: one quote, still quoted
          if (keep) field += '"';
          continue;
        }
        quoted = false;  // the closing quote: c is read outside the quotes
      } else if (quoted) {
        if (c == '"')
          quote_pending = true;
        else if (keep)
          field += c;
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
        if (keep) {
          record.push_back(field);
          field.clear();
        }
      } else if (keep) {
        field += c;
      }
    }
  }
  end_record();
  return records;
}

void ForEachCsvRecord(std::istream& in, const std::function<void(std::vector<std::string>& record)>& visit) {
  ForEachWantedCsvRecord(
      in, [](std::size_t) { return true; }, visit);
}

CsvTable ParseCsvTable(const std::string& text) {
  std::istringstream in(text);
  CsvTable table;
  bool header = true;
  ForEachCsvRecord(in, [&](std::vector<std::string>& record) {
    if (header) {
      table.columns = std::move(record);
      header = false;
      return;
    }
    record.resize(table.columns.size());
    table.rows.push_back(std::move(record));
  });
  return table;
}

}  // namespace clutchopt
