// The spec of an [[optimize]] section (studies/kinds/optimize_section.hpp) and its readers,
// one per problem: sizing (Problem 1), pid_gains (2), calibration (3b) and co_design (3a).
// Shared by the kinds that embed one of these problems: [[robust]] ([robust.sizing]),
// [[optimum_surface]] (the sizing problem per cell) and [[pareto]] ([pareto.co_design]).
// Every key is declared once, in the field lists of optimize_spec.cpp and optimize_fields.hpp
// (studies/io/setting_fields.hpp), from which the reading, the messages and the key table
// of docs/optimize.md come.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "optimize/calibration.hpp"
#include "optimize/co_design.hpp"
#include "optimize/pid_tuning.hpp"
#include "optimize/quasi_static_design.hpp"
#include "optimize/solver.hpp"
#include "studies/io/key_table.hpp"

namespace clutchopt {

struct TomlContext;  // studies/io/toml_fields.hpp

struct OptimizeSectionSpec {
  std::string problem = "sizing";  ///< "sizing" (quasi-static design), "pid_gains", "calibration" or "co_design"
  std::string name;
  std::string title;
  std::optional<std::string> diaphragm;
  optimize::QuasiStaticDesignSpec design;  ///< problem = "sizing"
  optimize::PidTuningSpec pid;             ///< problem = "pid_gains"
  optimize::CalibrationSpec calibration;   ///< problem = "calibration"
  optimize::CoDesignSpec co_design;        ///< problem = "co_design"
  bool aiding_spring = true;               ///< co_design: false removes the spring (Fp = Ks = 0)
  std::vector<std::string> solvers = {"ipopt", "slsqp"};
  optimize::SolverOptions options;  ///< algorithm is set per solver
};

/// Reads one [[optimize]] table; throws InputError naming file, line and field.
OptimizeSectionSpec ReadOptimizeSpec(const TomlContext& context);
/// The sizing problem's fields of a table (diaphragm, target_normal_force_N, travel_points,
/// solver options, objective, variables, constraints) into spec, without checking the table's
/// keys: for kinds that embed Problem 1 ([[optimum_surface]]). Throws InputError.
void ReadSizingProblem(const TomlContext& context, OptimizeSectionSpec& spec);
/// `keys`, then the keys ReadSizingProblem reads (Problem 1's and the solver settings): for
/// the kinds that embed it to check their table's keys.
std::vector<std::string> SizingProblemKeys(std::vector<std::string> keys);
/// Reads a problem = "co_design" table; throws InputError naming file, line and field.
/// `nested`: the table is part of another section ([pareto.co_design]): no name is read.
OptimizeSectionSpec ReadCoDesignSpec(const TomlContext& context, bool nested = false);

/// The key table of [[optimize]] for the docs (studies/io/key_table.hpp): the head, the
/// shared variable[] and constraint[] keys, then each problem's keys prefixed by its name.
std::vector<KeyRow> OptimizeKeyRows();
/// The rows of a sizing table's keys (name, title, problem, Problem 1's keys, the solver
/// settings, objective., variable[]., constraint[].), each prefixed by `prefix`: for kinds
/// that embed the table ([robust.sizing]).
std::vector<KeyRow> SizingKeyRows(const std::string& prefix);
/// The rows of a co_design table's keys but `without` (and its scenario[]. keys), prefixed:
/// for [pareto.co_design].
std::vector<KeyRow> CoDesignKeyRows(const std::string& prefix, const std::vector<std::string>& without);

}  // namespace clutchopt
