// studies/io/csv_table.hpp: ParseCsvTable on the examples of RFC 4180 section 2 (quoted
// fields holding commas, line breaks and doubled quotes; CRLF line ends), the blank lines
// gnuplot's grid files hold between scans, short and long rows, and an empty text.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "studies/io/csv_table.hpp"

namespace studies_csv_table_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using clutchopt::CsvTable;
using clutchopt::ParseCsvTable;
using Row = std::vector<std::string>;

TEST_CASE("ParseCsvTable reads the RFC 4180 examples", "[csv_table]") {
  // RFC 4180 2.1, 2.2 and 2.3: CRLF line breaks, the last record with or without one, a header.
  const CsvTable crlf = ParseCsvTable("field_name,field_name,field_name\r\naaa,bbb,ccc\r\nzzz,yyy,xxx\r\n");
  CHECK(crlf.columns == Row{"field_name", "field_name", "field_name"});
  CHECK(crlf.rows == std::vector<Row>{{"aaa", "bbb", "ccc"}, {"zzz", "yyy", "xxx"}});
  CHECK(ParseCsvTable("a,b\r\nzzz,yyy").rows == std::vector<Row>{{"zzz", "yyy"}});
  // 2.5 and 2.6: quoted fields, holding a line break and commas.
  CHECK(ParseCsvTable("a,b,c\n\"aaa\",\"b\r\nbb\",\"ccc\"\n\"x,y\",,z\n").rows ==
        std::vector<Row>{{"aaa", "b\r\nbb", "ccc"}, {"x,y", "", "z"}});
  // 2.7: a double quote inside a quoted field is escaped by another one.
  CHECK(ParseCsvTable("a,b,c\n\"aaa\",\"b\"\"bb\",\"ccc\"\n").rows == std::vector<Row>{{"aaa", "b\"bb", "ccc"}});
}

TEST_CASE("ParseCsvTable skips blank lines and pads or cuts rows to the header", "[csv_table]") {
  // A gnuplot grid: blank lines between the x blocks; the cells stay the file's text.
  const CsvTable grid = ParseCsvTable("x_m,y_m,force_N\n0,0,1.50\n0,1,2\n\n1,0,3e2\n1,1,4\n\n");
  CHECK(grid.columns == Row{"x_m", "y_m", "force_N"});
  CHECK(grid.rows == std::vector<Row>{{"0", "0", "1.50"}, {"0", "1", "2"}, {"1", "0", "3e2"}, {"1", "1", "4"}});
  // A short row is padded with empty cells, a long one cut.
  CHECK(ParseCsvTable("a,b,c\n1\n1,2,3,4\n").rows == std::vector<Row>{{"1", "", ""}, {"1", "2", "3"}});
  // A line holding only an empty quoted field is a row, not a blank line.
  CHECK(ParseCsvTable("a\n\"\"\n").rows == std::vector<Row>{{""}});
}

TEST_CASE("ParseCsvTable of an empty text has no columns", "[csv_table]") {
  CHECK(ParseCsvTable("").columns.empty());
  CHECK(ParseCsvTable("").rows.empty());
  CHECK(ParseCsvTable("\n\n\r\n").columns.empty());
  const CsvTable header_only = ParseCsvTable("time_s,force_N\n");
  CHECK(header_only.columns == Row{"time_s", "force_N"});
  CHECK(header_only.rows.empty());
}

}  // namespace studies_csv_table_test
