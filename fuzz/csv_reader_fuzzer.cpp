// libFuzzer target: the force-travel CSV reader (fit/force_travel_data.*).
// The input is CSV text, read with the column choices the shipped data and the CLI use
// (plain; with the direction column; with direction and weight; force in kN).
// Accepted data must be consistent: one travel, force, weight, branch and line per point,
// every value finite, every weight positive; selecting a branch keeps that consistency.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "fit/force_travel_data.hpp"
#include "fuzz/fuzz_outcome.hpp"

namespace {

using clutchopt::fit::BranchSelection;
using clutchopt::fit::CsvColumns;
using clutchopt::fit::ForceTravelData;
using clutchopt::fuzzing::Violation;

void CheckConsistent(const ForceTravelData& data) {
  const std::size_t n = data.size();
  if (data.force_N.size() != n || data.weight.size() != n || data.branch.size() != n || data.line.size() != n)
    Violation("columns of different lengths");
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(data.travel_m[k]) || !std::isfinite(data.force_N[k])) Violation("a non-finite value");
    if (!(data.weight[k] > 0.0) || !std::isfinite(data.weight[k])) Violation("a weight that is not positive and finite");
    if (data.line[k] < 1) Violation("a line number below 1");
  }
}

void ReadWith(const std::string& text, const CsvColumns& columns) {
  try {
    const ForceTravelData data = clutchopt::fit::ParseForceTravelCsv(text, "fuzz.csv", columns);
    CheckConsistent(data);
    for (BranchSelection selection : {BranchSelection::kLoading, BranchSelection::kUnloading, BranchSelection::kAll}) {
      try {
        CheckConsistent(clutchopt::fit::SelectBranch(data, selection));
      } catch (const clutchopt::fit::DataError&) {
      }
    }
  } catch (const clutchopt::fit::DataError&) {
  } catch (const std::invalid_argument&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(bytes), size);
  CsvColumns plain;  // travel_mm, force_N, branches split at the largest travel
  ReadWith(text, plain);
  CsvColumns directed = plain;  // the sample diaphragm files' direction column
  directed.direction = "direction";
  ReadWith(text, directed);
  CsvColumns weighted = directed;  // and a weight column
  weighted.weight = "weight";
  ReadWith(text, weighted);
  CsvColumns clamp;  // data/clamp_force.csv: force in kN
  clamp.force = "normal_force_kN";
  ReadWith(text, clamp);
  return 0;
}
