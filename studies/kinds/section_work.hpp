// The work a section of a study asks for, estimated from its spec before the first case of
// the whole study runs (docs/reliability.md#bounded-work). One unit, the model evaluation:
// one quasi-static point = 1, one integrator step = 1 and one sample of a trajectory = 1
// (simulate/work_estimate.hpp), one evaluation of an optimisation problem = the points or
// simulations it computes. An optimisation counts every solver and start at its
// max_evaluations, so the estimate is an upper figure for the solves, not an exact count.
// Each kind's estimate stands beside it (its `estimate` in studies/kinds/section_kind.hpp);
// the runner refuses a section above the limit (StudyOptions::max_work, `--max-work`), and a
// study whose sections sum to more.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

namespace clutchopt {

/// A section's estimated work.
struct SectionWork {
  double model_evaluations = 0.0;  ///< [model evaluations]
  std::string detail;              ///< how it is counted, e.g. "4096 cases x 1001 each"
};

/// The default limit on one section's estimated work, and on the sum over a study's sections
/// [model evaluations]: a few hours of one
/// thread at the 0.6 to 1 µs per estimated evaluation measured on case sections
/// (docs/reliability.md#bounded-work), 30 times the largest shipped study section (3.3e8).
/// Raised with `clutchopt run --max-work N`.
inline constexpr double kDefaultMaxWork = 1e10;

/// Post-processing a section does after its cases, in model evaluations, at the figures
/// measured on the Release build (docs/reliability.md#bounded-work; 2026-12-25, load 1-1.5):
/// - one value of one Sobol bootstrap resample (resampled rows x (d + 2) values x outputs x
///   resamples): 1.1 ns measured, 2 ns under load, counted as 0.002 evaluations;
/// - one pair of NSGA-II individuals in a generation's non-dominated sorting and selection
///   (population² pairs a generation, 2 objectives): 32-50 ns measured at populations 2000 and
///   4000 (about 40 ns at 10 000 in the review's run), counted as 0.025 evaluations per objective.
/// Without them a Sobol section with bootstrap = 10 000 or an NSGA-II front of population
/// 10 000 ran for an hour or more under an estimate of minutes.
inline constexpr double kWorkPerBootstrapValue = 0.002;
inline constexpr double kWorkPerSortedPairPerObjective = 0.025;

/// A count for messages: the integer below 1e6, else three significant digits ("4.1e+07").
inline std::string FormatWorkCount(double count) {
  char text[32];
  if (std::isfinite(count) && std::fabs(count) < 1e6) std::snprintf(text, sizeof text, "%.0f", count);
  else std::snprintf(text, sizeof text, "%.3g", count);
  return text;
}

/// A per-item factor for messages, shortest form ("0.002", "0.05").
inline std::string FormatWorkFactor(double factor) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", factor);
  return text;
}

/// `cases` cases of `per_case` model evaluations each, "N cases x M each".
inline SectionWork CasesWork(double cases, double per_case) {
  return {cases * per_case, FormatWorkCount(cases) + " cases x " + FormatWorkCount(per_case) + " each"};
}

}  // namespace clutchopt
