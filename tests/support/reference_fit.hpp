// The previous FitCurve (one Ceres residual block per point), kept as the reference the
// fast path of fit/fit.cpp is measured against (bench/bench_fit.cpp) and checked against
// (tests/fit/fit_fast_path_test.cpp). Same inputs, same FitResult; no data checks. Not part of
// clutchopt::fit: the target clutchopt_reference_fit (tests/support/CMakeLists.txt).
#pragma once

#include "fit/fit.hpp"

namespace clutchopt::fit {

/// FitCurve as it was before the fast path; see tests/support/reference_fit.cpp.
FitResult ReferenceFitCurve(const ForceTravelData& data, const FitOptions& options);

}  // namespace clutchopt::fit
