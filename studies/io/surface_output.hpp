// Writes a computed surface into its output folder: surface.csv (tidy, unit in every
// column name; a blank line between x blocks so gnuplot draws it as a grid),
// summary.json, surface.gp and the heat map with contours as surface.png and .svg.
#pragma once

#include "studies/io/json_fwd.hpp"

#include "studies/io/output_directory.hpp"
#include "analysis/surface.hpp"  // SurfaceColumnName
#include "studies/io/parameter_file.hpp"

namespace clutchopt {

/// Writes the files into `out` (not committed) and returns the summary written.
Json WriteSurface(const SurfaceResult& surface, const ResolvedParameters& params, const OutputDirectory& out,
                            const std::string& prefix = "");

}  // namespace clutchopt
