#include "fit/force_travel_data.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace clutchopt::fit {
namespace {

std::string Trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return "";
  const auto end = s.find_last_not_of(" \t\r\n");
  return s.substr(begin, end - begin + 1);
}

std::string Unquote(const std::string& s) {
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') return s.substr(1, s.size() - 2);
  return s;
}

std::vector<std::string> SplitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    if (c == ',' && !quoted) {
      cells.push_back(Unquote(Trim(cell)));
      cell.clear();
    } else {
      cell += c;
    }
  }
  cells.push_back(Unquote(Trim(cell)));
  return cells;
}

std::string Where(const std::string& file, long line) { return file + ":" + std::to_string(line) + ": "; }

/// Unit factor to SI from the suffix after the last '_' of a column name.
double UnitFactor(const std::string& file, long line, const std::string& option, const std::string& name,
                  bool travel) {
  const auto underscore = name.rfind('_');
  const std::string suffix = underscore == std::string::npos ? "" : name.substr(underscore + 1);
  if (travel) {
    if (suffix == "m") return 1.0;
    if (suffix == "mm") return 1e-3;
  } else {
    if (suffix == "N") return 1.0;
    if (suffix == "kN") return 1e3;
  }
  throw DataError(Where(file, line) + option + " column '" + name + "': no unit suffix I know; expected a name ending in " +
                  (travel ? "_m or _mm (e.g. travel_mm)" : "_N or _kN (e.g. force_N)"));
}

}  // namespace

ForceTravelData ParseForceTravelCsv(const std::string& text, const std::string& file, const CsvColumns& columns) {
  ForceTravelData data;
  data.file = file;
  data.travel_column = columns.travel;
  data.force_column = columns.force;
  std::istringstream in(text);
  std::string raw;
  long line = 0;
  std::vector<std::string> header;
  long header_line = 0;
  while (std::getline(in, raw)) {
    ++line;
    const std::string trimmed = Trim(raw);
    if (trimmed.empty() || trimmed.front() == '#') continue;
    header = SplitCells(trimmed);
    header_line = line;
    break;
  }
  if (header.empty()) throw DataError(file + ": no header line; expected a CSV header such as travel_mm,force_N");
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i].empty())
      throw DataError(Where(file, header_line) + "column " + std::to_string(i + 1) + ": empty column name");
    for (std::size_t j = 0; j < i; ++j)
      if (header[i] == header[j])
        throw DataError(Where(file, header_line) + "column '" + header[i] + "': duplicate header (columns " +
                        std::to_string(j + 1) + " and " + std::to_string(i + 1) + ")");
  }
  std::string names;
  for (const auto& h : header) names += (names.empty() ? "" : ", ") + h;
  auto find = [&](const std::string& option, const std::string& name) -> long {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end())
      throw DataError(Where(file, header_line) + option + " column '" + name + "': no such column; columns are: " + names);
    return static_cast<long>(it - header.begin());
  };
  const long travel_index = find("travel", columns.travel);
  const long force_index = find("force", columns.force);
  const double travel_factor = UnitFactor(file, header_line, "travel", columns.travel, true);
  const double force_factor = UnitFactor(file, header_line, "force", columns.force, false);
  const long direction_index = columns.direction.empty() ? -1 : find("direction", columns.direction);
  const long weight_index = columns.weight.empty() ? -1 : find("weight", columns.weight);

  std::vector<int> direction;  // +1 loading, -1 unloading (when a column is given)
  while (std::getline(in, raw)) {
    ++line;
    const std::string trimmed = Trim(raw);
    if (trimmed.empty() || trimmed.front() == '#') continue;
    const auto cells = SplitCells(trimmed);
    if (cells.size() != header.size())
      throw DataError(Where(file, line) + "row has " + std::to_string(cells.size()) + " cells; expected " +
                      std::to_string(header.size()) + " as in the header (" + names + ")");
    auto number = [&](long index, const std::string& what) {
      const std::string& cell = cells[static_cast<std::size_t>(index)];
      char* end = nullptr;
      const double value = std::strtod(cell.c_str(), &end);
      if (cell.empty() || end != cell.c_str() + cell.size())
        throw DataError(Where(file, line) + "column '" + header[static_cast<std::size_t>(index)] + "': '" + cell +
                        "' is not a number; expected a finite " + what);
      if (!std::isfinite(value))
        throw DataError(Where(file, line) + "column '" + header[static_cast<std::size_t>(index)] + "': '" + cell +
                        "' is not finite; expected a finite " + what);
      return value;
    };
    data.travel_m.push_back(number(travel_index, "travel") * travel_factor);
    data.force_N.push_back(number(force_index, "force") * force_factor);
    if (weight_index >= 0) {
      const double w = number(weight_index, "weight");
      if (!(w > 0.0))
        throw DataError(Where(file, line) + "column '" + columns.weight + "': weight " + cells[static_cast<std::size_t>(weight_index)] +
                        " is not positive; expected a weight > 0");
      data.weight.push_back(w);
    } else {
      data.weight.push_back(1.0);
    }
    if (direction_index >= 0) {
      std::string d = cells[static_cast<std::size_t>(direction_index)];
      std::transform(d.begin(), d.end(), d.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      if (d == "loading" || d == "load" || d == "up" || d == "+1" || d == "1") {
        direction.push_back(1);
      } else if (d == "unloading" || d == "unload" || d == "down" || d == "-1") {
        direction.push_back(-1);
      } else {
        throw DataError(Where(file, line) + "column '" + columns.direction + "': '" + cells[static_cast<std::size_t>(direction_index)] +
                        "' is not a direction; expected loading, unloading, load, unload, up, down, +1 or -1");
      }
    }
    data.line.push_back(line);
  }
  if (data.size() == 0) throw DataError(Where(file, header_line) + "no data rows after the header");

  data.branch.resize(data.size(), Branch::kLoading);
  if (direction_index >= 0) {
    for (std::size_t i = 0; i < data.size(); ++i) data.branch[i] = direction[i] > 0 ? Branch::kLoading : Branch::kUnloading;
  } else {
    // Loading up to (and including) the first point of largest travel, unloading after.
    const auto peak = static_cast<std::size_t>(std::max_element(data.travel_m.begin(), data.travel_m.end()) - data.travel_m.begin());
    for (std::size_t i = peak + 1; i < data.size(); ++i) data.branch[i] = Branch::kUnloading;
  }
  const auto [low, high] = std::minmax_element(data.travel_m.begin(), data.travel_m.end());
  if (!(*high > *low))
    throw DataError(Where(file, data.line.front()) + "column '" + columns.travel +
                    "': every travel is the same; expected a travel range > 0");
  return data;
}

BranchSelection ParseBranchSelection(const std::string& text) {
  if (text == "loading") return BranchSelection::kLoading;
  if (text == "unloading") return BranchSelection::kUnloading;
  if (text == "all") return BranchSelection::kAll;
  throw std::invalid_argument("branch '" + text + "': expected loading, unloading or all");
}

const char* ToString(BranchSelection selection) {
  switch (selection) {
    case BranchSelection::kLoading: return "loading";
    case BranchSelection::kUnloading: return "unloading";
    case BranchSelection::kAll: return "all";
  }
  return "?";
}

ForceTravelData SelectBranch(const ForceTravelData& data, BranchSelection selection) {
  ForceTravelData out;
  out.file = data.file;
  out.travel_column = data.travel_column;
  out.force_column = data.force_column;
  for (std::size_t i = 0; i < data.size(); ++i) {
    const bool keep = selection == BranchSelection::kAll ||
                      (selection == BranchSelection::kLoading) == (data.branch[i] == Branch::kLoading);
    if (!keep) continue;
    out.travel_m.push_back(data.travel_m[i]);
    out.force_N.push_back(data.force_N[i]);
    out.weight.push_back(data.weight[i]);
    out.branch.push_back(data.branch[i]);
    out.line.push_back(data.line[i]);
  }
  return out;
}

}  // namespace clutchopt::fit
