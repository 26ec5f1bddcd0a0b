// The [[pareto]] section of a study file: the front of two or three objectives of the
// quasi-static design problem (optimize/quasi_static_multi_objective.hpp), or of peak motor
// power and t90 on the closed loop (optimize/closed_loop_multi_objective.hpp: keys
// t90_range_ms and [pareto.co_design], docs/pareto.md), by the
// epsilon-constraint method (optimize/epsilon_constraint.hpp) and NSGA-II
// (optimize/nsga2.hpp), both on the study engine: every solve and every individual is a case.
//   [[pareto]]
//   name = "upward"                         # output sub-folder
//   title = "..."                           # optional plot title
//   diaphragm = "upward"                    # optional; default: the study's
//   target_normal_force_N = 3000.0          # end of the engagement travel
//   travel_points = 41
//   methods = ["epsilon_constraint", "nsga2"]
//   feasibility_tolerance = 1e-6            # scaled violation that still counts as met
//   reference_point = [0.5, -200.0]         # optional, objective units; default below
//   [[pareto.objective]]                    # 2 or 3
//   quantity = "peak_motor_torque_engaging_Nm"
//   sense = "minimize"
//   [[pareto.objective]]
//   quantity = "min_fail_safe_margin_N"
//   sense = "maximize"
//   travel_from_mm = 1.6
//   [pareto.epsilon_constraint]
//   solver = "slsqp"                        # or "ipopt"
//   points = 15                             # ε values per bounded objective (both ends)
//   relative_tolerance = 1e-8
//   max_evaluations = 500                   # per solve
//   [pareto.nsga2]
//   population = 40                         # multiple of 4
//   generations = 60
//   seed = 1
//   crossover_probability = 0.95, crossover_distribution = 10, mutation_distribution = 50
//   mutation_probability = 0.2              # optional; default 1/(number of variables)
//   polish = true                           # default (quasi-static fronts): an epsilon-constraint
//                                           # solve from each front point (docs/pareto.md)
//   [[pareto.variable]] / [[pareto.constraint]]   as in [[optimize]] (problem = "sizing")
// Default reference point: per objective, the worst value over both methods' fronts plus
// 10 % of the front's range (in minimisation form), stated in summary.json.
// Products (WritePareto Products): front.csv, front_<method>.csv, markers.csv, front.gp/.png/.svg,
// summary.json. docs/pareto.md documents every key and column.
#pragma once

#include "studies/kinds/section_kind.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "optimize/co_design.hpp"
#include "optimize/nsga2.hpp"
#include "optimize/quasi_static_multi_objective.hpp"
#include "optimize/solver.hpp"
#include "studies/engine/case_section.hpp"
#include "studies/io/json_fwd.hpp"
#include "studies/io/output_directory.hpp"
#include "studies/io/parameter_file.hpp"

namespace clutchopt {

struct TomlContext;  // studies/io/toml_fields.hpp

enum class ParetoMethod { epsilon_constraint, nsga2 };
const char* ParetoMethodName(ParetoMethod method);

struct ParetoSpec {
  std::string name;
  std::string title;
  std::string where;  ///< "file:line: pareto[1]" for messages
  std::optional<std::string> diaphragm;
  optimize::QuasiStaticMultiObjectiveSpec design;
  std::vector<ParetoMethod> methods;
  optimize::SolverOptions solver;  ///< epsilon-constraint: algorithm, tolerances, max_evaluations
  int epsilon_points = 11;
  optimize::Nsga2Options nsga2;
  /// Polish NSGA-II's front: one epsilon-constraint solve (the solver above) from each of its
  /// points, ε at the point's own values (optimize::PolishTask). Quasi-static fronts only.
  bool polish = true;
  std::vector<double> reference_point;  ///< objective units; empty: automatic
  /// The closed-loop front (objectives peak_motor_power_W and t90_s,
  /// optimize/closed_loop_multi_objective.hpp): Problem 3a's settings from [pareto.co_design].
  bool closed_loop = false;
  optimize::CoDesignSpec co_design;
  bool aiding_spring = true;
  std::vector<std::string> closed_loop_objectives;  ///< in the file's order
  double t90_least = 0.0, t90_greatest = 0.0;       ///< the ε range of t90 [s] (t90_range_ms)
  bool Has(ParetoMethod method) const;
};

/// Reads and checks one [[pareto]] table, building the problem once (so that every
/// refusal happens before any work); throws InputError "FILE:LINE: FIELD: what; allowed ...".
ParetoSpec ReadParetoSpec(const TomlContext& section, const ResolvedParameters& params);

/// The multi-objective problem of a quasi-static spec at the resolved parameters (throws InputError).
std::unique_ptr<optimize::QuasiStaticMultiObjectiveProblem> MakeParetoProblem(const ParetoSpec& spec,
                                                                            const ResolvedParameters& params);

/// The estimated work (section_work.hpp): per evaluation E = travel_points (closed loop:
/// CoDesignEvaluationWork); the epsilon-constraint solves (k anchors + points^(k-1) for k
/// objectives; closed loop: points) and the polishing solves (one per NSGA-II individual)
/// at max_evaluations each, and the NSGA-II individuals, population x (generations + 1).
SectionWork EstimateParetoWork(const ParetoSpec& spec);

std::unique_ptr<engine::CaseSection> MakeParetoCases(const ParetoSpec& spec, const ResolvedParameters& params);

/// Writes front.csv, front_<method>.csv, markers.csv, front.{gp,png,svg} and summary.json under
/// `folder` + "/" from the records of every case (ordered by id); returns the summary.
Json WriteParetoProducts(const ParetoSpec& spec, const ResolvedParameters& params,
                         const std::vector<engine::CaseRecord>& records_by_id, const OutputDirectory& out,
                         const std::string& folder);

/// The [[pareto]] kind for the study runner's table.
StudySectionKind ParetoSectionKind();

}  // namespace clutchopt
