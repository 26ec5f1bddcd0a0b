// The [[optimum_surface]] section of a study file: a surface whose cells are optimisations.
// Over a grid of two axes (model parameters or limits), Problem 1 (the quasi-static sizing
// problem of optimize/quasi_static_design.hpp) is solved for the design variables at every
// cell, each cell warm-started from a neighbouring cell's optimum.
//   [[optimum_surface]]
//   name = "packaging"                       # output sub-folder
//   title = "..."                            # optional plot title
//   diaphragm = "upward"                     # optional, as in [[optimize]]
//   target_normal_force_N = 3000.0           # as in [[optimize]] (unless an axis)
//   travel_points = 41
//   solvers = ["slsqp"]                      # every solver from every start; the best is kept
//   starts, seed, relative_tolerance, feasibility_tolerance, max_evaluations   # as [[optimize]]
//   x = { axis = "variable.lever.spring_pivot_distance.upper", from = 0.08, to = 0.16, points = 12 }
//   y = { axis = "constraint.preload_deflection", from = 0.03, to = 0.09, points = 12 }
//   [optimum_surface.objective]      ... as [optimize.objective]
//   [[optimum_surface.variable]]     ... as [[optimize.variable]]
//   [[optimum_surface.constraint]]   ... as [[optimize.constraint]]
// An axis is one of (values in SI units, the unit of the thing it sets):
//   "PARAMETER"                      a model parameter held at each value ("lever.slider_arm");
//                                    it must not also be a design variable;
//   "variable.PARAMETER.lower"       the lower bound of design variable PARAMETER;
//   "variable.PARAMETER.upper"       its upper bound;
//   "constraint.NAME"                the bound of constraint NAME (its at_least / at_most gives
//                                    the sense; the number written there is replaced by the axis);
//   "target_normal_force_N"          the normal force at the end of the engagement travel.
// The grid is from, from + (to − from)/(points − 1), ..., to on each axis (2-60 points).
//
// Cells are cases of the study engine (studies/engine/): cell (i, j) (i along x, j along y)
// has id j·nx + i. Warm starts make a cell depend on earlier cells, so the cells run in
// rounds, the anti-diagonals i + j = k, k = 0, 1, ...: a cell of round k starts from the
// better (feasible first, then objective) of the optima of cells (i−1, j) and (i, j−1), and
// also from the base design (the variables' `initial`, or the study's parameters); it keeps
// the better result. Its inputs are therefore (x, y, which neighbour, the warm-start design),
// recorded with it, so its result depends only on its inputs: the same for any --jobs, MPI
// ranks or a resumed run (which replays the rounds from the database).
// Products (studies/kinds/optimum_surface_output.hpp): cells.csv, summary.json, optimum.{gp,png,svg}
// (the objective; infeasible cells drawn as such), active_constraints.{gp,png,svg}.
// docs/surface-of-optima.md documents every key.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "optimize/quasi_static_design.hpp"
#include "studies/engine/case_section.hpp"
#include "studies/io/json_fwd.hpp"
#include "studies/io/key_table.hpp"
#include "studies/kinds/optimize_spec.hpp"
#include "studies/io/parameter_file.hpp"

namespace clutchopt {

struct TomlContext;  // studies/io/toml_fields.hpp

/// Most grid points per axis of one [[optimum_surface]] section.
inline constexpr int kMaxOptimumSurfacePoints = 60;

enum class OptimumAxisKind {
  parameter,            ///< a model parameter (not a design variable)
  variable_lower,       ///< a design variable's lower bound
  variable_upper,       ///< a design variable's upper bound
  constraint_bound,     ///< a constraint's bound
  target_normal_force,  ///< QuasiStaticDesignSpec::target_normal_force
};

struct OptimumAxis {
  std::string axis;    ///< as written: "variable.lever.slider_arm.upper"
  std::string column;  ///< CSV column with unit: "variable.lever.slider_arm.upper_m"
  std::string unit;    ///< SI unit of the values
  OptimumAxisKind kind = OptimumAxisKind::parameter;
  std::string parameter;  ///< parameter / variable_*: the full parameter name
  std::size_t index = 0;  ///< variable_*: index into the variables; constraint_bound: into the constraints
  double from = 0.0, to = 1.0;  ///< [unit], from < to
  int points = 2;               ///< [2, kMaxOptimumSurfacePoints]

  /// Grid value k (0 .. points − 1) [unit]; the last is `to` exactly.
  double Value(int k) const;
};

struct OptimumSurfaceSpec {
  std::string name;
  std::string title;
  std::string where;            ///< "file:line: optimum_surface[1]" for messages
  OptimizeSectionSpec problem;  ///< the sizing problem (variables, constraints, objective, solvers)
  OptimumAxis x, y;

  std::int64_t CellCount() const { return std::int64_t(x.points) * y.points; }
  std::int64_t CellId(int i, int j) const { return std::int64_t(j) * x.points + i; }
};

/// The key table of [[optimum_surface]] for the docs (studies/io/key_table.hpp): its own
/// keys, the axis' (`x.`) and Problem 1's (as [[optimize]]'s sizing problem).
std::vector<KeyRow> OptimumSurfaceKeyRows();

/// Reads and checks one [[optimum_surface]] table; throws InputError "FILE:LINE: FIELD: what;
/// allowed ..." (unknown axis, empty range, an axis that is also a variable, a bound range
/// that crosses the variable's other bound, ...). Also builds the problem once at the
/// study's parameters, so that what Problem 1 refuses is refused here.
OptimumSurfaceSpec ReadOptimumSurfaceSpec(const TomlContext& section, const ResolvedParameters& params);

/// Everything that determines the cells (axes, problem, solvers), for signatures and summaries.
Json OptimumSurfaceSpecJson(const OptimumSurfaceSpec& spec);

/// The base model parameters and the problem of cell (x value, y value) [axis units].
struct OptimumSurfaceCellProblem {
  ActuatorParams<double> base;
  optimize::QuasiStaticDesignSpec design;
};
OptimumSurfaceCellProblem CellProblem(const OptimumSurfaceSpec& spec, const ResolvedParameters& params, double x_value,
                                      double y_value);

/// How the columns of a cell record are laid out (the engine's inputs and outputs).
struct OptimumSurfaceLayout {
  std::vector<std::string> input_columns;   ///< x, y, warm_from_1, warm.<variable>...
  std::vector<std::string> output_columns;  ///< see OptimumSurfaceOutput
  std::vector<std::string> variable_columns;  ///< "spring.preload_N", ...
  std::vector<std::string> group_names;       ///< constraint groups (the spec's constraint names)
  std::vector<std::string> group_units;
  std::string objective_column;  ///< "objective_N_m"
  std::string objective_name;    ///< the problem's objective description
  std::string objective_unit;
};
OptimumSurfaceLayout MakeOptimumSurfaceLayout(const OptimumSurfaceSpec& spec, const ResolvedParameters& params);

/// Positions of the outputs of one cell (indices into CaseRecord::outputs).
struct OptimumSurfaceOutput {
  std::size_t variables = 0;  ///< n variable values follow from here
  std::size_t objective = 0;
  std::size_t feasible = 0;   ///< 1 or 0
  std::size_t status = 0;     ///< 0 optimal, 1 feasible but not converged, 2 infeasible
  std::size_t max_violation = 0;  ///< largest scaled violation [1]
  std::size_t margins = 0;    ///< per group: tightest margin [group unit]
  std::size_t active = 0;     ///< per group: 1 when any of its constraints is active
  std::size_t at_bound = 0;   ///< per variable: −1 at lower, +1 at upper, 0 inside
  std::size_t start_used = 0; ///< 0: the base design's start won, 1: the warm start's
  std::size_t solver = 0;     ///< index into the solvers of the winning run
  std::size_t model_evaluations = 0;  ///< of every run of the cell
  std::size_t count = 0;      ///< number of outputs
};
OptimumSurfaceOutput OptimumSurfaceOutputLayout(std::size_t variables, std::size_t groups);

/// Status codes of a cell.
inline constexpr int kCellOptimal = 0;
inline constexpr int kCellNotConverged = 1;
inline constexpr int kCellInfeasible = 2;

/// The cells on the engine. `RunRounds` runs the anti-diagonals in order and sets the warm
/// starts between rounds.
/// The estimated work (section_work.hpp): cells x SolveWork of the sizing problem at
/// travel_points per evaluation (studies/kinds/optimize_common.hpp).
SectionWork EstimateOptimumSurfaceWork(const OptimumSurfaceSpec& spec);

std::unique_ptr<engine::CaseSection> MakeOptimumSurfaceCases(const OptimumSurfaceSpec& spec,
                                                              const ResolvedParameters& params);

}  // namespace clutchopt
