#include "fit/force_travel_data.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "model/plain_text.hpp"  // Trim, EscapedForMessage

namespace clutchopt::fit {
namespace {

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

std::string Format(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

/// A name as it can be read in a message: bytes outside printable ASCII as \xNN, so that
/// two names that look the same on a terminal (a byte-order mark, a no-break space) do not.
std::string Visible(const std::string& name) {
  // A short excerpt: a cell can be a megabyte of garbage, and the message one line.
  constexpr std::size_t kShown = 40;
  if (name.size() > kShown) return EscapedForMessage(name.substr(0, kShown)) + "... (" + std::to_string(name.size()) + " bytes)";
  return EscapedForMessage(name);
}

/// A plain decimal number, the whole cell: [+-] digits [. digits] [(e|E) [+-] digits], at
/// least one digit before the exponent. No hex (0x10), no inf/nan, no spaces. Hand-written
/// because std::from_chars accepts "inf" and "nan" and refuses a leading '+'; the
/// conversion itself is std::from_chars (exact, locale-independent).
bool IsPlainDecimal(const std::string& cell) {
  std::size_t i = 0;
  const std::size_t n = cell.size();
  auto digits = [&] {
    const std::size_t start = i;
    while (i < n && cell[i] >= '0' && cell[i] <= '9') ++i;
    return i - start;
  };
  if (i < n && (cell[i] == '+' || cell[i] == '-')) ++i;
  std::size_t mantissa = digits();
  if (i < n && cell[i] == '.') {
    ++i;
    mantissa += digits();
  }
  if (mantissa == 0) return false;
  if (i < n && (cell[i] == 'e' || cell[i] == 'E')) {
    ++i;
    if (i < n && (cell[i] == '+' || cell[i] == '-')) ++i;
    if (digits() == 0) return false;
  }
  return i == n;
}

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

/// Empty when the travel rises to its peak and falls after it (within kStrokeTolerance of
/// the travel range), else the message why the order of the rows cannot give the branches.
std::string BranchesFromOrder(const ForceTravelData& data, std::size_t peak, const std::string& column) {
  const auto [low, high] = std::minmax_element(data.travel_m.begin(), data.travel_m.end());
  const double tolerance = kStrokeTolerance * (*high - *low);
  auto refuse = [&](std::size_t turn, std::size_t at, const char* what) {
    return Where(data.file, data.line[at]) + "column '" + Visible(column) + "': travel " + Format(data.travel_m[at] * 1e3) + " mm " +
           what + " " + Format(data.travel_m[turn] * 1e3) + " mm at line " + std::to_string(data.line[turn]) +
           ": without a direction column the branches come from the order of the rows (loading up to the largest travel, "
           "unloading after it), and these rows are not one stroke out and one back (unsorted, or several cycles); "
           "allowed: give a direction column (--direction), fit every point (--branch all), or sort the rows by travel";
  };
  std::size_t extreme = 0;  // running maximum on the way out
  for (std::size_t i = 1; i <= peak; ++i) {
    if (data.travel_m[i] > data.travel_m[extreme]) extreme = i;
    if (data.travel_m[i] < data.travel_m[extreme] - tolerance) return refuse(extreme, i, "before the largest travel falls below");
  }
  extreme = peak;  // running minimum on the way back
  for (std::size_t i = peak + 1; i < data.size(); ++i) {
    if (data.travel_m[i] < data.travel_m[extreme]) extreme = i;
    if (data.travel_m[i] > data.travel_m[extreme] + tolerance) return refuse(extreme, i, "after the largest travel rises above");
  }
  return "";
}

}  // namespace

namespace {

// A data line is a few numbers; a longer one is not data (and echoing it would flood the
// message), so it is refused with its length only.
void CheckLineLength(const std::string& raw, const std::string& file, long line) {
  if (raw.size() > kMaximumLineBytes)
    throw DataError(Where(file, line) + "a line of " + std::to_string(raw.size()) + " bytes; allowed at most " +
                    std::to_string(kMaximumLineBytes) + " bytes (a row of a few numbers)");
}

// DataError unless every force is >= 0 N within kNegativeForceFraction of the largest one:
// a diaphragm presses, it does not pull (negative clamp forces were fitted as "converged").
// Named in the column's unit (`factor` to N).
void CheckForceSign(const ForceTravelData& data, const std::string& column, const std::string& unit, double factor) {
  const auto peak = std::max_element(data.force_N.begin(), data.force_N.end());
  const double lowest_allowed = *peak > 0.0 ? -kNegativeForceFraction * *peak : 0.0;
  for (std::size_t i = 0; i < data.size(); ++i) {
    if (data.force_N[i] >= lowest_allowed) continue;
    const std::string allowed =
        *peak > 0.0 ? "forces >= -" + Format(kNegativeForceFraction * 100.0) + " % of the file's largest force (>= " +
                          Format(lowest_allowed / factor) + " " + unit + " here; the largest is " + Format(*peak / factor) + " " +
                          unit + " at line " + std::to_string(data.line[static_cast<std::size_t>(peak - data.force_N.begin())]) + ")"
                    : "forces >= 0 " + unit + " (no force of the file is above 0 " + unit + ")";
    throw DataError(Where(data.file, data.line[i]) + "column '" + column + "': force " + Format(data.force_N[i] / factor) + " " +
                    unit + " is physically impossible; allowed: " + allowed +
                    ": a diaphragm's force is >= 0 N, a small negative reading near zero travel is sensor offset or noise");
  }
}

}  // namespace

ForceTravelData ParseForceTravelCsv(const std::string& text, const std::string& file, const CsvColumns& columns) {
  ForceTravelData data;
  data.file = file;
  data.travel_column = columns.travel;
  data.force_column = columns.force;
  // A UTF-8 byte-order mark (spreadsheet exports) is not part of the first column's name.
  constexpr std::string_view kByteOrderMark = "\xEF\xBB\xBF";
  std::istringstream in(std::string_view(text).starts_with(kByteOrderMark) ? text.substr(kByteOrderMark.size()) : text);
  std::string raw;
  long line = 0;
  std::vector<std::string> header;
  long header_line = 0;
  while (std::getline(in, raw)) {
    ++line;
    CheckLineLength(raw, file, line);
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
  for (const auto& h : header) names += (names.empty() ? "" : ", ") + Visible(h);
  auto find = [&](const std::string& option, const std::string& name) -> long {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end())
      throw DataError(Where(file, header_line) + option + " column '" + Visible(name) + "': no such column; columns are: " + names);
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
    CheckLineLength(raw, file, line);
    const std::string trimmed = Trim(raw);
    if (trimmed.empty() || trimmed.front() == '#') continue;
    const auto cells = SplitCells(trimmed);
    if (cells.size() != header.size())
      throw DataError(Where(file, line) + "row has " + std::to_string(cells.size()) + " cells; expected " +
                      std::to_string(header.size()) + " as in the header (" + names + ")");
    auto number = [&](long index, const std::string& what) {
      const std::string& cell = cells[static_cast<std::size_t>(index)];
      // Built only for a message (per cell it cost more than the number itself).
      auto where = [&] { return Where(file, line) + "column '" + Visible(header[static_cast<std::size_t>(index)]) + "': '" + Visible(cell) + "' "; };
      if (!IsPlainDecimal(cell)) {
        // "inf", "-Infinity", "nan", "NaN(1)": what strtod reads as not finite; anything else
        // (a word, an ESC or NUL byte) is no number at all.
        std::string word = cell.substr(!cell.empty() && (cell.front() == '+' || cell.front() == '-') ? 1 : 0);
        for (char& c : word) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        const bool infinite_or_nan =
            word == "inf" || word == "infinity" || word == "nan" || (word.starts_with("nan(") && word.ends_with(")"));
        throw DataError(where() + (infinite_or_nan ? "is not finite" : "is not a number") + "; expected a finite " + what +
                        " as a plain decimal number (e.g. 12.5 or -1.25e3; no hex, inf, nan or spaces)");
      }
      double value = 0.0;
      const char* first = cell.data() + (cell.front() == '+' ? 1 : 0);
      const auto [end, error] = std::from_chars(first, cell.data() + cell.size(), value);
      if (error != std::errc() || end != cell.data() + cell.size() || !std::isfinite(value))
        throw DataError(where() + "is outside the range of double precision (about 1e-308..1e308 in magnitude); expected a finite " + what);
      return value;
    };
    // Physical ranges [SI]: a travel in [0, 1 m], a force within ±1e8 N, a weight in (0, 1e12].
    auto bounded = [&](long index, const std::string& what, double factor, double low_si, double high_si, const char* unit) {
      const double value = number(index, what);
      if (!(value * factor >= low_si && value * factor <= high_si))
        throw DataError(Where(file, line) + "column '" + Visible(header[static_cast<std::size_t>(index)]) + "': " + what + " " +
                        cells[static_cast<std::size_t>(index)] + " is outside the allowed range " + Format(low_si / factor) +
                        ".." + Format(high_si / factor) + (unit[0] ? " " : "") + unit);
      return value * factor;
    };
    const std::string travel_unit = travel_factor == 1.0 ? "m" : "mm";
    const std::string force_unit = force_factor == 1.0 ? "N" : "kN";
    data.travel_m.push_back(bounded(travel_index, "travel", travel_factor, 0.0, kMaximumTravel_m, travel_unit.c_str()));
    data.force_N.push_back(bounded(force_index, "force", force_factor, -kMaximumForce_N, kMaximumForce_N, force_unit.c_str()));
    if (weight_index >= 0) {
      const double w = number(weight_index, "weight");
      if (!(w > 0.0 && w <= kMaximumWeight))
        throw DataError(Where(file, line) + "column '" + Visible(columns.weight) + "': weight " + cells[static_cast<std::size_t>(weight_index)] +
                        " is outside the allowed range (0, " + Format(kMaximumWeight) + "]; expected a weight > 0");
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
  CheckForceSign(data, Visible(columns.force), force_factor == 1.0 ? "N" : "kN", force_factor);

  data.branch.resize(data.size(), Branch::kLoading);
  if (direction_index >= 0) {
    for (std::size_t i = 0; i < data.size(); ++i) data.branch[i] = direction[i] > 0 ? Branch::kLoading : Branch::kUnloading;
  } else {
    // Loading up to (and including) the first point of largest travel, unloading after,
    // provided the rows are one stroke out and at most one stroke back (BranchesFromOrder).
    const auto peak = static_cast<std::size_t>(std::max_element(data.travel_m.begin(), data.travel_m.end()) - data.travel_m.begin());
    for (std::size_t i = peak + 1; i < data.size(); ++i) data.branch[i] = Branch::kUnloading;
    data.branch_problem = BranchesFromOrder(data, peak, columns.travel);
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
  throw std::invalid_argument("'" + text + "': expected loading, unloading or all");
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
  if (selection != BranchSelection::kAll && !data.branch_problem.empty()) throw DataError(data.branch_problem);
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
