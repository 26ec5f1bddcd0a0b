// The outputs a many-case section evaluates at one parameter set ([[doe]], [[montecarlo]],
// [[sensitivity]]): quasi-static outputs at an operating point, Problem 1's over-travel
// figures, and closed-loop metrics of named step scenarios. One evaluator, shared by the
// kinds; their study-file keys are read by studies/io/case_outputs_reader.hpp:
//   outputs = [ "aiding_force_N",                # quasi-static output at `at`
//               "min_fail_safe_margin_N",        # over-travel figure (Problem 1's)
//               "step.t90_s" ]                   # closed-loop metric of scenario "step"
//   at = { motor_angle_rad = 36.0 }              # operating point of the quasi-static outputs
//   target_normal_force_N = 3000.0               # end of the travel of the over-travel figures
//   scenarios = [ { name = "step", target_normal_force_N = 3000.0 } ]
// docs/doe.md documents every key and output.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "analysis/written_name.hpp"
#include "model/actuator_params.hpp"
#include "model/controller.hpp"
#include "model/quasi_static.hpp"  // OperatingVariable

namespace clutchopt {

enum class CaseOutputKind {
  quasi_static,  ///< a QuasiStaticOutputNames() entry at the section's operating point
  over_travel,   ///< a DesignFigures field over the engagement travel to the target Fn
  closed_loop,   ///< a metric of the step response of a named scenario
};

struct CaseOutput {
  std::string name;  ///< CSV column with unit: "aiding_force_N", "step.t90_s"
  CaseOutputKind kind = CaseOutputKind::quasi_static;
  std::string quantity;      ///< the quantity without the scenario prefix
  std::size_t scenario = 0;  ///< closed_loop: index into CaseOutputSpec::scenarios
};

/// A step of the target normal force 0 → target at step_time_s from rest, clutch open
/// (the step of Problems 2 and 3a), simulated in closed loop with double precision.
struct StepScenario {
  std::string name = "step";
  double target_normal_force_N = 3000.0;  ///< r [N], (0, 1e5]
  double step_time_s = 0.01;              ///< t0 [s], [0, duration_s)
  double duration_s = 0.8;                ///< end [s], (step_time_s, 100]
  double sample_interval_s = 1e-3;        ///< samples of the metrics [s], (0, duration_s]
  std::string integrator = "cvode";       ///< "cvode" or "rk4"
  double rk4_step_s = 1e-4;               ///< rk4 step [s], (0, 1e-2]
  double relative_tolerance = 1e-6;       ///< cvode [1], [1e-14, 1e-2]
  double absolute_tolerance = 1e-8;       ///< cvode [state units], [1e-16, 1e-2]
};

/// Closed-loop metric names (suffix after "SCENARIO.").
std::vector<std::string> ClosedLoopMetricNames();
/// Over-travel figure names.
std::vector<std::string> OverTravelFigureNames();

/// What to evaluate per case.
struct CaseOutputSpec {
  std::vector<CaseOutput> outputs;
  std::string at_variable = "motor_angle_rad";  ///< operating variable of quasi-static outputs
  double at_value = 36.0;                       ///< [SI unit of at_variable]
  WrittenName at_written;                       ///< the key as written (piston_travel_mm), recorded so
  double target_normal_force_N = 3000.0;        ///< over-travel figures: Fn at the end of the travel [N]
  std::vector<StepScenario> scenarios;

  /// The output named `name`, or nullptr.
  const CaseOutput* Find(const std::string& name) const;
  /// The output names in their order (the outputs' columns of cases.csv).
  std::vector<std::string> Names() const;
  /// "a, b, c" of the output names, for messages.
  std::string NameList() const;
  /// The operating point as written, for messages: "piston_travel_mm = 15".
  std::string AtText() const;
};

/// Model evaluations of the over-travel figures of one case (optimize::EvaluateDesignFigures:
/// two sweeps of 401 travels, the Brent refinements of the fail-safe minimum and the travel
/// at the target force), rounded up.
inline constexpr double kOverTravelFiguresWork = 1000.0;

/// Estimated work of one case [model evaluations, docs/reliability.md#bounded-work]: 1 for
/// the quasi-static outputs (one point), kOverTravelFiguresWork for the over-travel figures,
/// and per scenario with a metric among the outputs its simulation (SimulationWork,
/// simulate/work_estimate.hpp: steps plus samples).
double CaseOutputWork(const CaseOutputSpec& spec);

/// "quasi-static", "over-travel", "closed-loop".
const char* CaseOutputKindName(CaseOutputKind kind);

/// Evaluates the outputs at one parameter set. Const and thread-safe.
class CaseOutputEvaluator {
 public:
  explicit CaseOutputEvaluator(CaseOutputSpec spec);
  /// One value per output. Throws std::invalid_argument "invalid parameters: ..." when the
  /// model refuses `p`, std::domain_error for a failed simulation, an undefined response
  /// time or a non-finite output.
  /// `controller`: the controller of the closed-loop scenarios (default: model/controller.hpp's).
  std::vector<double> Evaluate(const ActuatorParams<double>& p, const ControllerParams<double>& controller = {}) const;
  const CaseOutputSpec& spec() const { return spec_; }

 private:
  void ClosedLoop(const ActuatorParams<double>& p, const ControllerParams<double>& controller, std::size_t s,
                  std::vector<double>& outputs) const;
  CaseOutputSpec spec_;
  std::vector<std::size_t> quasi_static_index_;
  std::vector<std::size_t> over_travel_index_;  ///< per output: its row of the over-travel figures' table
  std::optional<OperatingVariable> at_variable_;  ///< ParseOperatingVariable(spec_.at_variable), unless it throws
  bool need_quasi_static_ = false;
  bool need_over_travel_ = false;
};

}  // namespace clutchopt
