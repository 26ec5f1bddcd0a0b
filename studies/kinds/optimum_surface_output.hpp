// The products of an [[optimum_surface]] section (studies/kinds/optimum_surface_section.hpp),
// written from the cell records of the study engine:
//   cells.csv      one row per cell: axes, status (optimal / feasible, not converged /
//                  infeasible / failed), objective, every design variable, largest scaled
//                  violation, tightest margin and active flag of every constraint, variables
//                  at a bound, the active set in words and its number, which start and solver won;
//   optimum.gp/.png/.svg              the objective over the grid, each cell labelled with its
//                  value; infeasible cells grey with a cross and "infeasible", failed cells black;
//   active_constraints.gp/.png/.svg   which constraints and bounds are active, one colour and
//                  letter per distinct active set (the key spells each set out);
//   summary.json   counts (cells, optimal, not converged, infeasible, failed), the best and
//                  worst feasible cells, every active set with its cells, warm-start statistics.
#pragma once

#include <vector>

#include "studies/engine/case_section.hpp"
#include "studies/io/json_fwd.hpp"
#include "studies/kinds/optimum_surface_section.hpp"
#include "studies/io/output_directory.hpp"
#include "studies/io/parameter_file.hpp"
#include "studies/kinds/section_kind.hpp"

namespace clutchopt {

/// Counts over the cells.
struct OptimumSurfaceCounts {
  std::int64_t cells = 0, optimal = 0, not_converged = 0, infeasible = 0, failed = 0;
};
OptimumSurfaceCounts CountCells(const OptimumSurfaceSpec& spec, const OptimumSurfaceLayout& layout,
                                const std::vector<engine::CaseRecord>& records_by_id);

/// The active set of a done cell in words: the active constraint groups, then the variables
/// at a bound ("lever.slider_arm at upper"), in spec order; empty when none is active.
std::vector<std::string> ActiveSet(const OptimumSurfaceSpec& spec, const OptimumSurfaceLayout& layout,
                                   const engine::CaseRecord& record);

/// Writes the products under `folder` + "/" and returns the section's summary.
Json WriteOptimumSurfaceProducts(const OptimumSurfaceSpec& spec, const ResolvedParameters& params,
                                 const std::vector<engine::CaseRecord>& records_by_id, const OutputDirectory& out,
                                 const std::string& folder);

/// The study runner's entry for [[optimum_surface]]: check, cells, products.
StudySectionKind OptimumSurfaceSectionKind();

}  // namespace clutchopt
