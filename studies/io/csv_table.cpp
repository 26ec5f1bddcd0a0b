#include "studies/io/csv_table.hpp"

#include <sstream>

namespace clutchopt {

void ForEachCsvRecord(std::istream& in, const std::function<void(std::vector<std::string>& record)>& visit) {
  std::vector<std::string> record;
  std::string field;
  bool quoted = false;      // inside a quoted field
  bool line_empty = true;   // nothing but the line break seen on this line
  auto end_record = [&] {
    if (!line_empty) {
      record.push_back(field);
      visit(record);
    }
    record.clear();
    field.clear();
    line_empty = true;
  };
  std::streambuf* buffer = in.rdbuf();
  using Traits = std::char_traits<char>;
  for (int next = buffer ? buffer->sbumpc() : Traits::eof(); next != Traits::eof(); next = buffer->sbumpc()) {
    const char c = Traits::to_char_type(next);
    if (quoted) {
      if (c == '"' && buffer->sgetc() == '"') {
        field += '"';
        buffer->sbumpc();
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
