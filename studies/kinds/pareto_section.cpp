#include "studies/kinds/pareto_section.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "optimize/closed_loop_multi_objective.hpp"
#include "optimize/epsilon_constraint.hpp"
#include "optimize/multi_objective.hpp"
#include "studies/kinds/optimize_spec.hpp"
#include "studies/io/gnuplot_script.hpp"
#include "studies/io/input_error.hpp"
#include "studies/io/json.hpp"
#include "studies/kinds/optimize_common.hpp"
#include "studies/io/section_diaphragm.hpp"
#include "studies/io/setting_fields.hpp"
#include "studies/io/stop_request.hpp"
#include "studies/io/text.hpp"
#include "studies/io/version.hpp"

namespace clutchopt {

using namespace clutchopt::optimize;

const char* ParetoMethodName(ParetoMethod method) {
  return method == ParetoMethod::epsilon_constraint ? "epsilon_constraint" : "nsga2";
}

bool ParetoSpec::Has(ParetoMethod method) const {
  return std::find(methods.begin(), methods.end(), method) != methods.end();
}

namespace {

/// Share of the front's range added beyond its worst point for the default reference point.
constexpr double kReferenceMargin = 0.1;

ActuatorParams<double> BaseOf(const ParetoSpec& spec, const ResolvedParameters& params) {
  ActuatorParams<double> base = params.params;
  if (spec.diaphragm) base.diaphragm = SectionDiaphragm(params, *spec.diaphragm);  // keeps the user's diaphragm values
  return base;
}

std::unique_ptr<QuasiStaticMultiObjectiveProblem> BuildQuasiStaticProblem(const ParetoSpec& spec, const ResolvedParameters& params) {
  try {
    return std::make_unique<QuasiStaticMultiObjectiveProblem>(BaseOf(spec, params), spec.design);
  } catch (const std::invalid_argument& error) {
    throw InputError(spec.where + ": " + error.what());
  }
}

std::unique_ptr<MultiObjectiveProblem> BuildProblem(const ParetoSpec& spec, const ResolvedParameters& params) {
  if (!spec.closed_loop) return BuildQuasiStaticProblem(spec, params);
  const ForceAidedSystem<double> base = SectionSystem(params, spec.aiding_spring);
  try {
    return std::make_unique<ClosedLoopMultiObjectiveProblem>(base, spec.co_design, spec.closed_loop_objectives);
  } catch (const std::invalid_argument& error) {
    throw InputError(spec.where + ": " + error.what());
  }
}

/// The start design: every variable's initial value (the base parameters, or `initial`).
std::vector<double> StartOf(const MultiObjectiveProblem& problem) {
  std::vector<double> x;
  for (const auto& v : problem.Variables()) x.push_back(v.initial);
  return x;
}

/// Epsilon-constraint cases: the closed loop has no anchors (the ε grid spans the given t90
/// range), the quasi-static fronts k anchors before the grid.
std::int64_t EpsilonCaseCount(const ParetoSpec& spec, const MultiObjectiveProblem& problem) {
  if (!spec.Has(ParetoMethod::epsilon_constraint)) return 0;
  if (spec.closed_loop) return spec.epsilon_points;
  return static_cast<std::int64_t>(EpsilonConstraintPlan(problem, {spec.epsilon_points, StartOf(problem)}).MaxTasks());
}

std::size_t AnchorCount(const ParetoSpec& spec, const MultiObjectiveProblem& problem) {
  return spec.closed_loop ? 0 : problem.NumObjectives();
}

/// The closed-loop ε grid of t90 [s]: from the loose end (greatest) to the tight end.
double ClosedLoopEpsilon(const ParetoSpec& spec, std::size_t j) {
  return spec.t90_greatest - double(j) * (spec.t90_greatest - spec.t90_least) / double(spec.epsilon_points - 1);
}

// --- the cases -------------------------------------------------------------------------

/// Case layout: epsilon-constraint solves take ids [0, E), E = its MaxTasks(); NSGA-II
/// individuals ids E + generation · N + index; the polishing solves of NSGA-II's front points
/// ids E + N (G + 1) + q (q-th front point; the front has at most N (G + 1) points).
/// Inputs: method (0 ε, 1 NSGA-II, 2 polish), primary objective, per objective ε and whether
/// bounded (1/0), the design vector (the start of a solve, the individual itself), then the
/// NSGA-II case a polishing solve starts from (−1 for the others).
/// Outputs: the objectives, the design vector, the least margin of each constraint group,
/// total scaled violation, feasible (1/0), solved (1/0: the solve met its ε bounds too),
/// converged (1/0), model evaluations.
struct Layout {
  std::size_t objectives = 0, variables = 0, groups = 0;
  std::int64_t epsilon_cases = 0, nsga2_cases = 0, polish_cases = 0;
  std::size_t InputCount() const { return 2 + 2 * objectives + variables + 1; }
  std::size_t SourceInput() const { return 2 + 2 * objectives + variables; }
  std::size_t OutputCount() const { return objectives + variables + groups + 5; }
  std::size_t Design() const { return objectives; }
  std::size_t Margin() const { return objectives + variables; }
  std::size_t Violation() const { return objectives + variables + groups; }
  std::size_t Feasible() const { return Violation() + 1; }
  std::size_t Solved() const { return Violation() + 2; }
  std::size_t Converged() const { return Violation() + 3; }
  std::size_t Evaluations() const { return Violation() + 4; }
};

/// The constraint groups of the problem, in order of first appearance.
std::vector<std::string> Groups(const MultiObjectiveProblem& problem) {
  std::vector<std::string> groups;
  for (const auto& c : problem.Constraints())
    if (std::find(groups.begin(), groups.end(), c.group) == groups.end()) groups.push_back(c.group);
  return groups;
}

std::string Unit(const std::string& unit) { return ColumnUnit(unit); }

std::vector<std::string> DesignColumns(const MultiObjectiveProblem& problem) {
  std::vector<std::string> names;
  for (const auto& v : problem.Variables()) names.push_back(v.name + "_" + Unit(v.unit));
  return names;
}

std::vector<std::string> MarginColumns(const MultiObjectiveProblem& problem) {
  std::vector<std::string> names;
  for (const auto& group : Groups(problem)) {
    std::string unit;
    for (const auto& c : problem.Constraints())
      if (c.group == group) unit = c.unit;
    names.push_back("margin." + group + "_" + Unit(unit));
  }
  return names;
}

/// Least margin (g − bound, or bound − g) of each group at constraint values g.
std::vector<double> GroupMargins(const MultiObjectiveProblem& problem, const std::vector<double>& g) {
  const auto groups = Groups(problem);
  std::vector<double> margins(groups.size(), std::numeric_limits<double>::infinity());
  const auto& constraints = problem.Constraints();
  for (std::size_t i = 0; i < constraints.size(); ++i) {
    const auto& c = constraints[i];
    const double margin = c.sense == ConstraintSense::at_least ? g[i] - c.bound : c.bound - g[i];
    const auto group = static_cast<std::size_t>(std::find(groups.begin(), groups.end(), c.group) - groups.begin());
    margins[group] = std::min(margins[group], margin);
  }
  return margins;
}

class ParetoCases : public engine::CaseSection {
 public:
  ParetoCases(const ParetoSpec& spec, const ResolvedParameters& params) : spec_(spec), problem_(BuildProblem(spec, params)) {
    layout_.objectives = problem_->NumObjectives();
    layout_.variables = problem_->NumVariables();
    layout_.groups = Groups(*problem_).size();
    layout_.epsilon_cases = EpsilonCaseCount(spec_, *problem_);
    if (spec_.Has(ParetoMethod::nsga2))
      layout_.nsga2_cases = static_cast<std::int64_t>(spec_.nsga2.population) * (1 + spec_.nsga2.generations);
    if (spec_.Has(ParetoMethod::nsga2) && spec_.polish) layout_.polish_cases = layout_.nsga2_cases;
  }

  std::vector<std::string> InputColumns() const override {
    std::vector<std::string> names = {"method_1", "primary_objective_1"};
    for (const auto& o : problem_->Objectives()) names.push_back("epsilon." + o.name);
    for (const auto& o : problem_->Objectives()) names.push_back("bounded." + o.name + "_1");
    for (const auto& d : DesignColumns(*problem_)) names.push_back("start." + d);
    names.push_back("polish_of_case_1");
    return names;
  }
  std::vector<std::string> OutputColumns() const override {
    std::vector<std::string> names;
    for (const auto& o : problem_->Objectives()) names.push_back(o.name);
    for (const auto& d : DesignColumns(*problem_)) names.push_back(d);
    for (const auto& m : MarginColumns(*problem_)) names.push_back(m);
    for (const char* n : {"violation_1", "feasible_1", "solved_1", "converged_1", "model_evaluations_1"}) names.push_back(n);
    return names;
  }
  std::int64_t CaseCount() const override { return layout_.epsilon_cases + layout_.nsga2_cases + layout_.polish_cases; }
  std::vector<double> CaseInputs(std::int64_t id) const override {
    const auto found = inputs_.find(id);
    if (found == inputs_.end()) throw std::logic_error("pareto: case " + std::to_string(id) + " was not scheduled");
    return found->second;
  }

  std::vector<double> Evaluate(std::int64_t, const std::vector<double>& inputs) const override {
    const std::size_t k = layout_.objectives;
    const std::vector<double> x(inputs.begin() + static_cast<std::ptrdiff_t>(2 + 2 * k),
                                inputs.begin() + static_cast<std::ptrdiff_t>(layout_.SourceInput()));
    EvaluatedDesign design;
    double solved = 0.0, converged = 0.0, evaluations = 1.0;
    if (inputs[0] == 0.0 || inputs[0] == 2.0) {  // an epsilon-constraint solve (of the grid, or polishing)
      EpsilonTask task;
      task.primary = static_cast<std::size_t>(inputs[1]);
      task.epsilon.assign(k, std::numeric_limits<double>::quiet_NaN());
      for (std::size_t i = 0; i < k; ++i)
        if (inputs[2 + k + i] != 0.0) task.epsilon[i] = inputs[2 + i];
      task.start = x;
      // A stop ends the solve (the case is then not recorded; --resume solves it again).
      const optimize::SolverOptions solver = StoppedBySignals(spec_.solver);
      const EpsilonPoint point = StopCaseOnSolveStopped([&] {
        return spec_.closed_loop
                   ? SolveClosedLoopEpsilon(dynamic_cast<const ClosedLoopMultiObjectiveProblem&>(*problem_),
                                            task.epsilon[dynamic_cast<const ClosedLoopMultiObjectiveProblem&>(*problem_).T90Objective()],
                                            x, solver)
                   : SolveEpsilonTask(*problem_, task, solver);
      });
      design = point.design;
      solved = point.solved ? 1.0 : 0.0;
      converged = point.converged ? 1.0 : 0.0;
      evaluations = point.model_evaluations;
    } else {
      design = EvaluateDesign(*problem_, x, spec_.solver.feasibility_tolerance);
      solved = converged = design.feasible ? 1.0 : 0.0;
    }
    if (!design.evaluated) throw std::runtime_error("the model cannot be evaluated at the design");
    std::vector<double> out = design.objectives;
    out.insert(out.end(), design.x.begin(), design.x.end());
    const auto margins = GroupMargins(*problem_, design.constraints);
    out.insert(out.end(), margins.begin(), margins.end());
    out.push_back(design.violation);
    out.push_back(design.feasible ? 1.0 : 0.0);
    out.push_back(solved);
    out.push_back(converged);
    out.push_back(evaluations);
    return out;
  }

  std::string Signature() const override {
    std::ostringstream s;
    s << "pareto " << spec_.name << "\nmethods";
    for (auto m : spec_.methods) s << ' ' << ParetoMethodName(m);
    s << "\nsolver=" << spec_.solver.algorithm << " rtol=" << FormatNumber(spec_.solver.relative_tolerance)
      << " ftol=" << FormatNumber(spec_.solver.feasibility_tolerance) << " maxeval=" << spec_.solver.max_evaluations
      << "\npoints=" << spec_.epsilon_points << "\nnsga2 population=" << spec_.nsga2.population
      << " generations=" << spec_.nsga2.generations << " seed=" << spec_.nsga2.seed
      << " pc=" << FormatNumber(spec_.nsga2.crossover_probability) << " etac=" << FormatNumber(spec_.nsga2.crossover_distribution)
      << " pm=" << FormatNumber(spec_.nsga2.mutation_probability) << " etam=" << FormatNumber(spec_.nsga2.mutation_distribution)
      << " polish=" << (spec_.polish ? 1 : 0)
      << "\ntarget=" << FormatNumber(spec_.design.target_normal_force) << " travel_points=" << spec_.design.travel_points;
    if (spec_.closed_loop) {
      const auto& d = spec_.co_design;
      s << "\nclosed_loop t90_range=" << FormatNumber(spec_.t90_least) << "," << FormatNumber(spec_.t90_greatest)
        << " aiding_spring=" << spec_.aiding_spring << " power=" << (d.power == MotorPowerMeasure::electrical ? "electrical" : "mechanical")
        << " fraction=" << FormatNumber(d.response_fraction) << " overshoot=" << FormatNumber(d.overshoot_max)
        << " band=" << FormatNumber(d.settle_band) << " settle_by=" << FormatNumber(d.settle_by) << " t0=" << FormatNumber(d.step_time)
        << " duration=" << FormatNumber(d.duration) << " integrator=" << (d.integrator == ClosedLoopIntegrator::rk4 ? "rk4" : "cvodes")
        << " rk4_step=" << FormatNumber(d.rk4_step) << " rtol=" << FormatNumber(d.relative_tolerance)
        << " atol=" << FormatNumber(d.absolute_tolerance) << " samples=" << FormatNumber(d.sample_interval) << ","
        << FormatNumber(d.response_sample_interval) << " travel_points=" << d.travel_points;
      for (const auto& scenario : d.scenarios) s << "\nscenario " << ScenarioLabel(scenario);
      for (const auto& o : spec_.closed_loop_objectives) s << "\nobjective " << o << " min";
    }
    for (const auto& o : spec_.design.objectives)
      s << "\nobjective " << o.quantity << (o.sense == ObjectiveSense::minimize ? " min" : " max") << " from "
        << FormatNumber(o.travel_from);
    for (const auto& v : problem_->Variables())
      s << "\nvariable " << v.name << " [" << FormatNumber(v.lower) << ", " << FormatNumber(v.upper) << "] start "
        << FormatNumber(v.initial) << " scale " << FormatNumber(v.scale);
    for (const auto& c : problem_->Constraints())
      s << "\nconstraint " << c.name << (c.sense == ConstraintSense::at_least ? " >= " : " <= ") << FormatNumber(c.bound)
        << " scale " << FormatNumber(c.scale);
    return s.str();
  }

  bool InputsKnownBeforeRounds() const override { return false; }  // set by the rounds
  std::vector<engine::CaseRecord> RunRounds(const engine::RoundRunner& run_round) override {
    std::vector<engine::CaseRecord> all;
    const std::size_t k = layout_.objectives;
    if (spec_.Has(ParetoMethod::epsilon_constraint) && spec_.closed_loop) RunClosedLoopEpsilon(run_round, all);
    if (spec_.Has(ParetoMethod::epsilon_constraint) && !spec_.closed_loop) {
      EpsilonConstraintPlan plan(*problem_, {spec_.epsilon_points, StartOf(*problem_)});
      std::int64_t next = 0;
      int round = 0;
      for (auto tasks = plan.Ask(); !tasks.empty(); tasks = plan.Ask()) {
        StopBetweenRounds("epsilon-constraint round", ++round);
        std::vector<std::int64_t> ids;
        for (const auto& task : tasks) {
          std::vector<double> in = {0.0, static_cast<double>(task.primary)};
          for (std::size_t i = 0; i < k; ++i) in.push_back(std::isnan(task.epsilon[i]) ? 0.0 : task.epsilon[i]);
          for (std::size_t i = 0; i < k; ++i) in.push_back(std::isnan(task.epsilon[i]) ? 0.0 : 1.0);
          in.insert(in.end(), task.start.begin(), task.start.end());
          in.push_back(-1.0);
          inputs_[next] = in;
          ids.push_back(next++);
        }
        const auto records = run_round(ids);
        std::vector<EpsilonPoint> points;
        for (const auto& r : records) {
          EpsilonPoint p;
          if (r.done) {
            p.design = DesignOf(r);
            p.solved = r.outputs[layout_.Solved()] != 0.0;
          }
          points.push_back(std::move(p));
        }
        plan.Tell(points);
        all.insert(all.end(), records.begin(), records.end());
      }
    }
    if (spec_.Has(ParetoMethod::nsga2)) {
      std::vector<double> lower, upper;
      for (const auto& v : problem_->Variables()) {
        lower.push_back(v.lower);
        upper.push_back(v.upper);
      }
      Nsga2 loop(lower, upper, spec_.nsga2);
      std::int64_t next = layout_.epsilon_cases;
      std::vector<engine::CaseRecord> individuals;
      int generation = 0;
      for (auto designs = loop.Ask(); !designs.empty(); designs = loop.Ask()) {
        StopBetweenRounds("NSGA-II generation", generation++);
        std::vector<std::int64_t> ids;
        for (const auto& x : designs) {
          std::vector<double> in(2 + 2 * k, 0.0);
          in[0] = 1.0;
          in.insert(in.end(), x.begin(), x.end());
          in.push_back(-1.0);
          inputs_[next] = in;
          ids.push_back(next++);
        }
        const auto records = run_round(ids);
        std::vector<Nsga2Fitness> fitness;
        for (const auto& r : records) {
          Nsga2Fitness f;
          if (r.done) {
            const auto design = DesignOf(r);
            f = FitnessOf(*problem_, design);
          } else {
            f.violation = std::numeric_limits<double>::infinity();
          }
          fitness.push_back(std::move(f));
        }
        loop.Tell(fitness);
        all.insert(all.end(), records.begin(), records.end());
        individuals.insert(individuals.end(), records.begin(), records.end());
      }
      if (spec_.polish) {
        StopBetweenRounds("the polishing solves", -1);
        PolishNsga2Front(run_round, individuals, all);
      }
    }
    std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
    return all;
  }

 private:
  /// Between two rounds (the engine itself stops between the cases of a round): a stop
  /// request ends the section here, every earlier round's cases committed. `number` < 0: the
  /// round is named by `what` alone.
  void StopBetweenRounds(const char* what, int number) const {
    if (StopSignal() == 0) return;
    ThrowIfStopRequested("in pareto '" + spec_.name + "' before " + what + (number >= 0 ? " " + std::to_string(number) : std::string()) +
                         " (" + std::to_string(inputs_.size()) + " of at most " + std::to_string(CaseCount()) + " cases done)");
  }

  /// The closed-loop ε grid as two chains that meet in the middle: one from the loose end
  /// (t90 ≤ greatest), one from the tight end, each solve warm-started from its chain's last
  /// solved optimum (the paper's design until there is one); a round holds one solve per chain.
  void RunClosedLoopEpsilon(const engine::RoundRunner& run_round, std::vector<engine::CaseRecord>& all) {
    const std::size_t k = layout_.objectives;
    const auto& problem = dynamic_cast<const ClosedLoopMultiObjectiveProblem&>(*problem_);
    const auto points = static_cast<std::size_t>(spec_.epsilon_points);
    std::vector<double> chain_start[2] = {StartOf(problem), StartOf(problem)};
    std::int64_t next = 0;
    for (std::size_t low = 0, high = points - 1; low <= high && high < points; ++low, --high) {
      StopBetweenRounds("epsilon-constraint round", static_cast<int>(low) + 1);
      std::vector<std::size_t> grid = {low};
      if (high != low) grid.push_back(high);
      std::vector<std::int64_t> ids;
      for (std::size_t c = 0; c < grid.size(); ++c) {
        std::vector<double> in = {0.0, static_cast<double>(problem.PowerObjective())};
        for (std::size_t i = 0; i < k; ++i) in.push_back(i == problem.T90Objective() ? ClosedLoopEpsilon(spec_, grid[c]) : 0.0);
        for (std::size_t i = 0; i < k; ++i) in.push_back(i == problem.T90Objective() ? 1.0 : 0.0);
        in.insert(in.end(), chain_start[c].begin(), chain_start[c].end());
        in.push_back(-1.0);
        inputs_[next] = in;
        ids.push_back(next++);
      }
      const auto records = run_round(ids);
      for (std::size_t c = 0; c < records.size(); ++c)
        if (records[c].done && records[c].outputs[layout_.Solved()] != 0.0) chain_start[c] = DesignOf(records[c]).x;
      all.insert(all.end(), records.begin(), records.end());
      if (high == 0) break;
    }
  }

  /// One round: an epsilon-constraint solve from each point of NSGA-II's front (the feasible,
  /// non-dominated designs of every generation, as the products compute it), ε at the point's
  /// own objective values (PolishTask); the products accept or reject each result.
  void PolishNsga2Front(const engine::RoundRunner& run_round, const std::vector<engine::CaseRecord>& individuals,
                        std::vector<engine::CaseRecord>& all) {
    const std::size_t k = layout_.objectives;
    std::vector<const engine::CaseRecord*> done;
    std::vector<EvaluatedDesign> designs;
    for (const auto& r : individuals)
      if (r.done) {
        done.push_back(&r);
        designs.push_back(DesignOf(r));
      }
    std::int64_t next = layout_.epsilon_cases + layout_.nsga2_cases;
    std::vector<std::int64_t> ids;
    for (std::size_t i : FrontOf(*problem_, designs)) {
      const EpsilonTask task = PolishTask(*problem_, designs[i]);
      std::vector<double> in = {2.0, static_cast<double>(task.primary)};
      for (std::size_t j = 0; j < k; ++j) in.push_back(std::isnan(task.epsilon[j]) ? 0.0 : task.epsilon[j]);
      for (std::size_t j = 0; j < k; ++j) in.push_back(std::isnan(task.epsilon[j]) ? 0.0 : 1.0);
      in.insert(in.end(), task.start.begin(), task.start.end());
      in.push_back(static_cast<double>(done[i]->id));
      inputs_[next] = in;
      ids.push_back(next++);
    }
    if (ids.empty()) return;
    const auto records = run_round(ids);
    all.insert(all.end(), records.begin(), records.end());
  }

  EvaluatedDesign DesignOf(const engine::CaseRecord& r) const {
    EvaluatedDesign d;
    d.evaluated = true;
    d.objectives.assign(r.outputs.begin(), r.outputs.begin() + static_cast<std::ptrdiff_t>(layout_.objectives));
    d.x.assign(r.outputs.begin() + static_cast<std::ptrdiff_t>(layout_.Design()),
               r.outputs.begin() + static_cast<std::ptrdiff_t>(layout_.Margin()));
    d.violation = r.outputs[layout_.Violation()];
    d.feasible = r.outputs[layout_.Feasible()] != 0.0;
    return d;
  }

  ParetoSpec spec_;
  std::unique_ptr<MultiObjectiveProblem> problem_;
  Layout layout_;
  std::map<std::int64_t, std::vector<double>> inputs_;
};

}  // namespace

// --- reading -----------------------------------------------------------------------------

namespace {

bool IsClosedLoopQuantity(const std::string& quantity) {
  const auto names = ClosedLoopObjectiveQuantities();
  return std::find(names.begin(), names.end(), quantity) != names.end();
}

/// The closed-loop front's keys: t90_range_ms = [least, greatest] and [pareto.co_design]
/// (an [[optimize]] co_design table without name, solvers and response_time_max_ms).
void ReadClosedLoop(const TomlContext& c, ParetoSpec& spec, const ResolvedParameters& params) {
  for (const char* key : {"variable", "constraint", "diaphragm", "target_normal_force_N", "travel_points"})
    if (const toml::node* node = c.table.get(key))
      throw InputError(c.Where(node) + c.Field(key) + ": not for the closed-loop front; allowed: in [" + c.Field("co_design") +
                       "] (variables, scenarios, constraints, travel_points)");
  const toml::table* table = c.Table("co_design");
  if (!table)
    throw InputError(c.Where(nullptr) + c.Field("co_design") + ": missing; the closed-loop objectives need [" + c.Field("co_design") +
                     "] (Problem 3a's variables, scenarios and constraints, as in [[optimize]] problem = \"co_design\")");
  const TomlContext d{*table, c.file, c.Field("co_design")};
  for (const std::string& key : WithSolverKeys({"name", "problem", "response_time_max_ms"}))
    if (const toml::node* node = table->get(key))
      throw InputError(d.Where(node) + d.Field(key) + ": not in [" + d.path + "]; allowed: the solver in [" + c.Field("epsilon_constraint") +
                       "], feasibility_tolerance in [" + c.path + "], the t90 bound from t90_range_ms");
  const OptimizeSectionSpec co_design = ReadCoDesignSpec(d, true);
  CheckTargetNormalForceReach(d, params, co_design);  // a scenario target beyond reach: exit 2, before any case
  spec.co_design = WithUserDiaphragm(co_design.co_design, params);
  spec.aiding_spring = co_design.aiding_spring;

  const toml::node* node = c.table.get("t90_range_ms");
  const double window_ms = (spec.co_design.duration - spec.co_design.step_time) * 1e3;
  const std::string allowed = "; allowed: [least, greatest] in ms with 0 < least < greatest < duration_s - step_time_s = " +
                              FormatNumber(window_ms) + " ms";
  if (!node)
    throw InputError(c.Where(nullptr) + c.Field("t90_range_ms") +
                     ": missing; the t90_s objective needs the range of its epsilon bounds (t90 has no gradient, so its fast end "
                     "cannot be found by minimising it)" + allowed);
  const toml::array* array = node->as_array();
  std::vector<double> range;
  if (array)
    for (const auto& element : *array)
      if (const auto value = element.value<double>()) range.push_back(*value);
  if (!array || array->size() != 2 || range.size() != 2 || !(range[0] > 0.0 && range[0] < range[1] && range[1] < window_ms))
    throw InputError(c.Where(node) + c.Field("t90_range_ms") + ": expected two numbers" + allowed);
  spec.t90_least = range[0] * 1e-3;
  spec.t90_greatest = range[1] * 1e-3;
  spec.co_design.response_time_max = spec.t90_greatest;
}

// The keys of a [[pareto]] section, [pareto.epsilon_constraint], [pareto.nsga2] and an
// [[pareto.objective]], declared once (studies/io/setting_fields.hpp); defaults: the structs'
// initialisers and ParetoDefaults()'s solver. [pareto.co_design] is an [[optimize]] co_design
// table without name, problem, solver settings and response_time_max_ms (its keys: the
// [[optimize]] field lists); variable and constraint are those of [[optimize]]. Rules between
// keys (the front's kind, a sense a quantity allows, a population multiple of 4) stay in
// ReadParetoSpec.
constexpr const char* kParetoDiaphragmNames[] = {"upward", "downward"};
constexpr auto kParetoFields = [](ParetoSpec& spec, auto&& visit) {
  visit(spec.name, SettingInfo{.key = "name", .presence = Presence::required, .description = "output sub-folder"});
  visit(spec.title, SettingInfo{.key = "title", .description = "plot title"});
  visit(spec.diaphragm, SettingInfo{.key = "diaphragm", .values = kParetoDiaphragmNames, .description = "its laws replace the study's diaphragm's; the diaphragm.* values you set are kept"});
  ReadBySection by_section;
  visit(by_section, BySectionSetting("methods", "array of strings",
                                     "`epsilon_constraint`, `nsga2`, each once; default both"));
  visit(by_section, BySectionSetting("reference_point", "array of numbers, the objectives' units",
                                     "of the hypervolume, one per objective; default automatic"));
  visit(by_section, BySectionSetting("objective", "array of tables",
                                     "2 or 3 objectives, all quasi-static or all closed-loop (`objective[].` below)",
                                     Presence::required));
  visit(by_section, BySectionSetting("epsilon_constraint", "table", "`epsilon_constraint.` below"));
  visit(by_section, BySectionSetting("nsga2", "table", "`nsga2.` below"));
  visit(by_section, BySectionSetting("variable", "array of tables",
                                     "quasi-static front: actuator parameters, as [[optimize]]'s `variable[]`",
                                     Presence::by_rule));
  visit(by_section, BySectionSetting("constraint", "array of tables",
                                     "quasi-static front: as [[optimize]]'s `constraint[]`"));
  visit(by_section, BySectionSetting("t90_range_ms", "array of two numbers, ms",
                                     "closed-loop front, required there: [least, greatest] of the t90 bounds, "
                                     "0 < least < greatest < duration_s - step_time_s", Presence::by_rule));
  visit(by_section, BySectionSetting("co_design", "table",
                                     "closed-loop front, required there: Problem 3a's keys (`co_design.` below)",
                                     Presence::by_rule));
  visit(spec.design.target_normal_force, SettingInfo{.key = "target_normal_force_N",
                                                     .unit = "N",
                                                     .lower = 1.0,
                                                     .upper = 1e5,
                                                     .description = "quasi-static front: Fn at the end of the engagement travel"});
  visit(spec.design.travel_points, SettingInfo{.key = "travel_points",
                                               .lower = 3,
                                               .upper = 2001,
                                               .description = "quasi-static front: grid of the constraints over the travel"});
  visit(spec.solver.feasibility_tolerance, SettingInfo{.key = "feasibility_tolerance",
                                                       .lower = 1e-12,
                                                       .upper = 1e-2,
                                                       .description = "scaled violation that still counts as met"});
};
constexpr const char* kEpsilonSolverNames[] = {"slsqp", "ipopt"};
constexpr auto kEpsilonConstraintFields = [](ParetoSpec& spec, auto&& visit) {
  visit(spec.solver.algorithm, SettingInfo{.key = "solver", .values = kEpsilonSolverNames, .description = "of every epsilon problem"});
  visit(spec.epsilon_points, SettingInfo{.key = "points",
                                         .lower = 2,
                                         .upper = 1000,
                                         .description = "epsilon values per bounded objective; at most 30 with three objectives"});
  visit(spec.solver.relative_tolerance, SettingInfo{.key = "relative_tolerance", .lower = 1e-14, .upper = 1e-2, .description = "of the solver"});
  visit(spec.solver.max_evaluations, SettingInfo{.key = "max_evaluations", .lower = 10, .upper = 100000, .description = "per epsilon problem"});
};
constexpr auto kNsga2Fields = [](optimize::Nsga2Options& o, auto&& visit) {
  ReadBySection by_section;
  visit(by_section, BySectionSetting("polish", "bool",
                                     "polish the final front by SLSQP; default true for a quasi-static front, false "
                                     "(and only false) for the closed loop"));
  visit(o.population, SettingInfo{.key = "population", .lower = 8, .upper = 10000, .description = "N, a multiple of 4"});
  visit(o.generations, SettingInfo{.key = "generations",
                                   .lower = 0,
                                   .upper = 100000,
                                   .description = "after the initial population; population x (generations + 1) <= 1e7"});
  visit(o.seed, SettingInfo{.key = "seed", .lower = 0, .upper = 4294967295.0, .description = "seeds the whole run"});
  visit(o.crossover_probability, SettingInfo{.key = "crossover_probability", .lower = 0.0, .upper = 1.0, .description = "p_c"});
  visit(o.crossover_distribution, SettingInfo{.key = "crossover_distribution", .lower = 1.0, .upper = 100.0, .description = "eta_c"});
  std::optional<double> mutation_probability;  // < 0 inside: 1/n
  if (o.mutation_probability >= 0.0) mutation_probability = o.mutation_probability;
  visit(mutation_probability, SettingInfo{.key = "mutation_probability",
                                          .lower = 0.0,
                                          .upper = 1.0,
                                          .description = "p_m per variable; default 1/n (n variables)"});
  if (mutation_probability) o.mutation_probability = *mutation_probability;
  visit(o.mutation_distribution, SettingInfo{.key = "mutation_distribution", .lower = 1.0, .upper = 100.0, .description = "eta_m"});
};
// An objective. The sense's default is the one its quantity allows (minimize when either).
constexpr const char* kParetoSenseNames[] = {"minimize", "maximize"};
struct ParetoObjectiveSettings {
  std::string quantity;
  std::optional<std::string> sense;
  double travel_from_mm = 0.0;  ///< in mm in the file (m inside)
};
constexpr auto kParetoObjectiveFields = [](ParetoObjectiveSettings& o, auto&& visit) {
  visit(o.quantity, SettingInfo{.key = "quantity",
                                .presence = Presence::required,
                                .description = "a quasi-static or closed-loop objective quantity ([objectives](pareto.md#objectives))"});
  visit(o.sense, SettingInfo{.key = "sense",
                             .values = kParetoSenseNames,
                             .description = "default the one the quantity allows, minimize when either"});
  visit(o.travel_from_mm, SettingInfo{.key = "travel_from_mm",
                                      .unit = "mm",
                                      .lower = 0.0,
                                      .upper = 100.0,
                                      .description = "min_fail_safe_margin_N only: start of the travel range"});
};

// The epsilon-constraint solver's defaults, set before the section is read.
ParetoSpec ParetoDefaults() {
  ParetoSpec spec;
  spec.solver.algorithm = "slsqp";
  spec.solver.relative_tolerance = 1e-8;
  spec.solver.max_evaluations = 500;
  return spec;
}

}  // namespace

ParetoSpec ReadParetoSpec(const TomlContext& c, const ResolvedParameters& params) {
  ParetoSpec spec = ParetoDefaults();
  ReadSettings(c, spec, kParetoFields);
  spec.where = c.Where(nullptr) + c.path;

  // Methods.
  spec.methods = {ParetoMethod::epsilon_constraint, ParetoMethod::nsga2};
  if (const toml::node* node = c.table.get("methods")) {
    const toml::array* array = node->as_array();
    if (!array || array->empty())
      throw InputError(c.Where(node) + c.Field("methods") + ": expected a non-empty array; allowed: epsilon_constraint, nsga2");
    spec.methods.clear();
    for (const auto& element : *array) {
      const auto* name = element.as_string();
      const std::string text = name ? name->get() : "";
      ParetoMethod method;
      if (text == "epsilon_constraint") method = ParetoMethod::epsilon_constraint;
      else if (text == "nsga2") method = ParetoMethod::nsga2;
      else throw InputError(c.Where(&element) + c.Field("methods") + ": '" + text + "'; allowed: epsilon_constraint, nsga2");
      if (spec.Has(method)) throw InputError(c.Where(&element) + c.Field("methods") + ": '" + text + "' twice; allowed: each once");
      spec.methods.push_back(method);
    }
  }

  // Objectives.
  const toml::array* objectives = ArrayOfTables(c, "objective");
  const std::size_t count = objectives ? objectives->size() : 0;
  if (count < 2 || count > kMaxObjectives)
    throw InputError((objectives && !objectives->empty() ? c.Where(&(*objectives)[0]) : c.Where(nullptr)) + c.Field("objective") +
                     ": " + std::to_string(count) + " given; allowed: 2 or 3");
  std::vector<const toml::node*> quantity_nodes;
  for (std::size_t i = 0; i < count; ++i) {
    const TomlContext o = Element(c, *objectives, i, "objective");
    ParetoObjectiveSettings settings;
    ReadSettings(o, settings, kParetoObjectiveFields);
    QuasiStaticObjectiveChoice choice;
    choice.quantity = settings.quantity;
    const toml::node* quantity_node = o.table.get("quantity");
    quantity_nodes.push_back(quantity_node);
    auto quantities = QuasiStaticObjectiveQuantities();
    for (const auto& q : ClosedLoopObjectiveQuantities()) quantities.push_back(q);
    if (std::find(quantities.begin(), quantities.end(), choice.quantity) == quantities.end())
      throw InputError(o.Where(quantity_node) + o.Field("quantity") + ": '" + choice.quantity + "' is no objective quantity; allowed: " +
                       JoinNames(quantities));
    const bool closed_loop = IsClosedLoopQuantity(choice.quantity);
    const std::string allowed = closed_loop ? "minimize" : AllowedSense(choice.quantity);
    const std::string sense = settings.sense.value_or(allowed == "maximize" ? "maximize" : "minimize");
    choice.sense = sense == "minimize" ? ObjectiveSense::minimize : ObjectiveSense::maximize;
    if (allowed != "either" && allowed != sense)
      throw InputError(o.Where(o.table.get("sense")) + o.Field("sense") + ": " + choice.quantity + " can only be " + allowed + "d; allowed: " +
                       allowed);
    if (o.table.get("travel_from_mm")) {
      if (choice.quantity != "min_fail_safe_margin_N")
        throw InputError(o.Where(o.table.get("travel_from_mm")) + o.Field("travel_from_mm") +
                         ": only for min_fail_safe_margin_N");
      choice.travel_from = settings.travel_from_mm * 1e-3;
    }
    for (std::size_t j = 0; j < spec.design.objectives.size(); ++j)
      if (spec.design.objectives[j].quantity == choice.quantity)
        throw InputError(o.Where(quantity_node) + o.Field("quantity") + ": '" + choice.quantity + "' is already objective[" +
                         std::to_string(j + 1) + "]; allowed: each quantity once");
    if (i > 0 && closed_loop != spec.closed_loop)
      throw InputError(o.Where(quantity_node) + o.Field("quantity") + ": '" + choice.quantity +
                       "' mixes closed-loop and quasi-static objectives; allowed: " +
                       JoinNames(spec.closed_loop ? ClosedLoopObjectiveQuantities() : QuasiStaticObjectiveQuantities()));
    spec.closed_loop = closed_loop;
    if (closed_loop) spec.closed_loop_objectives.push_back(choice.quantity);
    else spec.design.objectives.push_back(choice);
  }
  if (spec.closed_loop) ReadClosedLoop(c, spec, params);
  if (spec.diaphragm) CheckSectionDiaphragm(params, *spec.diaphragm, c.Where(c.table.get("diaphragm")) + c.Field("diaphragm"));
  if (!spec.closed_loop) spec.design.variables = ReadDesignVariables(c, DesignVariableKind::actuator);
  if (!spec.closed_loop) spec.design.constraints = ReadQuasiStaticConstraints(c);
  // The quasi-static front's target beyond the diaphragm's reach: exit 2 at its key, before any case.
  if (!spec.closed_loop && !optimize::VariesDiaphragm(spec.design.variables))
    CheckDesignTargetReach(c, params, spec.diaphragm, spec.design.target_normal_force);
  for (std::size_t i = 0; i < spec.design.objectives.size(); ++i) {
    const std::string underlying = UnderlyingQuantity(spec.design.objectives[i].quantity);
    for (const auto& constraint : spec.design.constraints)
      if (constraint.quantity == underlying) {
        const TomlContext o = Element(c, *objectives, i, "objective");
        throw InputError(o.Where(quantity_nodes[i]) + o.Field("quantity") + ": '" + spec.design.objectives[i].quantity +
                         "' is made of " + underlying + ", which constraint '" + constraint.name +
                         "' bounds; allowed: an objective or a constraint, not both");
      }
  }

  // Epsilon-constraint options (the solver's defaults: ParetoDefaults()).
  if (const toml::table* table = c.Table("epsilon_constraint")) {
    const TomlContext e{*table, c.file, c.Field("epsilon_constraint")};
    ReadSettings(e, spec, kEpsilonConstraintFields);
    if (count == 3 && spec.epsilon_points > 30)
      throw InputError(e.Where(table->get("points")) + e.Field("points") + ": " + std::to_string(spec.epsilon_points) +
                       " is out of range for three objectives (points² ε-problems); allowed [2, 30]");
  }
  // Polishing needs exact gradients of both objectives: the closed loop's t90 has none.
  spec.polish = !spec.closed_loop;
  if (const toml::table* table = c.Table("nsga2")) {
    const TomlContext g{*table, c.file, c.Field("nsga2")};
    ReadSettings(g, spec.nsga2, kNsga2Fields);
    if (const auto polish = g.Boolean("polish")) {
      if (*polish && spec.closed_loop)
        throw InputError(g.Where(table->get("polish")) + g.Field("polish") +
                         ": not for the closed-loop front (t90 has no gradient to polish with); allowed: false");
      spec.polish = *polish;
    }
    if (spec.nsga2.population % 4 != 0)
      throw InputError(g.Where(table->get("population")) + g.Field("population") + ": " + std::to_string(spec.nsga2.population) +
                       " is no multiple of 4; allowed: 8, 12, 16, ...");
    if (static_cast<long long>(spec.nsga2.population) * (spec.nsga2.generations + 1) > 10000000)
      throw InputError(g.Where(table->get("generations")) + g.Field("generations") +
                       ": population × (generations + 1) exceeds 1e7 evaluations");
  }
  if (const toml::node* node = c.table.get("reference_point")) {
    const toml::array* array = node->as_array();
    if (!array || array->size() != count)
      throw InputError(c.Where(node) + c.Field("reference_point") + ": expected " + std::to_string(count) +
                       " numbers, one per objective, in the objectives' units");
    for (const auto& element : *array) {
      const auto value = element.value<double>();
      if (!value || !std::isfinite(*value))
        throw InputError(c.Where(&element) + c.Field("reference_point") + ": expected a finite number");
      spec.reference_point.push_back(*value);
    }
  }
  BuildProblem(spec, params);  // refuses what only the model can tell (a start it cannot evaluate)
  return spec;
}

std::unique_ptr<QuasiStaticMultiObjectiveProblem> MakeParetoProblem(const ParetoSpec& spec, const ResolvedParameters& params) {
  return BuildQuasiStaticProblem(spec, params);
}

std::unique_ptr<engine::CaseSection> MakeParetoCases(const ParetoSpec& spec, const ResolvedParameters& params) {
  return std::make_unique<ParetoCases>(spec, params);
}

// --- products ----------------------------------------------------------------------------

namespace {

struct MethodPoints {
  std::vector<const engine::CaseRecord*> records;  ///< done cases of the method, by id
  std::vector<EvaluatedDesign> designs;
  std::vector<std::size_t> front;                  ///< indices into designs: feasible, non-dominated
  // NSGA-II's polishing, per design: the solve's case id (−1: none), whether it moved the point,
  // the objectives as NSGA-II found them.
  std::vector<std::int64_t> polish_case;
  std::vector<bool> moved;
  std::vector<std::vector<double>> found_objectives;
  long long model_evaluations = 0;
  double evaluation_time_s = 0.0;                  ///< Σ case wall times
  double critical_path_s = 0.0;                    ///< Σ over rounds of the longest case of the round
  std::int64_t cases = 0, failed = 0;
};

std::string ActiveList(const MultiObjectiveProblem& problem, const EvaluatedDesign& d, double tolerance) {
  std::vector<std::string> active;
  const auto groups = Groups(problem);
  const auto& constraints = problem.Constraints();
  std::set<std::string> seen;
  for (std::size_t i = 0; i < constraints.size(); ++i) {
    const auto& c = constraints[i];
    const double margin = c.sense == ConstraintSense::at_least ? d.constraints[i] - c.bound : c.bound - d.constraints[i];
    if (std::abs(margin) <= tolerance * c.scale && seen.insert(c.group).second) active.push_back(c.group);
  }
  const auto& variables = problem.Variables();
  for (std::size_t j = 0; j < variables.size(); ++j) {
    const auto& v = variables[j];
    const double width = v.upper - v.lower;
    if (d.x[j] <= v.lower + tolerance * width) active.push_back(v.name + "@lower");
    else if (d.x[j] >= v.upper - tolerance * width) active.push_back(v.name + "@upper");
  }
  std::string text;
  for (const auto& a : active) text += (text.empty() ? "" : ";") + a;
  return text;
}

Json ObjectivesJson(const MultiObjectiveProblem& problem, const std::vector<double>& values) {
  Json j = Json::object();
  for (std::size_t i = 0; i < values.size(); ++i) j[problem.Objectives()[i].name] = values[i];
  return j;
}

Json DesignJson(const MultiObjectiveProblem& problem, const std::vector<double>& x) {
  Json j = Json::object();
  for (std::size_t i = 0; i < x.size(); ++i) j[problem.Variables()[i].name] = x[i];
  return j;
}

}  // namespace

Json WriteParetoProducts(const ParetoSpec& spec, const ResolvedParameters& params,
                         const std::vector<engine::CaseRecord>& records_by_id, const OutputDirectory& out,
                         const std::string& folder) {
  const std::string prefix = folder.empty() ? "" : folder + "/";
  const auto problem = BuildProblem(spec, params);
  const std::size_t k = problem->NumObjectives(), n = problem->NumVariables();
  const double tolerance = spec.solver.active_tolerance;
  Layout layout;
  layout.objectives = k;
  layout.variables = n;
  layout.groups = Groups(*problem).size();
  const std::int64_t epsilon_cases = EpsilonCaseCount(spec, *problem);
  const std::int64_t nsga2_end =
      epsilon_cases + (spec.Has(ParetoMethod::nsga2) ? static_cast<std::int64_t>(spec.nsga2.population) * (1 + spec.nsga2.generations) : 0);
  const auto anchors = static_cast<std::int64_t>(AnchorCount(spec, *problem));
  struct PolishRun {
    std::vector<const engine::CaseRecord*> records;  ///< done polishing solves
    std::int64_t cases = 0, failed = 0;
    long long model_evaluations = 0;
    double evaluation_time_s = 0.0, critical_path_s = 0.0;  ///< one round: its longest case
  } polish;

  // Each method's points, re-assessed on the problem (constraint values for the active sets).
  std::map<ParetoMethod, MethodPoints> methods;
  std::map<std::pair<ParetoMethod, std::int64_t>, double> round_longest;  // (method, round) → longest case [s]
  for (const auto& r : records_by_id) {
    if (r.id >= nsga2_end) {  // a polishing solve of NSGA-II's front
      ++polish.cases;
      polish.evaluation_time_s += r.seconds;
      polish.critical_path_s = std::max(polish.critical_path_s, r.seconds);
      if (!r.done) ++polish.failed;
      else {
        polish.model_evaluations += static_cast<long long>(r.outputs[layout.Evaluations()]);
        polish.records.push_back(&r);
      }
      continue;
    }
    const ParetoMethod method = r.id < epsilon_cases ? ParetoMethod::epsilon_constraint : ParetoMethod::nsga2;
    auto& m = methods[method];
    ++m.cases;
    m.evaluation_time_s += r.seconds;
    // Rounds: the k anchors, then pairs of chain solves; NSGA-II generations of N cases.
    const std::int64_t round = method == ParetoMethod::epsilon_constraint
                                   ? (r.id < anchors ? 0 : 1 + (r.id - anchors) / 2)
                                   : (r.id - epsilon_cases) / spec.nsga2.population;
    double& longest = round_longest[{method, round}];
    longest = std::max(longest, r.seconds);
    if (!r.done) {
      ++m.failed;
      continue;
    }
    m.model_evaluations += static_cast<long long>(r.outputs[layout.Evaluations()]);
    const std::vector<double> x(r.outputs.begin() + static_cast<std::ptrdiff_t>(layout.Design()),
                                r.outputs.begin() + static_cast<std::ptrdiff_t>(layout.Margin()));
    m.records.push_back(&r);
    m.designs.push_back(EvaluateDesign(*problem, x, spec.solver.feasibility_tolerance));
  }
  for (const auto& [key, longest] : round_longest) methods[key.first].critical_path_s += longest;
  for (auto& [method, m] : methods) {
    m.front = FrontOf(*problem, m.designs);
    m.polish_case.assign(m.designs.size(), -1);
    m.moved.assign(m.designs.size(), false);
    for (const auto& d : m.designs) m.found_objectives.push_back(d.objectives);
  }

  // NSGA-II's front polished: each point replaced by its polishing solve's optimum when that is
  // feasible and no worse in any objective (PolishAccepted; re-assessed here like every point),
  // then the non-dominated subset of the polished points is the front.
  std::size_t front_points_found = 0;
  double hypervolume_found = 0.0;  // against the final reference point, below
  std::vector<std::vector<double>> found_front;
  if (methods.count(ParetoMethod::nsga2)) {
    auto& m = methods.at(ParetoMethod::nsga2);
    front_points_found = m.front.size();
    for (std::size_t i : m.front) found_front.push_back(MinimizationForm(*problem, m.designs[i].objectives));
    std::map<std::int64_t, std::size_t> index_of;
    for (std::size_t i = 0; i < m.records.size(); ++i) index_of[m.records[i]->id] = i;
    for (const auto* r : polish.records) {
      const auto found = index_of.find(static_cast<std::int64_t>(r->inputs[layout.SourceInput()]));
      if (found == index_of.end()) continue;
      const std::size_t i = found->second;
      const std::vector<double> x(r->outputs.begin() + static_cast<std::ptrdiff_t>(layout.Design()),
                                  r->outputs.begin() + static_cast<std::ptrdiff_t>(layout.Margin()));
      const EvaluatedDesign polished = EvaluateDesign(*problem, x, spec.solver.feasibility_tolerance);
      m.polish_case[i] = r->id;
      if (PolishAccepted(*problem, m.designs[i], polished, spec.solver.feasibility_tolerance)) {
        m.designs[i] = polished;
        m.moved[i] = true;
      }
    }
    if (!polish.records.empty()) {
      std::vector<EvaluatedDesign> points;
      for (std::size_t i : m.front) points.push_back(m.designs[i]);
      std::vector<std::size_t> front;
      for (std::size_t q : FrontOf(*problem, points)) front.push_back(m.front[q]);
      m.front = front;
    }
  }

  // The combined front (best known) and the reference point.
  std::vector<std::pair<ParetoMethod, std::size_t>> combined_source;
  std::vector<std::vector<double>> combined;
  for (const auto& [method, m] : methods)
    for (std::size_t i : m.front) {
      combined_source.push_back({method, i});
      combined.push_back(MinimizationForm(*problem, m.designs[i].objectives));
    }
  const auto combined_index = NonDominated(combined);
  std::vector<std::vector<double>> best_front;
  for (std::size_t i : combined_index) best_front.push_back(combined[i]);
  std::vector<double> reference(k, 0.0);  // minimisation form
  std::string reference_source = "given";
  if (!spec.reference_point.empty()) {
    for (std::size_t i = 0; i < k; ++i) reference[i] = MinimizationSign(problem->Objectives()[i]) * spec.reference_point[i];
  } else if (!best_front.empty()) {
    reference_source = "worst value over the fronts + 10 % of their range";
    const auto ideal = IdealPoint(combined), nadir = NadirPoint(combined);
    for (std::size_t i = 0; i < k; ++i) {
      const double range = nadir[i] > ideal[i] ? nadir[i] - ideal[i] : std::max(1e-12, std::abs(nadir[i]));
      reference[i] = nadir[i] + kReferenceMargin * range;
    }
  }
  std::vector<double> reference_units(k);
  for (std::size_t i = 0; i < k; ++i) reference_units[i] = MinimizationSign(problem->Objectives()[i]) * reference[i];
  const double best_hypervolume = Hypervolume(best_front, reference);
  hypervolume_found = Hypervolume(found_front, reference);

  // CSV of a set of points.
  const auto header = [&]() {
    std::ostringstream h;
    h << "method,case_id";
    for (const auto& o : problem->Objectives()) h << ',' << o.name;
    for (const auto& d : DesignColumns(*problem)) h << ',' << d;
    for (const auto& mcol : MarginColumns(*problem)) h << ',' << mcol;
    h << ",knee,active,polish,polish_case_id";
    for (const auto& o : problem->Objectives()) h << ",moved." << o.name;
    h << '\n';
    return h.str();
  };
  const auto row = [&](ParetoMethod method, const MethodPoints& m, std::size_t i, bool knee) {
    std::ostringstream r;
    const auto& d = m.designs[i];
    r << ParetoMethodName(method) << ',' << m.records[i]->id;
    for (double v : d.objectives) r << ',' << FormatNumber(v);
    for (double v : d.x) r << ',' << FormatNumber(v);
    for (double v : GroupMargins(*problem, d.constraints)) r << ',' << FormatNumber(v);
    r << ',' << (knee ? 1 : 0) << ',' << ActiveList(*problem, d, tolerance);
    // polish: "moved" (the polishing solve's optimum replaced NSGA-II's point), "kept" (it
    // found nothing better, or failed), "none" (not polished); moved.<q>: polished − found.
    const bool polished = m.polish_case[i] >= 0;
    r << ',' << (m.moved[i] ? "moved" : (polished ? "kept" : "none")) << ',' << m.polish_case[i];
    for (std::size_t o = 0; o < k; ++o) r << ',' << FormatNumber(d.objectives[o] - m.found_objectives[i][o]);
    r << '\n';
    return r.str();
  };

  std::vector<std::string> files;
  Json methods_json = Json::object();
  for (const auto& [method, m] : methods) {
    std::vector<std::vector<double>> front;
    for (std::size_t i : m.front) front.push_back(MinimizationForm(*problem, m.designs[i].objectives));
    const auto knee = KneePoint(front);
    std::string csv = header();
    for (std::size_t q = 0; q < m.front.size(); ++q) csv += row(method, m, m.front[q], knee && *knee == q);
    const std::string file = std::string("front_") + ParetoMethodName(method) + ".csv";
    out.Write(prefix + file, csv);
    files.push_back(prefix + file);
    const double hv = Hypervolume(front, reference);
    Json j = {{"front_points", m.front.size()},
              {"cases", m.cases},
              {"failed_cases", m.failed},
              {"model_evaluations", m.model_evaluations},
              {"evaluation_time_s", m.evaluation_time_s},
              {"critical_path_s", m.critical_path_s},
              {"hypervolume", hv},
              {"hypervolume_ratio_to_best_known", best_hypervolume > 0.0 ? hv / best_hypervolume : 0.0}};
    if (knee) {
      const auto& d = m.designs[m.front[*knee]];
      j["knee"] = {{"case_id", m.records[m.front[*knee]]->id}, {"objectives", ObjectivesJson(*problem, d.objectives)},
                   {"design", DesignJson(*problem, d.x)}};
    }
    if (method == ParetoMethod::epsilon_constraint) {
      Json anchor_json = Json::array();
      for (std::size_t a = 0; a < m.designs.size() && m.records[a]->id < anchors; ++a)
        anchor_json.push_back({{"optimum_of", problem->Objectives()[static_cast<std::size_t>(m.records[a]->id)].name},
                           {"feasible", m.designs[a].feasible},
                           {"objectives", ObjectivesJson(*problem, m.designs[a].objectives)},
                           {"design", DesignJson(*problem, m.designs[a].x)}});
      if (spec.closed_loop && !m.records.empty() && m.records[0]->id == 0)  // the loosest ε: Problem 3a at t90 ≤ greatest
        anchor_json.push_back({{"optimum_of", problem->Objectives()[1 - dynamic_cast<const ClosedLoopMultiObjectiveProblem&>(*problem).T90Objective()].name +
                                                  " with t90_s <= " + FormatNumber(spec.t90_greatest) + " (Problem 3a)"},
                               {"feasible", m.designs[0].feasible},
                               {"objectives", ObjectivesJson(*problem, m.designs[0].objectives)},
                               {"design", DesignJson(*problem, m.designs[0].x)}});
      j["single_objective_optima"] = anchor_json;
      j["solver"] = spec.solver.algorithm;
      j["points_per_objective"] = spec.epsilon_points;
    } else {
      j["population"] = spec.nsga2.population;
      j["generations"] = spec.nsga2.generations;
      j["seed"] = spec.nsga2.seed;
      Json p = {{"enabled", spec.polish}};
      if (spec.polish) {
        std::size_t moved = 0, kept = 0;
        Json largest = Json::object();
        std::vector<double> most(k, 0.0);  // largest improvement per objective, in its units
        for (std::size_t i : m.front) {
          if (m.polish_case[i] < 0) continue;
          if (!m.moved[i]) {
            ++kept;
            continue;
          }
          ++moved;
          for (std::size_t o = 0; o < k; ++o)
            most[o] = std::max(most[o], -MinimizationSign(problem->Objectives()[o]) * (m.designs[i].objectives[o] - m.found_objectives[i][o]));
        }
        for (std::size_t o = 0; o < k; ++o) largest[problem->Objectives()[o].name] = most[o];
        p["solver"] = spec.solver.algorithm;
        p["front_points_found"] = front_points_found;
        p["hypervolume_found"] = hypervolume_found;
        p["front_points_moved"] = moved;  // of the reported front
        p["front_points_kept"] = kept;
        p["largest_improvement"] = largest;  // per objective, in its units (torque saved, margin gained)
        p["cases"] = polish.cases;
        p["failed_cases"] = polish.failed;
        p["model_evaluations"] = polish.model_evaluations;
        p["evaluation_time_s"] = polish.evaluation_time_s;
        p["critical_path_s"] = polish.critical_path_s;
      }
      j["polish"] = p;
    }
    methods_json[ParetoMethodName(method)] = j;
  }

  // front.csv: the best known front (non-dominated over both methods).
  std::string csv = header();
  const auto knee = KneePoint(best_front);
  for (std::size_t q = 0; q < combined_index.size(); ++q) {
    const auto [method, i] = combined_source[combined_index[q]];
    csv += row(method, methods.at(method), i, knee && *knee == q);
  }
  out.Write(prefix + "front.csv", csv);
  files.insert(files.begin(), prefix + "front.csv");

  // markers.csv: the paper's design, the single-objective optima, the knee.
  const auto paper = EvaluateDesign(*problem, StartOf(*problem), spec.solver.feasibility_tolerance);
  std::ostringstream markers;
  markers << "marker,label";
  for (const auto& o : problem->Objectives()) markers << ',' << o.name;
  markers << '\n';
  const auto marker = [&](const std::string& name, const std::vector<double>& objectives) {
    // The plot's label: short, so that it fits beside a point at the edge of the plot.
    std::string label = name == "paper_design" ? "paper" : (name == "problem_3a_optimum" ? "optimum t90<=" + FormatNumber(spec.t90_greatest * 1e3) + "ms" : name);
    for (std::size_t i = 0; i < k; ++i)
      if (name == "optimum_of_" + problem->Objectives()[i].name) label = "optimum " + std::to_string(i + 1);
    markers << name << ',' << label;
    for (double v : objectives) markers << ',' << FormatNumber(v);
    markers << '\n';
  };
  if (paper.evaluated) marker("paper_design", paper.objectives);
  if (methods.count(ParetoMethod::epsilon_constraint)) {
    const auto& m = methods.at(ParetoMethod::epsilon_constraint);
    for (std::size_t a = 0; a < m.designs.size() && m.records[a]->id < anchors; ++a)
      if (m.designs[a].feasible)
        marker("optimum_of_" + problem->Objectives()[static_cast<std::size_t>(m.records[a]->id)].name, m.designs[a].objectives);
    // The closed loop: the loosest ε point is Problem 3a's optimum (least peak power, t90 ≤ greatest).
    if (spec.closed_loop && !m.records.empty() && m.records[0]->id == 0 && m.designs[0].feasible)
      marker("problem_3a_optimum", m.designs[0].objectives);
  }
  Json knee_json = nullptr;
  if (knee) {
    const auto [method, i] = combined_source[combined_index[*knee]];
    const auto& d = methods.at(method).designs[i];
    marker("knee", d.objectives);
    knee_json = {{"method", ParetoMethodName(method)}, {"case_id", methods.at(method).records[i]->id},
                 {"objectives", ObjectivesJson(*problem, d.objectives)}, {"design", DesignJson(*problem, d.x)},
                 {"active", ActiveList(*problem, d, tolerance)}};
  }
  out.Write(prefix + "markers.csv", markers.str());
  files.push_back(prefix + "markers.csv");

  // front.gp: objective pairs (one panel for 2 objectives, three projections for 3).
  const std::string title = spec.title.empty() ? spec.name : spec.title;
  std::vector<std::pair<std::size_t, std::size_t>> pairs = {{0, 1}};
  if (k == 3) pairs = {{0, 1}, {0, 2}, {1, 2}};
  std::ostringstream plot;
  plot << "set termoption noenhanced\n";
  if (pairs.size() > 1) plot << "set multiplot layout 1," << pairs.size() << " title " << GnuplotQuote(title) << "\n";
  else plot << "set title " << GnuplotQuote(title) << "\n";
  const std::size_t first_objective_column = 3;  // method, case_id, objectives...
  const std::size_t marker_column = 3;  // marker, label, objectives...
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const auto [a, b] = pairs[p];
    plot << "set xlabel " << GnuplotQuote("objective " + std::to_string(a + 1) + ": " + problem->Objectives()[a].name) << "\nset ylabel "
         << GnuplotQuote("objective " + std::to_string(b + 1) + ": " + problem->Objectives()[b].name) << "\nplot ";
    std::string sep;
    for (const auto& [method, m] : methods) {
      const bool epsilon = method == ParetoMethod::epsilon_constraint;
      plot << sep << "'front_" << ParetoMethodName(method) << ".csv' skip 1 using " << first_objective_column + a << ":"
           << first_objective_column + b
           << (epsilon ? std::string(k == 2 ? " with linespoints" : " with points") +  // a 3-objective grid has no order to join
                             " pt 7 ps 0.7 lw 1.5 lc rgb '#1f77b4' title 'epsilon-constraint (" + spec.solver.algorithm + ")'"
                       : " with points pt 6 ps 0.9 lc rgb '#ff7f0e' title 'NSGA-II'");
      sep = ", \\\n     ";
    }
    // Markers: row 0 the paper's design (if any), then the optima, then the knee (last).
    plot << sep << "'markers.csv' skip 1 using " << marker_column + a << ":" << marker_column + b
         << ":(stringcolumn(1) eq 'paper_design' ? 0 : (stringcolumn(1) eq 'knee' ? 2 : 1)) with points pt 5 ps 1.6 lc variable notitle";
    plot << ", \\\n     'markers.csv' skip 1 using " << marker_column + a << ":" << marker_column + b
         << ":2 with labels offset 1,1 left font ',9' notitle\n";
  }
  if (pairs.size() > 1) plot << "unset multiplot\n";
  const std::string preamble =
      "# Pareto front: each method's feasible, non-dominated points (front_<method>.csv); labelled markers\n"
      "# (markers.csv): the paper's design, the single-objective optima ('optimum i': the optimum of objective i\n"
      "# alone), the knee of the best known front.\n"
      "# Rerun: gnuplot front.gp\n"
      "set datafile separator ','\nset key outside bottom center horizontal\nset grid\n"
      "set offsets graph 0.03, graph 0.25, graph 0.05, graph 0.05\n"
      "set linetype 1 lc rgb '#2ca02c'\nset linetype 2 lc rgb '#9467bd'\nset linetype 3 lc rgb '#d62728'\n";
  out.Write(prefix + "front.gp", preamble + GnuplotPngAndSvg("front", plot.str(), pairs.size() > 1 ? 1500 : 900, 650));
  out.RunGnuplot(prefix + "front.gp");
  files.push_back(prefix + "front.gp");
  files.push_back(prefix + "front.png");
  files.push_back(prefix + "front.svg");
  files.push_back(prefix + "summary.json");

  Json summary = {{"kind", "pareto"}, {"name", spec.name}, {"title", spec.title}, {"clutchopt_version", kVersion}};
  summary["diaphragm"] = spec.diaphragm.value_or(params.diaphragm);
  if (spec.diaphragm) summary["diaphragm_parameters"] = SectionDiaphragmJson(params, *spec.diaphragm)["fields"];  // as used
  Json objectives = Json::array();
  for (const auto& o : problem->Objectives())
    objectives.push_back({{"quantity", o.name}, {"unit", o.unit}, {"sense", o.sense == ObjectiveSense::minimize ? "minimize" : "maximize"}});
  summary["objectives"] = objectives;
  summary["reference_point"] = {{"objectives", ObjectivesJson(*problem, reference_units)}, {"source", reference_source}};
  summary["best_known_front"] = {{"points", best_front.size()}, {"hypervolume", best_hypervolume}, {"knee", knee_json}};
  summary["paper_design"] = paper.evaluated ? Json{{"objectives", ObjectivesJson(*problem, paper.objectives)},
                                                   {"feasible", paper.feasible},
                                                   {"design", DesignJson(*problem, paper.x)}}
                                            : Json(nullptr);
  summary["methods"] = methods_json;
  if (methods.size() == 2) {
    const double hv_eps = methods_json["epsilon_constraint"]["hypervolume"].get<double>();
    const double hv_nsga = methods_json["nsga2"]["hypervolume"].get<double>();
    summary["comparison"] = {
        {"hypervolume_ratio_nsga2_to_epsilon_constraint", hv_eps > 0.0 ? hv_nsga / hv_eps : 0.0},
        {"model_evaluations_ratio_nsga2_to_epsilon_constraint",
         methods.at(ParetoMethod::epsilon_constraint).model_evaluations > 0
             ? double(methods.at(ParetoMethod::nsga2).model_evaluations) / double(methods.at(ParetoMethod::epsilon_constraint).model_evaluations)
             : 0.0}};
  }
  // An empty front (no feasible design found by any method) answers nothing the section was
  // asked: the run ends with exit code 3 (studies/study_runner.cpp), its tables written.
  if (best_front.empty()) {
    std::int64_t cases = 0, failed = 0;
    for (const auto& [method, m] : methods) cases += m.cases, failed += m.failed;
    summary["requirements_not_met"] =
        Json::array({"the Pareto front is empty: none of the " + std::to_string(cases) + " cases found a feasible design (" +
                     std::to_string(failed) + " failed; the cases are in cases.sqlite)"});
  }
  summary["files"] = files;
  out.Write(prefix + "summary.json", summary.dump(2) + "\n");
  return summary;
}

SectionWork EstimateParetoWork(const ParetoSpec& spec) {
  const double per_evaluation =
      spec.closed_loop ? CoDesignEvaluationWork(spec.co_design) : static_cast<double>(spec.design.travel_points);
  const double objectives = static_cast<double>(spec.closed_loop ? spec.closed_loop_objectives.size() : spec.design.objectives.size());
  double solves = 0.0, individuals = 0.0;
  if (spec.Has(ParetoMethod::epsilon_constraint))
    solves += spec.closed_loop ? spec.epsilon_points : objectives + std::pow(double(spec.epsilon_points), objectives - 1.0);
  if (spec.Has(ParetoMethod::nsga2)) individuals = double(spec.nsga2.population) * (1.0 + spec.nsga2.generations);
  if (spec.Has(ParetoMethod::nsga2) && spec.polish) solves += individuals;
  const double evaluations = solves * spec.solver.max_evaluations + individuals;
  SectionWork work{evaluations * per_evaluation,
                   FormatWorkCount(solves) + " solve(s) x " + FormatWorkCount(spec.solver.max_evaluations) +
                       " evaluations (max_evaluations) + " + FormatWorkCount(individuals) + " NSGA-II individuals, x " +
                       FormatWorkCount(per_evaluation) + " each"};
  if (spec.Has(ParetoMethod::nsga2)) {
    // Every generation sorts its population (population² pairs) by dominance.
    const double pairs = double(spec.nsga2.population) * double(spec.nsga2.population) * (1.0 + spec.nsga2.generations);
    const double per_pair = kWorkPerSortedPairPerObjective * objectives;
    work.model_evaluations += pairs * per_pair;
    work.detail += " + " + FormatWorkCount(pairs) + " pairs sorted (population² x " +
                   FormatWorkCount(1.0 + spec.nsga2.generations) + " generations), x " + FormatWorkFactor(per_pair) +
                   " each";
  }
  return work;
}

namespace {

std::vector<KeyRow> ParetoKeyRows() {
  std::vector<KeyRow> rows = KeyRowsOf(ParetoDefaults(), kParetoFields);
  std::vector<std::string> refused = WithSolverKeys({"name", "problem", "response_time_max_ms"});  // in co_design (ReadClosedLoop)
  for (auto&& more : {KeyRows<ParetoObjectiveSettings>(kParetoObjectiveFields, "objective[]."),
                      KeyRowsOf(ParetoDefaults(), kEpsilonConstraintFields, "epsilon_constraint."),
                      KeyRows<optimize::Nsga2Options>(kNsga2Fields, "nsga2."), CoDesignKeyRows("co_design.", refused)})
    rows.insert(rows.end(), more.begin(), more.end());
  return rows;
}

}  // namespace

StudySectionKind ParetoSectionKind() {
  return ManyCaseKind<ParetoSpec>{.read = ReadParetoSpec,
                                  .make_cases = MakeParetoCases,
                                  .write_products = WriteParetoProducts,
                                  .keys = ParetoKeyRows,
                                  .estimate = EstimateParetoWork};
}

}  // namespace clutchopt
