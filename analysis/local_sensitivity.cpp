#include "analysis/local_sensitivity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <ceres/jet.h>

#include "model/lever.hpp"
#include "model/quasi_static.hpp"
#include "optimize/quasi_static_design.hpp"

namespace clutchopt {
namespace {

template <class T>
T Absolute(const T& x) {
  return ValueOf(x) < 0.0 ? T(-x) : x;
}

template <class T>
T PositivePart(const T& x) {
  return ValueOf(x) > 0.0 ? x : T(0.0);
}

using Jet1 = ceres::Jet<double, 1>;

}  // namespace

template <class T>
std::vector<T> OverTravelFigures(const ActuatorParams<T>& p, double target_normal_force_N) {
  // Fields in OverTravelFigureNames() order: min_fail_safe_margin_N, peak_motor_current_engaging_A,
  // peak_motor_torque_engaging_Nm, min_spring_force_N, cycle_energy_J, piston_travel_at_target_m,
  // motor_angle_at_target_rad, motor_torque_at_target_Nm, motor_current_at_target_A,
  // aiding_force_at_target_N, torque_saving_at_target_1.
  const T travel_end = PistonTravelForNormalForce(p.diaphragm, T(target_normal_force_N));
  constexpr int kPoints = 401;
  bool margin_seen = false;
  T min_margin(std::numeric_limits<double>::infinity()), min_spring(std::numeric_limits<double>::infinity());
  T peak_current(0.0), peak_torque(0.0), energy(0.0);
  QuasiStaticPoint<T> previous{}, last{};
  for (int k = 0; k < kPoints; ++k) {
    const T lp = travel_end * T(double(k)) / T(double(kPoints - 1));  // as EvaluateDesignFigures rounds
    const QuasiStaticPoint<T> q = EvaluateQuasiStaticAt(p, OperatingVariable::piston_travel, lp);
    if (ValueOf(Absolute(q.motor_torque_engaging)) > ValueOf(peak_torque)) peak_torque = Absolute(q.motor_torque_engaging);
    if (ValueOf(Absolute(q.motor_current_engaging)) > ValueOf(peak_current)) peak_current = Absolute(q.motor_current_engaging);
    if (ValueOf(q.spring_force) < ValueOf(min_spring)) min_spring = q.spring_force;
    if (ValueOf(lp) >= ValueOf(p.diaphragm.kiss_point) && (!margin_seen || ValueOf(q.fail_safe_margin) < ValueOf(min_margin))) {
      min_margin = q.fail_safe_margin;
      margin_seen = true;
    }
    if (k > 0) {
      const T step = q.motor_angle - previous.motor_angle;
      energy += T(0.5) * step *
                (PositivePart(q.motor_torque_engaging) + PositivePart(previous.motor_torque_engaging) +
                 PositivePart(T(-q.motor_torque_releasing)) + PositivePart(T(-previous.motor_torque_releasing)));
    }
    previous = q;
    last = q;
  }
  // The least margin exactly, as EvaluateDesignFigures finds it (sweep + Brent, in double):
  // re-evaluated in T at its travel (envelope theorem: the derivative of a minimum is the
  // partial one at the minimiser); at the kiss point end the travel moves with a2 itself.
  {
    ActuatorParams<double> pd = CastParams<double>(p);
    const double kiss = pd.diaphragm.kiss_point, end = std::max(kiss, ValueOf(travel_end));
    const auto least = optimize::MinimumFailSafeMargin(pd, kiss, end, kPoints);
    const T lp = least.piston_travel_m == kiss ? p.diaphragm.kiss_point
                 : least.piston_travel_m == end ? travel_end
                                                : T(least.piston_travel_m);
    if (margin_seen || least.piston_travel_m == kiss) min_margin = EvaluateQuasiStaticAt(p, OperatingVariable::piston_travel, lp).fail_safe_margin;
  }
  return {min_margin,         peak_current,           peak_torque,       min_spring,
          energy,             travel_end,             last.motor_angle,  last.motor_torque_engaging,
          last.motor_current_engaging, last.aiding_force, last.torque_saving};
}

template std::vector<double> OverTravelFigures(const ActuatorParams<double>&, double);
template std::vector<Jet1> OverTravelFigures(const ActuatorParams<Jet1>&, double);

LocalSensitivity ComputeLocalSensitivity(const CaseOutputEvaluator& evaluator, const ActuatorParams<double>& design,
                                         const ControllerParams<double>& controller, const ParameterTarget& target) {
  const CaseOutputSpec& spec = evaluator.spec();
  LocalSensitivity s;
  s.parameter_value = target.IsController() ? ControllerTargetValue(target, controller) : TargetValue(target, design);
  s.values = evaluator.Evaluate(design, controller);
  const std::size_t n = spec.outputs.size();
  s.derivatives.assign(n, std::nan(""));
  // Jets: p seeded with dual part 1.
  ActuatorParams<Jet1> jets = CastParams<Jet1>(design);
  if (target.IsPistonForceScale()) {
    SetTarget(target, Jet1(1.0, 0), jets);
  } else if (!target.IsController()) {
    Jet1 seeded = TargetValue(target, jets);
    seeded.v[0] = 1.0;
    SetTarget(target, seeded, jets);
  }
  bool quasi_static = false, over_travel = false, closed_loop = false;
  for (const auto& o : spec.outputs) {
    quasi_static = quasi_static || o.kind == CaseOutputKind::quasi_static;
    over_travel = over_travel || o.kind == CaseOutputKind::over_travel;
    closed_loop = closed_loop || o.kind == CaseOutputKind::closed_loop;
  }
  if (quasi_static) {
    auto q = EvaluateQuasiStaticAt(jets, ParseOperatingVariable(spec.at_variable), Jet1(spec.at_value));
    const auto names = QuasiStaticOutputNames();
    std::vector<double> derivatives;
    VisitOutputs(q, [&](const char*, Jet1& v) { derivatives.push_back(v.v[0]); });
    for (std::size_t k = 0; k < n; ++k)
      if (spec.outputs[k].kind == CaseOutputKind::quasi_static)
        s.derivatives[k] = derivatives[static_cast<std::size_t>(std::find(names.begin(), names.end(), spec.outputs[k].quantity) - names.begin())];
  }
  if (over_travel) {
    const auto figures = OverTravelFigures(jets, spec.target_normal_force_N);
    const auto names = OverTravelFigureNames();
    for (std::size_t k = 0; k < n; ++k)
      if (spec.outputs[k].kind == CaseOutputKind::over_travel)
        s.derivatives[k] = figures[static_cast<std::size_t>(std::find(names.begin(), names.end(), spec.outputs[k].quantity) - names.begin())].v[0];
  }
  if (closed_loop) {
    const double p0 = s.parameter_value, h = kClosedLoopRelativeStep;
    if (p0 == 0.0) throw std::domain_error("closed-loop sensitivity: the parameter is 0 at the design; no relative step");
    auto at = [&](double factor) {
      ActuatorParams<double> p = design;
      ControllerParams<double> c = controller;
      if (target.IsController()) SetControllerTarget(target, p0 * factor, c);
      else SetTarget(target, target.IsPistonForceScale() ? factor : p0 * factor, p);
      return evaluator.Evaluate(p, c);
    };
    const std::vector<double> up = at(1.0 + h), down = at(1.0 - h);
    for (std::size_t k = 0; k < n; ++k)
      if (spec.outputs[k].kind == CaseOutputKind::closed_loop) s.derivatives[k] = (up[k] - down[k]) / (2.0 * h * p0);
  }
  for (std::size_t k = 0; k < n; ++k)
    s.elasticities.push_back(s.values[k] != 0.0 ? s.parameter_value * s.derivatives[k] / s.values[k] : std::nan(""));
  return s;
}

}  // namespace clutchopt
