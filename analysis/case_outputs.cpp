#include "analysis/case_outputs.hpp"

#include <cstdio>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "model/format_number.hpp"
#include "model/quasi_static.hpp"
#include "model/plain_text.hpp"  // JoinNames
#include "optimize/pid_tuning.hpp"
#include "optimize/quasi_static_design.hpp"
#include "simulate/adaptive.hpp"
#include "simulate/closed_loop.hpp"
#include "simulate/fixed_step.hpp"
#include "simulate/metrics.hpp"
#include "simulate/work_estimate.hpp"

namespace clutchopt {
namespace {

using optimize::DesignFigures;

// The over-travel figures: Problem 1's figures of a design (optimize/quasi_static_design.hpp).
struct OverTravelFigure {
  const char* name;
  double DesignFigures::*member;
};
constexpr OverTravelFigure kOverTravel[] = {
    {"min_fail_safe_margin_N", &DesignFigures::min_fail_safe_margin_N},
    {"peak_motor_current_engaging_A", &DesignFigures::peak_motor_current_engaging_A},
    {"peak_motor_torque_engaging_Nm", &DesignFigures::peak_motor_torque_engaging_Nm},
    {"min_spring_force_N", &DesignFigures::min_spring_force_N},
    {"cycle_energy_J", &DesignFigures::cycle_energy_J},
    {"piston_travel_at_target_m", &DesignFigures::piston_travel_at_target_m},
    {"motor_angle_at_target_rad", &DesignFigures::motor_angle_at_target_rad},
    {"motor_torque_at_target_Nm", &DesignFigures::motor_torque_at_target_Nm},
    {"motor_current_at_target_A", &DesignFigures::motor_current_at_target_A},
    {"aiding_force_at_target_N", &DesignFigures::aiding_force_at_target_N},
    {"torque_saving_at_target_1", &DesignFigures::torque_saving_at_target_1},
};

const std::vector<std::string>& ClosedLoopMetrics() {
  static const std::vector<std::string> names = {
      "t10_s", "t50_s", "t90_s", "settling_2_percent_s", "settling_5_percent_s", "overshoot_1",
      "itae_normal_force_N_s2", "itae_motor_angle_rad_s2", "peak_current_A", "peak_electrical_power_W",
      "peak_mechanical_power_W", "energy_J", "final_normal_force_N", "holding_current_A", "peak_motor_torque_Nm"};
  return names;
}

}  // namespace

std::vector<std::string> ClosedLoopMetricNames() { return ClosedLoopMetrics(); }

std::vector<std::string> OverTravelFigureNames() {
  std::vector<std::string> names;
  for (const auto& f : kOverTravel) names.push_back(f.name);
  return names;
}

const CaseOutput* CaseOutputSpec::Find(const std::string& name) const {
  for (const auto& o : outputs)
    if (o.name == name) return &o;
  return nullptr;
}

std::vector<std::string> CaseOutputSpec::Names() const {
  std::vector<std::string> names;
  for (const auto& o : outputs) names.push_back(o.name);
  return names;
}

std::string CaseOutputSpec::NameList() const { return JoinNames(Names()); }

std::string CaseOutputSpec::AtText() const {
  return at_written.Shown(at_variable) + " = " + FormatShortest(at_written.Shown(at_value));
}

double CaseOutputWork(const CaseOutputSpec& spec) {
  bool quasi_static = false, over_travel = false;
  std::vector<bool> simulated(spec.scenarios.size(), false);
  for (const auto& o : spec.outputs) {
    quasi_static = quasi_static || o.kind == CaseOutputKind::quasi_static;
    over_travel = over_travel || o.kind == CaseOutputKind::over_travel;
    if (o.kind == CaseOutputKind::closed_loop && o.scenario < simulated.size()) simulated[o.scenario] = true;
  }
  double work = (quasi_static ? 1.0 : 0.0) + (over_travel ? kOverTravelFiguresWork : 0.0);
  for (std::size_t s = 0; s < spec.scenarios.size(); ++s) {
    if (!simulated[s]) continue;
    const StepScenario& scenario = spec.scenarios[s];
    work += SimulationWork(scenario.duration_s, scenario.sample_interval_s, scenario.integrator == "rk4", scenario.rk4_step_s,
                           scenario.relative_tolerance, scenario.absolute_tolerance);
  }
  return work;
}

const char* CaseOutputKindName(CaseOutputKind kind) {
  switch (kind) {
    case CaseOutputKind::quasi_static: return "quasi-static";
    case CaseOutputKind::over_travel: return "over-travel";
    case CaseOutputKind::closed_loop: return "closed-loop";
  }
  return "quasi-static";
}

CaseOutputEvaluator::CaseOutputEvaluator(CaseOutputSpec spec) : spec_(std::move(spec)) {
  const auto qs = QuasiStaticOutputNames();
  for (const auto& o : spec_.outputs) {
    if (o.kind == CaseOutputKind::quasi_static) {
      need_quasi_static_ = true;
      quasi_static_index_.push_back(static_cast<std::size_t>(std::find(qs.begin(), qs.end(), o.quantity) - qs.begin()));
    } else {
      quasi_static_index_.push_back(0);
    }
    std::size_t figure = 0;  // std::size(kOverTravel): none (the output stays NaN and fails the case)
    while (figure < std::size(kOverTravel) && (o.kind != CaseOutputKind::over_travel || o.quantity != kOverTravel[figure].name)) ++figure;
    over_travel_index_.push_back(figure);
    need_over_travel_ = need_over_travel_ || o.kind == CaseOutputKind::over_travel;
  }
  if (need_quasi_static_) {
    try {
      at_variable_ = ParseOperatingVariable(spec_.at_variable);
    } catch (const std::invalid_argument&) {
      // left unset: Evaluate parses it again and throws, as before
    }
  }
}

std::vector<double> CaseOutputEvaluator::Evaluate(const ActuatorParams<double>& p, const ControllerParams<double>& controller) const {
  try {
    Validate(p);
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(std::string("invalid parameters: ") + error.what());
  }
  std::vector<double> outputs(spec_.outputs.size(), std::nan(""));
  const auto over_travel = [&] {
    const DesignFigures figures = optimize::EvaluateDesignFigures(p, spec_.target_normal_force_N);
    // The figures sweep the engagement up to lp*, the travel at the target force: past the
    // valid travel they would be extrapolations of the diaphragm's laws (a margin of -7e12 N).
    if (!WithinValidTravel(p.diaphragm, figures.piston_travel_at_target_m))
      throw std::domain_error("target_normal_force_N = " + FormatNumber(spec_.target_normal_force_N) + " N: its " +
                              OutsideValidTravelText(p.diaphragm, figures.piston_travel_at_target_m));
    for (std::size_t k = 0; k < spec_.outputs.size(); ++k)
      if (over_travel_index_[k] < std::size(kOverTravel)) outputs[k] = figures.*kOverTravel[over_travel_index_[k]].member;
    return figures.piston_travel_at_target_m;
  };
  const auto quasi_static = [&](const std::optional<double>& piston_travel_m) {
    // The operating point by the one rule of every command (OperatingReachError: the lever's
    // range for an angle or a travel, the reach within the valid travel for a force): checked
    // before the study when the design's diaphragm and lever are fixed, here when they vary.
    if (!piston_travel_m) {
      const OperatingVariable variable = at_variable_ ? *at_variable_ : ParseOperatingVariable(spec_.at_variable);
      if (const std::string error = OperatingReachError(p, variable, spec_.at_value, spec_.at_written.to_si == 1e-3 ? "mm" : "m");
          !error.empty())
        throw std::domain_error("at: " + spec_.AtText() + ": " + error);
    }
    auto q = piston_travel_m ? EvaluateQuasiStaticAt(p, OperatingVariable::piston_travel, *piston_travel_m)
                             : EvaluateQuasiStaticAt(p, at_variable_ ? *at_variable_ : ParseOperatingVariable(spec_.at_variable), spec_.at_value);
    std::vector<double> values;
    values.reserve(32);
    VisitOutputs(q, [&](const char*, double& v) { values.push_back(v); });
    const bool within_valid_travel = WithinValidTravel(p.diaphragm, q.piston_travel);
    for (std::size_t k = 0; k < spec_.outputs.size(); ++k) {
      if (spec_.outputs[k].kind != CaseOutputKind::quasi_static) continue;
      // Only the lever's and the spring's outputs hold outside the diaphragm's valid travel.
      if (!within_valid_travel && DependsOnDiaphragmLaws(spec_.outputs[k].quantity))
        throw std::domain_error("output " + spec_.outputs[k].name + ": at the operating point " + spec_.AtText() + " the " +
                                OutsideValidTravelText(p.diaphragm, q.piston_travel));
      outputs[k] = values[quasi_static_index_[k]];
    }
  };
  // At the over-travel figures' target force, their lp* is the quasi-static operating point:
  // LeverPositionAt solves Fn = value for lp by the same PistonTravelForNormalForce, which the
  // figures call first (so a case that cannot reach the force fails with the same message).
  if (need_over_travel_ && need_quasi_static_ && at_variable_ == OperatingVariable::normal_force &&
      spec_.at_value == spec_.target_normal_force_N) {
    quasi_static(over_travel());
  } else {
    if (need_quasi_static_) quasi_static(std::nullopt);
    if (need_over_travel_) over_travel();
  }
  for (std::size_t s = 0; s < spec_.scenarios.size(); ++s) {
    bool needed = false;
    for (const auto& o : spec_.outputs) needed = needed || (o.kind == CaseOutputKind::closed_loop && o.scenario == s);
    if (needed) ClosedLoop(p, controller, s, outputs);
  }
  for (std::size_t k = 0; k < outputs.size(); ++k)
    if (!std::isfinite(outputs[k]))
      throw std::domain_error("output " + spec_.outputs[k].name + " is not finite (" + FormatNumber(outputs[k]) + ")");
  return outputs;
}

// Simulates scenario s at p and fills its metrics into `outputs`.
void CaseOutputEvaluator::ClosedLoop(const ActuatorParams<double>& p, const ControllerParams<double>& controller, std::size_t s,
                                     std::vector<double>& outputs) const {
  const StepScenario& scenario = spec_.scenarios[s];
  ForceAidedSystem<double> system;
  system.actuator = p;
  system.controller = controller;
  ValidateDynamics(system.actuator, system.dynamics);  // a case in Painleve's paradox fails, naming it
  // A target beyond reach (refused before the study when the diaphragm is fixed) fails the case.
  if (const std::string error = OperatingReachError(p, OperatingVariable::normal_force, scenario.target_normal_force_N); !error.empty())
    throw std::domain_error("scenario " + scenario.name + ": target_normal_force_N = " + FormatNumber(scenario.target_normal_force_N) +
                            " N: " + error);
  const Scenario run = optimize::NormalForceStepScenario(scenario.step_time_s, scenario.duration_s, scenario.sample_interval_s,
                                                         scenario.target_normal_force_N);
  Trajectory<double> trajectory;
  if (scenario.integrator == "rk4") {
    trajectory = SimulateFixedStep(system, run, scenario.rk4_step_s);
  } else {
    AdaptiveOptions options;
    options.relative_tolerance = scenario.relative_tolerance;
    options.absolute_tolerance = scenario.absolute_tolerance;
    options.record_states = false;  // the metrics read the outputs only
    trajectory = SimulateAdaptive(system, run, options);
  }
  // A response that leaves the diaphragm's valid travel (an overshoot past the end of its
  // data) is no result: its forces there are extrapolations (within kValidTravelSlack: inside;
  // below 0 the end stop at the open position bounds it, as in [[simulation]]).
  for (std::size_t k = 0; k < trajectory.time.size(); ++k)
    if (!WithinValidTravel(p.diaphragm, std::max(trajectory.outputs[k].piston_travel, 0.0))) {
      char when[80];
      std::snprintf(when, sizeof when, "%.6g", trajectory.time[k]);
      throw std::domain_error("scenario " + scenario.name + ": the response leaves the diaphragm's valid travel at t = " + when +
                              " s: " + OutsideValidTravelText(p.diaphragm, trajectory.outputs[k].piston_travel));
    }
  const double t0 = scenario.step_time_s, t1 = scenario.duration_s;
  const ManoeuvreMetrics m = EvaluateManoeuvre(trajectory, t0, t1, scenario.target_normal_force_N, p.diaphragm.kiss_point);
  for (std::size_t k = 0; k < spec_.outputs.size(); ++k) {
    const CaseOutput& o = spec_.outputs[k];
    if (o.kind != CaseOutputKind::closed_loop || o.scenario != s) continue;
    auto time = [&](const std::optional<double>& t, const char* percent) {
      if (!t)
        throw std::domain_error("scenario " + scenario.name + ": Fn did not reach " + percent + " % of " +
                                FormatNumber(scenario.target_normal_force_N) + " N by " + FormatNumber(t1) + " s (" + o.quantity +
                                " undefined)");
      return *t;
    };
    const std::string& q = o.quantity;
    double v = std::nan("");
    if (q == "t10_s") v = time(m.t10_s, "10");
    else if (q == "t50_s") v = time(m.t50_s, "50");
    else if (q == "t90_s") v = time(m.t90_s, "90");
    else if (q == "settling_2_percent_s") v = m.settling_2_percent_s;
    else if (q == "settling_5_percent_s") v = m.settling_5_percent_s;
    else if (q == "overshoot_1") v = m.overshoot_1;
    else if (q == "itae_normal_force_N_s2") v = m.itae_normal_force_N_s2;
    else if (q == "itae_motor_angle_rad_s2") v = m.itae_motor_angle_rad_s2;
    else if (q == "peak_current_A") v = m.peak_current_A;
    else if (q == "peak_electrical_power_W") v = m.peak_electrical_power_W;
    else if (q == "peak_mechanical_power_W")
      v = PeakOf<double>(trajectory, t0, t1, [](const SampleOutputs<double>& x) { return x.motor_torque * x.motor_speed; });
    else if (q == "energy_J") v = m.energy_J;
    else if (q == "final_normal_force_N") v = m.final_normal_force_N;
    else if (q == "holding_current_A") v = m.holding_current_A;
    else if (q == "peak_motor_torque_Nm") v = m.peak_motor_torque_Nm;
    outputs[k] = v;
  }
}

}  // namespace clutchopt
