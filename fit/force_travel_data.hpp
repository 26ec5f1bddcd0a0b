// Force-travel test data of a clutch diaphragm: reading a CSV table and splitting it
// into loading and unloading branches (a diaphragm's curve has hysteresis).
//
// Columns are chosen by header name; the unit is the name's suffix after the last '_':
// travel in `m` or `mm` (e.g. travel_mm), force in `N` or `kN` (e.g. force_N). Values are
// converted to SI (m, N). Lines starting with '#' before the header are comments (the
// sample files keep their provenance there). Optional columns: a direction column
// (loading/unloading, load/unload, up/down, +1/-1) and positive weights (dimensionless,
// relative 1/variance). Without a direction column the branches are found from the
// order of the points: loading up to the point of largest travel, unloading after it —
// only when the rows are one stroke out and at most one back (the travel never falls by
// more than kStrokeTolerance of its range below its running maximum before the peak, nor
// rises by more than that above its running minimum after it). Otherwise (unsorted rows,
// several cycles) the order says nothing about the branch, and selecting the loading or
// unloading branch is refused (branch_problem); --branch all still fits every point.
// Cells: plain decimal numbers only, the whole cell (no hex, inf, nan); travel in
// [0, kMaximumTravel_m], |force| <= kMaximumForce_N, weight in (0, kMaximumWeight]. A
// diaphragm's force (clamp or release) is >= 0 N: a row may read below 0 N only by
// sensor offset and noise, at most kNegativeForceFraction of the file's largest force;
// more (or every force <= 0 N) is refused.
// A UTF-8 byte-order mark before the header is skipped.
// Every problem raises DataError with "FILE:LINE: column 'NAME': what; allowed ...".
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace clutchopt::fit {

/// Bad input data; the message names file, line and column.
class DataError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Branch { kLoading, kUnloading };

inline constexpr double kMaximumTravel_m = 1.0;  ///< largest travel a data row may give [m]
inline constexpr double kMaximumForce_N = 1e8;   ///< largest |force| a data row may give [N]
inline constexpr double kMaximumWeight = 1e12;   ///< largest relative weight [1]
inline constexpr double kStrokeTolerance = 0.01; ///< of the travel range: jitter allowed within one stroke [1]
/// Of the file's largest force: how far below 0 N a row's force may read (offset, noise) [1].
inline constexpr double kNegativeForceFraction = 0.1;
inline constexpr std::size_t kMaximumLineBytes = 4096;  ///< longest CSV line accepted [bytes]

struct CsvColumns {
  std::string travel = "travel_mm";  ///< header of the travel column (suffix _m or _mm)
  std::string force = "force_N";     ///< header of the force column (suffix _N or _kN)
  std::string direction;             ///< optional direction column; empty: split automatically
  std::string weight;                ///< optional weight column (> 0); empty: all 1
};

struct ForceTravelData {
  std::string file;                  ///< for messages
  std::vector<double> travel_m;      ///< piston (release) travel [m]
  std::vector<double> force_N;       ///< force [N]
  std::vector<double> weight;        ///< relative weight [1] (> 0)
  std::vector<Branch> branch;        ///< loading or unloading
  std::vector<long> line;            ///< source line of each point (1-based)
  std::string travel_column, force_column;
  /// Without a direction column: why the row order gives no branches (empty when it does).
  std::string branch_problem;

  std::size_t size() const { return travel_m.size(); }
};

/// Parses CSV text read from `file` (the name is used in messages only).
ForceTravelData ParseForceTravelCsv(const std::string& text, const std::string& file, const CsvColumns& columns);

/// Which points a fit uses.
enum class BranchSelection { kLoading, kUnloading, kAll };
BranchSelection ParseBranchSelection(const std::string& text);  ///< "loading", "unloading", "all"; else std::invalid_argument "'TEXT': ..." (the caller names its key)
const char* ToString(BranchSelection selection);

/// The points of one branch (or all), in their original order. DataError (branch_problem)
/// for loading or unloading when the branches could not be told from the row order.
ForceTravelData SelectBranch(const ForceTravelData& data, BranchSelection selection);

}  // namespace clutchopt::fit
