// The [[optimum_surface]] section: reading the spec, the problem of each cell, and the cells
// on the study engine in anti-diagonal rounds with warm starts (see the header).
#include "studies/kinds/optimum_surface_section.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>

#include "optimize/solver.hpp"
#include "optimize/system_parameters.hpp"
#include "studies/io/json.hpp"
#include "studies/io/key_table.hpp"
#include "studies/kinds/optimize_common.hpp"
#include "studies/io/parameter_json.hpp"
#include "studies/io/section_diaphragm.hpp"
#include "studies/io/setting_fields.hpp"
#include "studies/io/stop_request.hpp"
#include "studies/io/surface_output.hpp"
#include "studies/io/text.hpp"

namespace clutchopt {
namespace {

using optimize::ConstraintSense;
using optimize::OptimizationResult;

constexpr const char* kTarget = "target_normal_force_N";

// "variable.lever.slider_arm.upper": the design variable's index, or the message why not.
std::size_t FindVariable(const OptimumSurfaceSpec& spec, const std::string& parameter, const std::string& where) {
  std::vector<std::string> names;
  for (std::size_t k = 0; k < spec.problem.design.variables.size(); ++k) {
    if (spec.problem.design.variables[k].parameter == parameter) return k;
    names.push_back(spec.problem.design.variables[k].parameter);
  }
  throw InputError(where + ": '" + parameter + "' is no design variable of this section; variables: " + JoinNames(names));
}

// The keys of an [[optimum_surface]] section, declared once (studies/io/setting_fields.hpp),
// besides Problem 1's, which ReadSizingProblem reads as [[optimize]]'s sizing problem.
constexpr auto kOptimumSurfaceFields = [](OptimumSurfaceSpec& spec, auto&& visit) {
  visit(spec.name, SettingInfo{.key = "name", .presence = Presence::required, .description = "output sub-folder"});
  visit(spec.title, SettingInfo{.key = "title", .description = "plot title"});
  ReadBySection axis;
  visit(axis, BySectionSetting("x", "table", "the x axis (`x.` below)", Presence::required));
  visit(axis, BySectionSetting("y", "table", "the y axis, as x, another axis", Presence::required));
};

// The keys of an axis. Its from and to have the range of what it sweeps (a parameter's, a
// variable bound's, the target's), checked in ReadAxis with the rules between keys (from <
// to, a bound axis that leaves its variable a range).
constexpr auto kOptimumAxisFields = [](OptimumAxis& axis, auto&& visit) {
  visit(axis.axis, SettingInfo{.key = "axis",
                               .presence = Presence::required,
                               .description = "a model parameter (not a design variable), `variable.PARAMETER.lower`, "
                                              "`variable.PARAMETER.upper`, `constraint.NAME` or `target_normal_force_N`"});
  visit(axis.from, SettingInfo{.key = "from", .unit = "the axis' SI unit", .presence = Presence::required,
                               .description = "first value; a parameter's or bound's inside the parameter's range, a target's in (0, 1e5] N"});
  visit(axis.to, SettingInfo{.key = "to", .unit = "the axis' SI unit", .presence = Presence::required, .description = "last value, > from"});
  visit(axis.points, SettingInfo{.key = "points", .lower = 2, .upper = kMaxOptimumSurfacePoints, .presence = Presence::required,
                                 .description = "the number of grid points"});
};

// Reads x or y: { axis, from, to, points }.
OptimumAxis ReadAxis(const TomlContext& c, const std::string& key, const OptimumSurfaceSpec& spec) {
  const toml::table* table = c.Table(key);
  if (!table)
    throw InputError(c.Where(nullptr) + c.Field(key) + ": missing; expected " + key +
                     " = { axis = \"...\", from = ..., to = ..., points = ... }");
  const TomlContext a{*table, c.file, c.Field(key)};
  OptimumAxis axis;
  ReadSettings(a, axis, kOptimumAxisFields);
  const std::string where = a.Where(table->get("axis")) + a.Field("axis");
  const auto& variables = spec.problem.design.variables;
  // Allowed values of the axis in its unit, for the range check below: a parameter's or a
  // variable bound's, the parameter's own range (model field list); the target's (0, 1e5] N;
  // a constraint bound's, none.
  std::optional<ParameterRange> parameter_range;
  const SettingInfo target_range{kTarget, "N", 0.0, 1e5, true};
  const std::string& name = axis.axis;
  if (name == kTarget) {
    axis.kind = OptimumAxisKind::target_normal_force;
    axis.unit = "N";
    axis.column = kTarget;
  } else if (name.starts_with("variable.") && (name.ends_with(".lower") || name.ends_with(".upper"))) {
    const bool is_upper = name.ends_with(".upper");
    axis.kind = is_upper ? OptimumAxisKind::variable_upper : OptimumAxisKind::variable_lower;
    axis.parameter = name.substr(9, name.size() - 9 - 6);
    axis.index = FindVariable(spec, axis.parameter, where);
    const auto ref = optimize::FindSystemParameter(axis.parameter);
    axis.unit = ref->info.unit;
    axis.column = name + "_" + ColumnUnit(axis.unit);
    parameter_range = ParameterRange::Of(ref->info);
  } else if (name.starts_with("constraint.")) {
    axis.kind = OptimumAxisKind::constraint_bound;
    const std::string constraint = name.substr(11);
    std::vector<std::string> names;
    const auto& constraints = spec.problem.design.constraints;
    axis.index = constraints.size();
    for (std::size_t k = 0; k < constraints.size(); ++k) {
      if (constraints[k].name == constraint) axis.index = k;
      names.push_back(constraints[k].name);
    }
    if (axis.index == constraints.size())
      throw InputError(where + ": '" + constraint + "' is no constraint of this section; constraints: " +
                       (names.empty() ? std::string("(none)") : JoinNames(names)));
    axis.unit = "";  // set from the problem by ReadOptimumSurfaceSpec
  } else {
    ActuatorParams<double> probe;
    FieldInfo info{};
    if (!FindField(probe, name, &info))
      throw InputError(where + ": unknown axis '" + name + "'; expected a model parameter (" +
                       UnknownParameterMessage(name) + "), \"variable.PARAMETER.lower\", \"variable.PARAMETER.upper\", "
                       "\"constraint.NAME\" or \"" + kTarget + "\"");
    for (std::size_t k = 0; k < variables.size(); ++k)
      if (variables[k].parameter == name)
        throw InputError(where + ": '" + name + "' is also design variable[" + std::to_string(k + 1) +
                         "]; an axis holds a parameter fixed, so remove the variable, or sweep its bounds with "
                         "\"variable." + name + ".lower\" or \"variable." + name + ".upper\"");
    axis.kind = OptimumAxisKind::parameter;
    axis.parameter = name;
    axis.unit = info.unit;
    axis.column = SurfaceColumnName(name);
    parameter_range = ParameterRange::Of(info);
  }
  for (const char* field : {"from", "to"}) {
    double& value = std::string(field) == "from" ? axis.from : axis.to;
    if (parameter_range) {
      value = CheckParameterValue(a, field, value, *parameter_range);
    } else if (axis.kind == OptimumAxisKind::target_normal_force && !setting_fields::InRange(value, target_range)) {
      throw setting_fields::OutOfRange(a.Where(table->get(field)), a.Field(field), FormatNumber(value) + " N",
                                       setting_fields::AllowedRange(target_range, false));
    }
  }
  if (!(axis.to > axis.from))
    throw InputError(a.Where(table->get("to")) + a.Field("to") + ": " + FormatNumber(axis.to) +
                     " must be greater than from = " + FormatNumber(axis.from) + " (the range is empty)");
  // A bound axis must leave the variable a non-empty range at every grid value.
  if (axis.kind == OptimumAxisKind::variable_upper && !(axis.from > variables[axis.index].lower))
    throw InputError(a.Where(table->get("from")) + a.Field("from") + ": " + FormatNumber(axis.from) +
                     " must be greater than the variable's lower = " + FormatNumber(variables[axis.index].lower) +
                     " (an upper bound at or below it leaves an empty range)");
  if (axis.kind == OptimumAxisKind::variable_lower && !(axis.to < variables[axis.index].upper))
    throw InputError(a.Where(table->get("to")) + a.Field("to") + ": " + FormatNumber(axis.to) +
                     " must be less than the variable's upper = " + FormatNumber(variables[axis.index].upper) +
                     " (a lower bound at or above it leaves an empty range)");
  return axis;
}

void ApplyAxis(const OptimumAxis& axis, double value, OptimumSurfaceCellProblem& cell) {
  switch (axis.kind) {
    case OptimumAxisKind::parameter: *FindField(cell.base, axis.parameter) = value; break;
    case OptimumAxisKind::variable_lower: cell.design.variables[axis.index].lower = value; break;
    case OptimumAxisKind::variable_upper: cell.design.variables[axis.index].upper = value; break;
    case OptimumAxisKind::constraint_bound: cell.design.constraints[axis.index].bound = value; break;
    case OptimumAxisKind::target_normal_force: cell.design.target_normal_force = value; break;
  }
}

const char* AxisKindName(OptimumAxisKind kind) {
  switch (kind) {
    case OptimumAxisKind::parameter: return "parameter";
    case OptimumAxisKind::variable_lower: return "variable lower bound";
    case OptimumAxisKind::variable_upper: return "variable upper bound";
    case OptimumAxisKind::constraint_bound: return "constraint bound";
    case OptimumAxisKind::target_normal_force: return "target normal force";
  }
  return "parameter";
}

}  // namespace

Json OptimumSurfaceSpecJson(const OptimumSurfaceSpec& spec) {
  auto axis = [](const OptimumAxis& a) {
    return Json{{"axis", a.axis}, {"kind", AxisKindName(a.kind)}, {"column", a.column}, {"unit", a.unit},
                {"from", a.from}, {"to", a.to}, {"points", a.points}};
  };
  const auto& d = spec.problem.design;
  Json variables = Json::array();
  for (const auto& v : d.variables)
    variables.push_back({{"parameter", v.parameter}, {"lower", v.lower}, {"upper", v.upper}, {"scale", v.scale},
                         {"initial", v.has_initial ? Json(v.initial) : Json(nullptr)}});
  Json constraints = Json::array();
  for (const auto& c : d.constraints)
    constraints.push_back({{"name", c.name}, {"quantity", c.quantity},
                           {"over", c.location == optimize::ConstraintLocation::over_travel ? "travel"
                                    : c.location == optimize::ConstraintLocation::at_target ? "target" : "design"},
                           {c.sense == ConstraintSense::at_least ? "at_least" : "at_most", c.bound},
                           {"scale", c.scale}, {"travel_from_m", c.travel_from}});
  const auto& o = spec.problem.options;
  return {{"x", axis(spec.x)},
          {"y", axis(spec.y)},
          {"cells", spec.CellCount()},
          {"diaphragm", spec.problem.diaphragm.value_or("")},
          {"target_normal_force_N", d.target_normal_force},
          {"travel_points", d.travel_points},
          {"solvers", spec.problem.solvers},
          {"starts", o.starts},
          {"seed", o.seed},
          {"relative_tolerance", o.relative_tolerance},
          {"feasibility_tolerance", o.feasibility_tolerance},
          {"max_evaluations", o.max_evaluations},
          {"objective", {{"quantity", d.objective.quantity},
                         {"measure", d.objective.measure == optimize::ObjectiveMeasure::peak_abs    ? "peak_abs"
                                     : d.objective.measure == optimize::ObjectiveMeasure::at_target ? "at_target"
                                                                                                    : "cycle_energy"},
                         {"sense", d.objective.sense == optimize::ObjectiveSense::minimize ? "minimize" : "maximize"},
                         {"scale", d.objective.scale},
                         {"energy_smoothing_torque_Nm", d.objective.energy_smoothing_torque}}},
          {"variables", variables},
          {"constraints", constraints}};
}

namespace {

// Better result: feasible first, then objective (its sense), then the smaller violation;
// a tie keeps the earlier (the rule of optimize::Solve's multi-start).
bool Better(const OptimizationResult& candidate, const OptimizationResult& best) {
  if (candidate.feasible != best.feasible) return candidate.feasible;
  if (!candidate.feasible) return candidate.max_violation < best.max_violation;
  const double sign = candidate.objective_info.sense == optimize::ObjectiveSense::minimize ? 1.0 : -1.0;
  return sign * candidate.objective < sign * best.objective;
}

class OptimumSurfaceCases : public engine::CaseSection {
 public:
  OptimumSurfaceCases(const OptimumSurfaceSpec& spec, const ResolvedParameters& params)
      : spec_(spec), params_(params), layout_(MakeOptimumSurfaceLayout(spec, params)),
        at_(OptimumSurfaceOutputLayout(spec.problem.design.variables.size(), layout_.group_names.size())) {
    Json signature = OptimumSurfaceSpecJson(spec_);
    signature["parameters"] = ParametersToJson(params_);
    signature_ = signature.dump();
  }

  std::vector<std::string> InputColumns() const override { return layout_.input_columns; }
  std::vector<std::string> OutputColumns() const override { return layout_.output_columns; }
  std::int64_t CaseCount() const override { return spec_.CellCount(); }

  std::vector<double> CaseInputs(std::int64_t id) const override {
    if (id < 0 || id >= CaseCount()) throw std::out_of_range("cell id " + std::to_string(id) + " outside the grid");
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      const auto found = warm_.find(id);
      if (found != warm_.end()) return found->second;
    }
    return BaseInputs(id);
  }

  std::vector<double> Evaluate(std::int64_t, const std::vector<double>& inputs) const override {
    const std::size_t n = spec_.problem.design.variables.size();
    if (inputs.size() != 3 + n) throw std::invalid_argument("Evaluate: expected " + std::to_string(3 + n) + " inputs");
    const OptimumSurfaceCellProblem cell = CellProblem(spec_, params_, inputs[0], inputs[1]);
    try {
      Validate(cell.base);
    } catch (const std::invalid_argument& error) {
      throw std::invalid_argument(std::string("invalid parameters: ") + error.what());
    }
    const optimize::QuasiStaticDesignProblem problem(cell.base, cell.design);
    const std::size_t all = problem.Variables().size();  // with the auxiliary peak bound
    std::vector<std::vector<double>> starts;
    std::vector<double> base(all, 0.0);
    for (std::size_t j = 0; j < n; ++j) base[j] = problem.Variables()[j].initial;
    starts.push_back(base);
    if (inputs[2] != 0.0) {
      std::vector<double> warm(all, 0.0);
      for (std::size_t j = 0; j < n; ++j) warm[j] = inputs[3 + j];  // Solve clamps into the cell's bounds
      starts.push_back(warm);
    }
    // Every solver from every start; the first best is kept (base start before the warm one,
    // solvers in their order), so that with one solver and no better warm optimum a cell is
    // the [[optimize]] section's result. optimize::Solve directly, not RunSolvers: that
    // announces each solver on stderr, which would break the engine's progress line.
    OptimizationResult best;
    bool have = false;
    double start_used = 0.0, solver_used = 0.0, evaluations = 0.0;
    for (std::size_t s = 0; s < spec_.problem.solvers.size(); ++s)
      for (std::size_t k = 0; k < starts.size(); ++k) {
        // A stop ends the solve (the cell is then not recorded; --resume solves it again).
        optimize::SolverOptions options = StoppedBySignals(spec_.problem.options);
        options.algorithm = spec_.problem.solvers[s];
        options.start = starts[k];
        options.record_history = false;
        OptimizationResult result = StopCaseOnSolveStopped([&] { return optimize::Solve(problem, options); });
        evaluations += result.model_evaluations;
        if (!have || Better(result, best)) {
          best = std::move(result);
          have = true;
          start_used = double(k);
          solver_used = double(s);
        }
      }
    std::vector<double> out(at_.count, 0.0);
    for (std::size_t j = 0; j < n; ++j) {
      out[at_.variables + j] = best.x[j];
      const auto& v = best.variables[j];
      out[at_.at_bound + j] = v.at_lower ? -1.0 : (v.at_upper ? 1.0 : 0.0);
    }
    out[at_.objective] = best.objective;
    out[at_.feasible] = best.feasible ? 1.0 : 0.0;
    out[at_.status] = !best.feasible ? kCellInfeasible : (best.converged ? kCellOptimal : kCellNotConverged);
    out[at_.max_violation] = best.max_violation;
    for (std::size_t g = 0; g < layout_.group_names.size(); ++g) {
      double margin = kInfinity;
      bool active = false;
      for (const auto& c : best.constraints)
        if (c.info.group == layout_.group_names[g]) {
          margin = std::min(margin, c.margin);
          active = active || c.active;
        }
      out[at_.margins + g] = margin;
      out[at_.active + g] = active ? 1.0 : 0.0;
    }
    out[at_.start_used] = start_used;
    out[at_.solver] = solver_used;
    out[at_.model_evaluations] = evaluations;
    return out;
  }

  std::string Signature() const override { return signature_; }

  // Round k holds the cells i + j = k; before it, each cell's warm start is set from the
  // records of round k − 1.
  bool InputsKnownBeforeRounds() const override { return false; }  // set by the rounds
  std::vector<engine::CaseRecord> RunRounds(const engine::RoundRunner& run_round) override {
    const int nx = spec_.x.points, ny = spec_.y.points;
    std::map<std::int64_t, engine::CaseRecord> records;
    for (int k = 0; k <= nx + ny - 2; ++k) {
      // Between two rounds (the engine itself stops between the cells of a round).
      if (StopSignal() != 0)
        ThrowIfStopRequested("in optimum_surface '" + spec_.name + "' before its diagonal " + std::to_string(k + 1) + " of " +
                             std::to_string(nx + ny - 1) + " (" + std::to_string(records.size()) + " of " +
                             std::to_string(CaseCount()) + " cells done)");
      std::vector<std::int64_t> ids;
      for (int i = std::max(0, k - ny + 1); i <= std::min(k, nx - 1); ++i) {
        const int j = k - i;
        const std::int64_t id = spec_.CellId(i, j);
        std::vector<double> inputs = BaseInputs(id);
        const engine::CaseRecord* chosen = nullptr;
        double from = 0.0;
        const std::pair<int, int> neighbours[] = {{i - 1, j}, {i, j - 1}};
        for (int m = 0; m < 2; ++m) {
          const auto [a, b] = neighbours[m];
          if (a < 0 || b < 0) continue;
          const auto found = records.find(spec_.CellId(a, b));
          if (found == records.end() || !Usable(found->second)) continue;
          if (!chosen || BetterRecord(found->second, *chosen)) chosen = &found->second, from = m + 1.0;
        }
        if (chosen) {
          inputs[2] = from;
          for (std::size_t v = 0; v < spec_.problem.design.variables.size(); ++v)
            inputs[3 + v] = chosen->outputs[at_.variables + v];
        }
        {
          const std::lock_guard<std::mutex> lock(mutex_);
          warm_[id] = inputs;
        }
        ids.push_back(id);
      }
      std::sort(ids.begin(), ids.end());
      for (auto& record : run_round(ids)) records[record.id] = std::move(record);
    }
    std::vector<engine::CaseRecord> ordered;
    for (auto& [id, record] : records) ordered.push_back(std::move(record));
    return ordered;
  }

 private:
  bool Usable(const engine::CaseRecord& r) const { return r.done && r.outputs.size() == at_.count; }

  bool BetterRecord(const engine::CaseRecord& a, const engine::CaseRecord& b) const {
    const bool fa = a.outputs[at_.feasible] != 0.0, fb = b.outputs[at_.feasible] != 0.0;
    if (fa != fb) return fa;
    if (!fa) return a.outputs[at_.max_violation] < b.outputs[at_.max_violation];
    const double sign = spec_.problem.design.objective.sense == optimize::ObjectiveSense::minimize ? 1.0 : -1.0;
    return sign * a.outputs[at_.objective] < sign * b.outputs[at_.objective];
  }

  // (x, y, 0, the base design at the cell) for a cell without a warm start.
  std::vector<double> BaseInputs(std::int64_t id) const {
    const int i = static_cast<int>(id % spec_.x.points), j = static_cast<int>(id / spec_.x.points);
    const double x = spec_.x.Value(i), y = spec_.y.Value(j);
    std::vector<double> inputs = {x, y, 0.0};
    const OptimumSurfaceCellProblem cell = CellProblem(spec_, params_, x, y);
    try {
      const optimize::QuasiStaticDesignProblem problem(cell.base, cell.design);
      for (std::size_t v = 0; v < cell.design.variables.size(); ++v) inputs.push_back(problem.Variables()[v].initial);
    } catch (const std::exception&) {  // the cell fails in Evaluate with the problem's message
      for (const auto& v : cell.design.variables) inputs.push_back(v.lower);
    }
    return inputs;
  }

  OptimumSurfaceSpec spec_;
  ResolvedParameters params_;
  OptimumSurfaceLayout layout_;
  OptimumSurfaceOutput at_;
  std::string signature_;
  mutable std::mutex mutex_;
  std::map<std::int64_t, std::vector<double>> warm_;  ///< inputs set by RunRounds
};

}  // namespace

double OptimumAxis::Value(int k) const {
  if (k >= points - 1) return to;
  return from + (to - from) * double(k) / double(points - 1);
}

OptimumSurfaceCellProblem CellProblem(const OptimumSurfaceSpec& spec, const ResolvedParameters& params, double x_value,
                                      double y_value) {
  OptimumSurfaceCellProblem cell{params.params, spec.problem.design};
  if (spec.problem.diaphragm) cell.base.diaphragm = SectionDiaphragm(params, *spec.problem.diaphragm);  // keeps the user's diaphragm values
  ApplyAxis(spec.x, x_value, cell);
  ApplyAxis(spec.y, y_value, cell);
  return cell;
}

OptimumSurfaceOutput OptimumSurfaceOutputLayout(std::size_t variables, std::size_t groups) {
  OptimumSurfaceOutput at;
  std::size_t k = 0;
  at.variables = k, k += variables;
  at.objective = k++;
  at.feasible = k++;
  at.status = k++;
  at.max_violation = k++;
  at.margins = k, k += groups;
  at.active = k, k += groups;
  at.at_bound = k, k += variables;
  at.start_used = k++;
  at.solver = k++;
  at.model_evaluations = k++;
  at.count = k;
  return at;
}

OptimumSurfaceLayout MakeOptimumSurfaceLayout(const OptimumSurfaceSpec& spec, const ResolvedParameters& params) {
  const OptimumSurfaceCellProblem cell = CellProblem(spec, params, spec.x.from, spec.y.from);
  const optimize::QuasiStaticDesignProblem problem(cell.base, cell.design);
  OptimumSurfaceLayout layout;
  layout.objective_name = problem.Objective().name;
  layout.objective_unit = problem.Objective().unit;
  layout.objective_column = "objective_" + ColumnUnit(layout.objective_unit);
  for (const auto& v : spec.problem.design.variables) layout.variable_columns.push_back(SurfaceColumnName(v.parameter));
  for (const auto& c : spec.problem.design.constraints) {
    layout.group_names.push_back(c.name);
    std::string unit;
    for (const auto& info : problem.Constraints())
      if (info.group == c.name) unit = info.unit;
    layout.group_units.push_back(unit);
  }
  layout.input_columns = {spec.x.column, spec.y.column, "warm_from_1"};
  for (const auto& v : layout.variable_columns) layout.input_columns.push_back("warm." + v);
  layout.output_columns = layout.variable_columns;
  layout.output_columns.push_back(layout.objective_column);
  for (const char* column : {"feasible_1", "status_code_1", "max_scaled_violation_1"}) layout.output_columns.push_back(column);
  for (std::size_t g = 0; g < layout.group_names.size(); ++g)
    layout.output_columns.push_back(layout.group_names[g] + ".margin_" + ColumnUnit(layout.group_units[g]));
  for (const auto& g : layout.group_names) layout.output_columns.push_back(g + ".active_1");
  for (const auto& v : spec.problem.design.variables) layout.output_columns.push_back(v.parameter + ".at_bound_1");
  for (const char* column : {"start_used_1", "solver_index_1", "model_evaluations_1"}) layout.output_columns.push_back(column);
  return layout;
}

OptimumSurfaceSpec ReadOptimumSurfaceSpec(const TomlContext& c, const ResolvedParameters& params) {
  c.CheckKeys(SizingProblemKeys(SettingKeys<OptimumSurfaceSpec>(kOptimumSurfaceFields)));
  OptimumSurfaceSpec spec;
  ReadSettingValues(c, spec, kOptimumSurfaceFields);
  spec.where = c.Where(nullptr) + c.path;
  spec.problem.name = spec.name;
  spec.problem.title = spec.title;
  ReadSizingProblem(c, spec.problem);
  if (spec.problem.diaphragm)
    CheckSectionDiaphragm(params, *spec.problem.diaphragm, c.Where(c.table.get("diaphragm")) + c.Field("diaphragm"));
  for (std::size_t k = 0; k < spec.problem.design.constraints.size(); ++k)
    for (std::size_t m = 0; m < k; ++m)
      if (spec.problem.design.constraints[m].name == spec.problem.design.constraints[k].name) {
        const toml::array* array = ArrayOfTables(c, "constraint");
        const TomlContext e = Element(c, *array, k, "constraint");
        throw InputError(e.Where(e.table.get("name")) + e.Field("name") + ": '" + spec.problem.design.constraints[k].name +
                         "' is the name of constraint[" + std::to_string(m + 1) + "] too; allowed: each name once");
      }
  spec.x = ReadAxis(c, "x", spec);
  spec.y = ReadAxis(c, "y", spec);
  const toml::node* y_axis = c.table.get("y")->as_table()->get("axis");
  const std::string y_where = c.Where(y_axis) + c.Field("y") + ".axis";
  if (spec.x.axis == spec.y.axis)
    throw InputError(y_where + ": '" + spec.y.axis + "' is the x axis too; allowed: two different axes");
  // Both bounds of one variable: every cell needs lower < upper.
  if (spec.x.parameter == spec.y.parameter && !spec.x.parameter.empty()) {
    const OptimumAxis& lower = spec.x.kind == OptimumAxisKind::variable_lower ? spec.x : spec.y;
    const OptimumAxis& upper = spec.x.kind == OptimumAxisKind::variable_upper ? spec.x : spec.y;
    if (!(lower.to < upper.from))
      throw InputError(y_where + ": the lower-bound axis reaches " + FormatNumber(lower.to) +
                       ", not below the upper-bound axis's " + FormatNumber(upper.from) +
                       "; allowed: ranges that leave lower < upper in every cell");
  }
  const bool target_axis = spec.x.kind == OptimumAxisKind::target_normal_force || spec.y.kind == OptimumAxisKind::target_normal_force;
  if (target_axis && c.table.get(kTarget))
    throw InputError(c.Where(c.table.get(kTarget)) + c.Field(kTarget) + ": set by an axis; remove it");
  // A target beyond the diaphragm's reach, at its key (the reach is every cell's unless an
  // axis or a variable is a diaphragm parameter: then the corner cells below tell).
  const auto on_diaphragm = [](const OptimumAxis& axis) {
    return axis.kind == OptimumAxisKind::parameter && axis.parameter.starts_with("diaphragm.");
  };
  if (!target_axis && !on_diaphragm(spec.x) && !on_diaphragm(spec.y) && !optimize::VariesDiaphragm(spec.problem.design.variables))
    CheckDesignTargetReach(c, params, spec.problem.diaphragm, spec.problem.design.target_normal_force);
  // The corner cells are built as the cells will be, so that what Problem 1 or the model
  // refuses (a parameter out of the model's range, a target beyond the diaphragm's reach)
  // is refused now, before any cell runs.
  for (const auto& [i, j] : {std::pair{0, 0}, std::pair{1, 0}, std::pair{0, 1}, std::pair{1, 1}}) {
    const double x = i ? spec.x.to : spec.x.from, y = j ? spec.y.to : spec.y.from;
    try {
      const OptimumSurfaceCellProblem cell = CellProblem(spec, params, x, y);
      Validate(cell.base);
      const optimize::QuasiStaticDesignProblem problem(cell.base, cell.design);
    } catch (const std::exception& error) {
      // Named by the axes as written (x.axis): a constraint axis has no column yet (its unit
      // comes from the problem, built below).
      throw InputError(spec.where + ": the cell at " + spec.x.axis + " = " + FormatNumber(x) + ", " + spec.y.axis + " = " +
                       FormatNumber(y) + " cannot be built: " + error.what());
    }
  }
  // A constraint axis takes its unit from the problem.
  const OptimumSurfaceLayout layout = MakeOptimumSurfaceLayout(spec, params);
  for (OptimumAxis* axis : {&spec.x, &spec.y})
    if (axis->kind == OptimumAxisKind::constraint_bound) {
      axis->unit = layout.group_units[axis->index];
      axis->column = axis->axis + ".bound_" + ColumnUnit(axis->unit);
    }
  return spec;
}

SectionWork EstimateOptimumSurfaceWork(const OptimumSurfaceSpec& spec) {
  const SectionWork cell = SolveWork(spec.problem, static_cast<double>(spec.problem.design.travel_points));
  return {static_cast<double>(spec.CellCount()) * cell.model_evaluations,
          FormatWorkCount(static_cast<double>(spec.CellCount())) + " cells x " + cell.detail};
}

std::vector<KeyRow> OptimumSurfaceKeyRows() {
  std::vector<KeyRow> rows = KeyRows<OptimumSurfaceSpec>(kOptimumSurfaceFields);
  const std::vector<KeyRow> axis = KeyRows<OptimumAxis>(kOptimumAxisFields, "x.");
  rows.insert(rows.end(), axis.begin(), axis.end());
  for (const KeyRow& row : SizingKeyRows(""))  // Problem 1's keys but the head's
    if (row.key != "name" && row.key != "title" && row.key != "problem") rows.push_back(row);
  return rows;
}

std::unique_ptr<engine::CaseSection> MakeOptimumSurfaceCases(const OptimumSurfaceSpec& spec, const ResolvedParameters& params) {
  return std::make_unique<OptimumSurfaceCases>(spec, params);
}

}  // namespace clutchopt
