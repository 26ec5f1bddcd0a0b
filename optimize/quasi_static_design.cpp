#include "optimize/quasi_static_design.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <span>
#include <stdexcept>

#include <boost/math/tools/minima.hpp>

#include "model/quasi_static_sweep.hpp"
#include "optimize/design_sweeps.hpp"
#include "optimize/jet_evaluation.hpp"
#include "model/plain_text.hpp"  // JoinNames

namespace clutchopt::optimize {
namespace {

template <class T>
T OutputAt(QuasiStaticPoint<T>& q, int index) {
  int k = 0;
  T result(0.0);
  VisitOutputs(q, [&](const char*, T& value) {
    if (k++ == index) result = value;
  });
  return result;
}

template <class T>
T* ParameterAt(ActuatorParams<T>& p, int index) {
  int k = 0;
  T* result = nullptr;
  VisitFields(p, [&](const char*, T& value, const FieldInfo&) {
    if (k++ == index) result = &value;
  });
  return result;
}

/// ½(x + sqrt(x² + w²)): smooth max(x, 0) with width w [same unit as x].
template <class T>
T SmoothPositivePart(const T& x, double width) {
  using std::sqrt;
  return T(0.5) * (x + sqrt(x * x + T(width * width)));
}

int OutputIndex(const std::string& name) {
  const auto names = QuasiStaticOutputNames();
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

int ParameterIndex(const std::string& name, FieldInfo* info) {
  ActuatorParams<double> p;
  int k = 0, found = -1;
  VisitFields(p, [&](const char* group, double&, const FieldInfo& i) {
    if (name == std::string(group) + "." + i.name) {
      found = k;
      if (info) *info = i;
    }
    ++k;
  });
  return found;
}

std::string OutputUnit(const std::string& name) {
  if (name.ends_with("_N_per_m")) return "N/m";
  const auto underscore = name.rfind('_');
  return underscore == std::string::npos ? "" : name.substr(underscore + 1);
}

std::string ShortNumber(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", value);
  return buffer;
}

}  // namespace

std::vector<std::string> DerivedDesignQuantityNames() {
  return {"spring.preload_deflection_m", "spring.open_length_m", "spring.stroke_m",
          "lever.slider_minus_piston_arm_m", "lever.l0_over_l2_1"};
}

template <class T>
bool QuasiStaticDesignProblem::Compute(std::span<const T> x, T& objective, std::span<T> constraints) const {
  using std::abs;
  ActuatorParams<T> p = CastParams<T>(base_);
  for (std::size_t j = 0; j < parameter_index_.size(); ++j) *ParameterAt(p, parameter_index_[j]) = x[j];
  const T target_travel = PistonTravelForNormalForce(p.diaphragm, T(spec_.target_normal_force));
  std::vector<QuasiStaticPoint<T>> points;
  points.reserve(fractions_.size());
  for (double u : fractions_)
    points.push_back(EvaluateQuasiStaticAt(p, OperatingVariable::piston_travel, T(target_travel * T(u))));

  std::size_t c = 0;
  switch (spec_.objective.measure) {
    case ObjectiveMeasure::peak_abs: {
      const T& bound = x[parameter_index_.size()];
      objective = bound;
      for (auto& q : points) {
        const T value = OutputAt(q, objective_output_);
        constraints[c++] = bound - value;
        constraints[c++] = bound + value;
      }
      break;
    }
    case ObjectiveMeasure::at_target:
      objective = OutputAt(points.back(), objective_output_);
      break;
    case ObjectiveMeasure::cycle_energy: {
      const double w = spec_.objective.energy_smoothing_torque;
      T energy(0.0);
      for (std::size_t k = 0; k + 1 < points.size(); ++k) {
        const T step = points[k + 1].motor_angle - points[k].motor_angle;
        const T engage = SmoothPositivePart(points[k].motor_torque_engaging, w) +
                         SmoothPositivePart(points[k + 1].motor_torque_engaging, w);
        const T release = SmoothPositivePart(T(-points[k].motor_torque_releasing), w) +
                          SmoothPositivePart(T(-points[k + 1].motor_torque_releasing), w);
        energy += T(0.5) * (engage + release) * step;
      }
      objective = energy;
      break;
    }
  }
  if (varies_diaphragm_) constraints[c++] = p.diaphragm.valid_travel_max - target_travel;
  for (const auto& plan : plans_) {
    if (plan.output_index >= 0) {
      for (std::size_t k : plan.points) constraints[c++] = OutputAt(points[k], plan.output_index);
      continue;
    }
    if (plan.parameter_index >= 0) {
      constraints[c++] = *ParameterAt(p, plan.parameter_index);
      continue;
    }
    const auto& lever = p.lever;
    if (plan.derived == "spring.preload_deflection_m") constraints[c++] = p.spring.preload / p.spring.stiffness;
    else if (plan.derived == "spring.open_length_m") constraints[c++] = lever.spring_pivot_distance - lever.spring_attachment_arm;
    else if (plan.derived == "spring.stroke_m") constraints[c++] = points.back().spring_length - points.front().spring_length;
    else if (plan.derived == "lever.slider_minus_piston_arm_m") constraints[c++] = lever.slider_arm - lever.piston_arm;
    else constraints[c++] = lever.spring_attachment_arm / lever.spring_pivot_distance;
  }
  return c == constraints.size();
}

template bool QuasiStaticDesignProblem::Compute<double>(std::span<const double>, double&, std::span<double>) const;
template bool QuasiStaticDesignProblem::Compute<GradientJet>(std::span<const GradientJet>, GradientJet&,
                                                             std::span<GradientJet>) const;
using NarrowJet = ceres::Jet<double, 8>;
template bool QuasiStaticDesignProblem::Compute<NarrowJet>(std::span<const NarrowJet>, NarrowJet&, std::span<NarrowJet>) const;

bool VariesDiaphragm(const std::vector<DesignVariableSpec>& variables) {
  return std::any_of(variables.begin(), variables.end(),
                     [](const DesignVariableSpec& v) { return v.parameter.starts_with("diaphragm."); });
}

QuasiStaticDesignProblem::QuasiStaticDesignProblem(const ActuatorParams<double>& base, QuasiStaticDesignSpec spec)
    : base_(base), spec_(std::move(spec)) {
  if (spec_.variables.empty()) throw std::invalid_argument("variables: at least one design variable is required");
  if (spec_.travel_points < 3 || spec_.travel_points > 2001)
    throw std::invalid_argument("travel_points: " + std::to_string(spec_.travel_points) + " is out of range; allowed [3, 2001]");
  if (!(spec_.target_normal_force > 0.0))
    throw std::invalid_argument("target_normal_force_N: must be > 0 N");
  // The reach rule of every other input (model/quasi_static.hpp, OperatingReachError): the
  // figures are computed up to the target's travel, and past diaphragm.valid_travel_max the
  // laws (15), (16) are extrapolations. With no diaphragm parameter among the variables the
  // reach is the base design's for every design, so a target beyond it is refused here.
  // When a diaphragm parameter varies, the reach varies by design, so it becomes a constraint
  // of every design instead (the row after the objective's epigraph rows, below).
  varies_diaphragm_ = VariesDiaphragm(spec_.variables);
  if (!varies_diaphragm_)
    if (const std::string error = OperatingReachError(base_, OperatingVariable::normal_force, spec_.target_normal_force);
        !error.empty())
      throw std::invalid_argument("target_normal_force_N: " + ShortNumber(spec_.target_normal_force) + " N: " + error);

  for (const auto& v : spec_.variables) {
    FieldInfo info{};
    const int index = ParameterIndex(v.parameter, &info);
    if (index < 0) throw std::invalid_argument("variable '" + v.parameter + "': unknown model parameter");
    for (int existing : parameter_index_)
      if (existing == index) throw std::invalid_argument("variable '" + v.parameter + "': declared twice");
    if (!(v.lower < v.upper) || v.lower < info.lower || v.upper > info.upper)
      throw std::invalid_argument("variable '" + v.parameter + "': bounds [" + ShortNumber(v.lower) + ", " + ShortNumber(v.upper) +
                                  "] must satisfy lower < upper inside the parameter's range " + RangeText(info));
    parameter_index_.push_back(index);
    auto copy = base_;
    const double base_value = *ParameterAt(copy, index);
    VariableInfo variable;
    variable.name = v.parameter;
    variable.unit = info.unit;
    variable.lower = v.lower;
    variable.upper = v.upper;
    variable.scale = v.scale > 0.0 ? v.scale : std::max(std::abs(v.lower), std::abs(v.upper));
    variable.initial = std::clamp(v.has_initial ? v.initial : base_value, v.lower, v.upper);
    variables_.push_back(variable);
  }

  const auto& objective = spec_.objective;
  if (objective.measure != ObjectiveMeasure::cycle_energy) {
    objective_output_ = OutputIndex(objective.quantity);
    if (objective_output_ < 0)
      throw std::invalid_argument("objective.quantity: unknown quasi-static output '" + objective.quantity +
                                  "'; expected one of: " + JoinNames(QuasiStaticOutputNames()));
  }
  epigraph_ = objective.measure == ObjectiveMeasure::peak_abs;
  if (epigraph_ && objective.sense != ObjectiveSense::minimize)
    throw std::invalid_argument("objective.sense: a peak can only be minimised");
  objective_.sense = objective.sense;
  switch (objective.measure) {
    case ObjectiveMeasure::peak_abs:
      objective_.name = "peak |" + objective.quantity + "| over the engagement travel";
      objective_.unit = OutputUnit(objective.quantity);
      break;
    case ObjectiveMeasure::at_target:
      objective_.name = objective.quantity + " at Fn = " + ShortNumber(spec_.target_normal_force) + " N";
      objective_.unit = OutputUnit(objective.quantity);
      break;
    case ObjectiveMeasure::cycle_energy:
      objective_.name = "motor energy per engage-release cycle";
      objective_.unit = "J";
      if (!(objective.energy_smoothing_torque > 0.0)) throw std::invalid_argument("objective.energy_smoothing_torque_Nm: must be > 0");
      break;
  }
  // Start design for the grid selection and automatic scales.
  std::vector<double> x0;
  for (const auto& v : variables_) x0.push_back(v.initial);
  const double target0 = PistonTravelForNormalForce(ParamsAt(x0).diaphragm, spec_.target_normal_force);
  // Grid: equally spaced fractions of lp*, plus the first travel of every over-travel
  // constraint so that a range's edge is checked exactly.
  for (int k = 0; k < spec_.travel_points; ++k) fractions_.push_back(double(k) / double(spec_.travel_points - 1));
  for (const auto& cs : spec_.constraints)
    if (cs.location == ConstraintLocation::over_travel && cs.travel_from > 0.0 && cs.travel_from < target0)
      fractions_.push_back(cs.travel_from / target0);
  std::sort(fractions_.begin(), fractions_.end());
  fractions_.erase(std::unique(fractions_.begin(), fractions_.end()), fractions_.end());
  if (epigraph_) {
    VariableInfo bound;
    bound.name = "peak_bound";
    bound.unit = objective_.unit;
    bound.auxiliary = true;
    variables_.push_back(bound);  // bounds and scale set below
    x0.push_back(0.0);
    for (double u : fractions_) {
      const std::string where = "@lp=" + ShortNumber(u * target0 * 1e3) + "mm";
      constraints_.push_back({"peak_bound - q" + where, "objective epigraph", objective_.unit, ConstraintSense::at_least, 0.0, 1.0});
      constraints_.push_back({"peak_bound + q" + where, "objective epigraph", objective_.unit, ConstraintSense::at_least, 0.0, 1.0});
    }
  }

  // The reach row comes before the study's constraints, so that they stay the last rows
  // (QuasiStaticMultiObjectiveProblem appends its objectives' helper constraints to them).
  if (varies_diaphragm_)
    constraints_.push_back({std::string(kTargetWithinValidTravel) + " (diaphragm.valid_travel_max - lp*)",
                            kTargetWithinValidTravel, "m", ConstraintSense::at_least, 0.0,
                            base_.diaphragm.valid_travel_max});

  const auto derived = DerivedDesignQuantityNames();
  for (std::size_t s = 0; s < spec_.constraints.size(); ++s) {
    const auto& cs = spec_.constraints[s];
    ConstraintPlan plan{s, -1, -1, "", {}};
    const std::string field = "constraint '" + cs.name + "'";
    if (cs.location == ConstraintLocation::design) {
      plan.parameter_index = ParameterIndex(cs.quantity, nullptr);
      if (plan.parameter_index < 0) {
        if (std::find(derived.begin(), derived.end(), cs.quantity) == derived.end())
          throw std::invalid_argument(field + ": unknown design quantity '" + cs.quantity + "'; expected a parameter name or one of: " + JoinNames(derived));
        plan.derived = cs.quantity;
      }
      FieldInfo info{};
      const std::string unit = plan.parameter_index >= 0 ? (ParameterIndex(cs.quantity, &info), std::string(info.unit))
                                                         : OutputUnit(cs.quantity);
      constraints_.push_back({cs.name + " (" + cs.quantity + ")", cs.name, unit, cs.sense, cs.bound, 1.0});
    } else {
      plan.output_index = OutputIndex(cs.quantity);
      if (plan.output_index < 0)
        throw std::invalid_argument(field + ": unknown quasi-static output '" + cs.quantity + "'; expected one of: " + JoinNames(QuasiStaticOutputNames()));
      if (cs.location == ConstraintLocation::at_target) {
        plan.points = {fractions_.size() - 1};
      } else {
        for (std::size_t k = 0; k < fractions_.size(); ++k)
          if (fractions_[k] * target0 >= cs.travel_from * (1.0 - 1e-12)) plan.points.push_back(k);
        if (plan.points.empty())
          throw std::invalid_argument(field + ": travel_from is beyond the target travel " + ShortNumber(target0 * 1e3) + " mm");
      }
      for (std::size_t k : plan.points)
        constraints_.push_back({cs.name + "@lp=" + ShortNumber(fractions_[k] * target0 * 1e3) + "mm", cs.name,
                                OutputUnit(cs.quantity), cs.sense, cs.bound, 1.0});
    }
    plans_.push_back(plan);
  }

  // Automatic scales from the start design.
  std::vector<double> g(constraints_.size());
  double f = 0.0;
  if (!Compute<double>(x0, f, g)) throw std::invalid_argument("the model cannot be evaluated at the start design");
  std::size_t offset = 0;
  if (epigraph_) {
    double peak = 0.0;
    for (std::size_t k = 0; k < 2 * fractions_.size(); ++k) peak = std::max(peak, std::abs(g[k]));
    VariableInfo& bound = variables_.back();
    bound.scale = peak > 0.0 ? peak : 1.0;
    bound.lower = 0.0;
    bound.upper = 4.0 * bound.scale;
    bound.initial = peak;
    for (std::size_t k = 0; k < 2 * fractions_.size(); ++k) constraints_[k].scale = bound.scale;
    offset = 2 * fractions_.size();
    f = peak;
  }
  if (varies_diaphragm_) ++offset;  // its scale is set above
  objective_.scale = objective.scale > 0.0 ? objective.scale : (std::abs(f) > 0.0 ? std::abs(f) : 1.0);
  for (const auto& plan : plans_) {
    const auto& cs = spec_.constraints[plan.spec_index];
    const std::size_t count = plan.points.empty() ? 1 : plan.points.size();
    double largest = std::abs(cs.bound);
    for (std::size_t k = 0; k < count; ++k) largest = std::max(largest, std::abs(g[offset + k]));
    const double scale = cs.scale > 0.0 ? cs.scale : (largest > 0.0 ? largest : 1.0);
    for (std::size_t k = 0; k < count; ++k) constraints_[offset + k].scale = scale;
    offset += count;
  }
}

bool QuasiStaticDesignProblem::Evaluate(std::span<const double> x, double& objective, std::span<double> constraints,
                                        std::span<double> objective_gradient, std::span<double> jacobian) const {
  return EvaluateWithJetWidth(x.size() <= static_cast<std::size_t>(NarrowJet::DIMENSION) ? NarrowJet::DIMENSION : kMaxJetVariables,
                              x, objective, constraints, objective_gradient, jacobian);
}

bool QuasiStaticDesignProblem::EvaluateWithJetWidth(int jet_width, std::span<const double> x, double& objective,
                                                    std::span<double> constraints, std::span<double> objective_gradient,
                                                    std::span<double> jacobian) const {
  const auto function = [this](auto xs, auto& f, auto gs) { return Compute(xs, f, gs); };
  if (jet_width == NarrowJet::DIMENSION)
    return JetEvaluate<decltype(function), NarrowJet>(function, x, objective, constraints, objective_gradient, jacobian);
  if (jet_width == kMaxJetVariables)
    return JetEvaluate<decltype(function), GradientJet>(function, x, objective, constraints, objective_gradient, jacobian);
  throw std::invalid_argument("jet_width: 8 or 16");
}

void QuasiStaticDesignProblem::CompleteStart(std::span<double> x) const {
  if (!epigraph_) return;
  std::vector<double> g(constraints_.size());
  double f = 0.0;
  x[parameter_index_.size()] = 0.0;
  if (!Compute<double>(std::span<const double>(x.data(), x.size()), f, g)) return;
  double peak = 0.0;
  for (std::size_t k = 0; k < 2 * fractions_.size(); ++k) peak = std::max(peak, std::abs(g[k]));
  const VariableInfo& bound = variables_.back();
  x[parameter_index_.size()] = std::clamp(peak, bound.lower, bound.upper);
}

ActuatorParams<double> QuasiStaticDesignProblem::ParamsAt(std::span<const double> x) const {
  auto p = base_;
  for (std::size_t j = 0; j < parameter_index_.size(); ++j) *ParameterAt(p, parameter_index_[j]) = x[j];
  return p;
}

std::vector<double> QuasiStaticDesignProblem::DesignOf(const ActuatorParams<double>& params) const {
  auto copy = params;
  std::vector<double> x;
  for (int index : parameter_index_) x.push_back(*ParameterAt(copy, index));
  if (epigraph_) x.push_back(0.0);
  CompleteStart(x);
  return x;
}

DesignFigures QuasiStaticDesignProblem::Figures(const ActuatorParams<double>& p) const {
  return EvaluateDesignFigures(p, spec_.target_normal_force);
}

namespace {

// MinimumOverTravel of q(lp) = value_at(lp) [unit of q] over [travel_begin, travel_end] [m];
// sweep(travels, values) fills values[k] = value_at(travels[k]) for the whole grid at once.
template <class ValueAt, class Sweep>
TravelMinimum MinimumOfTravelFunction(const ValueAt& value_at, const Sweep& sweep, double travel_begin, double travel_end,
                                      int sweep_points) {
  if (sweep_points < 3) throw std::invalid_argument("MinimumOverTravel: sweep_points must be >= 3");
  if (!(travel_end > travel_begin)) return TravelMinimum{value_at(travel_begin), travel_begin};
  std::vector<double> travel(static_cast<std::size_t>(sweep_points)), value(travel.size());
  // Both ends exactly: the kiss point is where the fail-safe margin is often smallest.
  for (std::size_t k = 0; k < travel.size(); ++k)
    travel[k] = k == 0                 ? travel_begin
                : k + 1 == travel.size() ? travel_end
                                         : travel_begin + (travel_end - travel_begin) * double(k) / double(sweep_points - 1);
  sweep(std::span<const double>(travel), std::span<double>(value));
  TravelMinimum best{value[0], travel[0]};
  for (std::size_t k = 1; k < travel.size(); ++k)
    if (value[k] < best.value) best = {value[k], travel[k]};
  // Refine every bracket that can hold a minimum: each interior local minimum of the
  // sweep (bracket [k−1, k+1]) and the end intervals (a dip inside the first or last
  // interval). Brent's method to half the double mantissa (2^-26 relative in travel, the
  // most a minimum can be located to): near a smooth minimum the value's error is of
  // order (travel error)² · curvature, below 1e-9 N for the fail-safe margin here.
  const auto refine = [&](std::size_t low, std::size_t high) {
    const auto [lp, v] = boost::math::tools::brent_find_minima(value_at, travel[low], travel[high],
                                                               std::numeric_limits<double>::digits / 2);
    if (v < best.value) best = {v, lp};
  };
  refine(0, 1);
  refine(travel.size() - 2, travel.size() - 1);
  for (std::size_t k = 1; k + 1 < travel.size(); ++k)
    if (value[k] <= value[k - 1] && value[k] <= value[k + 1]) refine(k - 1, k + 1);
  return best;
}

}  // namespace

TravelMinimum MinimumOverTravel(const ActuatorParams<double>& p,
                                const std::function<double(const QuasiStaticPoint<double>&)>& quantity,
                                double travel_begin, double travel_end, int sweep_points) {
  const DerivedScrewParams<double> screw = DeriveScrewParams(p.screw);
  const auto value_at = [&](double lp) {
    return quantity(EvaluateQuasiStaticAtPosition(p, screw, LeverPositionAt(p, screw.travel_per_radian, OperatingVariable::piston_travel, lp)));
  };
  const auto sweep = [&](std::span<const double> travel, std::span<double> value) {
    for (std::size_t k = 0; k < travel.size(); ++k) value[k] = value_at(travel[k]);
  };
  return MinimumOfTravelFunction(value_at, sweep, travel_begin, travel_end, sweep_points);
}

TravelMinimum MinimumFailSafeMargin(const ActuatorParams<double>& p, double travel_begin, double travel_end,
                                    int sweep_points) {
  // Only Fc − Fseq (model/quasi_static_sweep.hpp): the same doubles as the whole point's.
  const auto margin_at = [&](double lp) { return FailSafeMarginAtPistonTravel(p, lp); };
  const auto sweep = [&](std::span<const double> travel, std::span<double> margin) { SweepFailSafeMargins(p, travel, margin); };
  return MinimumOfTravelFunction(margin_at, sweep, travel_begin, travel_end, sweep_points);
}

DesignFigures EvaluateDesignFigures(const ActuatorParams<double>& p, double target_normal_force) {
  DesignFigures d;
  d.piston_travel_at_target_m = PistonTravelForNormalForce(p.diaphragm, target_normal_force);
  const int points = 401;
  const double kiss = p.diaphragm.kiss_point;
  const TravelMinimum fail_safe = MinimumFailSafeMargin(p, kiss, std::max(kiss, d.piston_travel_at_target_m), points);
  d.min_fail_safe_margin_N = fail_safe.value;
  d.min_fail_safe_margin_travel_m = fail_safe.piston_travel_m;
  d.min_spring_force_N = kInfinity;
  // The figures read only the engagement quantities (model/quasi_static_sweep.hpp), the
  // screw's tangent and torque ratios once per design: the same doubles as EvaluateQuasiStaticAt's.
  const EngagementSweepScrew<double> screw = DeriveEngagementSweepScrew(p.screw);
  std::vector<double> travel(static_cast<std::size_t>(points));
  for (int k = 0; k < points; ++k) travel[static_cast<std::size_t>(k)] = d.piston_travel_at_target_m * double(k) / double(points - 1);
  EngagementSweep sweep;
  SweepEngagement(p, screw, travel, sweep);
  EngagementPoint<double> previous{};
  for (int k = 0; k < points; ++k) {
    const EngagementPoint<double> q = sweep.At(static_cast<std::size_t>(k));
    d.peak_motor_torque_engaging_Nm = std::max(d.peak_motor_torque_engaging_Nm, std::abs(q.motor_torque_engaging));
    d.peak_motor_current_engaging_A = std::max(d.peak_motor_current_engaging_A, std::abs(q.motor_current_engaging));
    d.min_spring_force_N = std::min(d.min_spring_force_N, q.spring_force);
    if (k > 0) {
      const double step = q.motor_angle - previous.motor_angle;
      d.cycle_energy_J += 0.5 * step *
                          (std::max(q.motor_torque_engaging, 0.0) + std::max(previous.motor_torque_engaging, 0.0) +
                           std::max(-q.motor_torque_releasing, 0.0) + std::max(-previous.motor_torque_releasing, 0.0));
    }
    if (k == points - 1) {
      d.motor_angle_at_target_rad = q.motor_angle;
      d.motor_torque_at_target_Nm = q.motor_torque_engaging;
      d.motor_current_at_target_A = q.motor_current_engaging;
      d.aiding_force_at_target_N = q.aiding_force;
      d.torque_saving_at_target_1 = q.piston_force != 0.0 ? q.aiding_force / q.piston_force : 0.0;  // as QuasiStaticPoint's
    }
    previous = q;
  }
  return d;
}

}  // namespace clutchopt::optimize
