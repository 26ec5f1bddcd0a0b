#include "optimize/quasi_static_multi_objective.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "model/plain_text.hpp"  // JoinNames

namespace clutchopt::optimize {

namespace {

struct QuantityDefinition {
  const char* name;
  const char* underlying;  ///< model quantity: output or parameter name ("" for cycle energy)
  ConstraintLocation location;
  const char* sense;       ///< "minimize", "maximize", "either"
  const char* unit;
  bool absolute;           ///< a peak of |q|
  bool inner_objective;    ///< cycle energy
};

const std::vector<QuantityDefinition>& Definitions() {
  static const std::vector<QuantityDefinition> definitions = {
      {"peak_motor_torque_engaging_Nm", "motor_torque_engaging_Nm", ConstraintLocation::over_travel, "minimize", "N*m", true, false},
      {"peak_motor_current_engaging_A", "motor_current_engaging_A", ConstraintLocation::over_travel, "minimize", "A", true, false},
      {"min_fail_safe_margin_N", "fail_safe_margin_N", ConstraintLocation::over_travel, "maximize", "N", false, false},
      {"cycle_energy_J", "cycle_energy", ConstraintLocation::design, "either", "J", false, true},
      {"aiding_force_at_target_N", "aiding_force_N", ConstraintLocation::at_target, "either", "N", false, false},
      {"spring_preload_N", "spring.preload", ConstraintLocation::design, "either", "N", false, false},
      {"lever_length_m", "lever.slider_arm", ConstraintLocation::design, "either", "m", false, false},
  };
  return definitions;
}

const QuantityDefinition* Find(const std::string& quantity) {
  for (const auto& d : Definitions())
    if (quantity == d.name) return &d;
  return nullptr;
}

}  // namespace

std::vector<std::string> QuasiStaticObjectiveQuantities() {
  std::vector<std::string> names;
  for (const auto& d : Definitions()) names.push_back(d.name);
  return names;
}

std::string AllowedSense(const std::string& quantity) {
  const auto* d = Find(quantity);
  return d ? d->sense : "";
}

std::string UnderlyingQuantity(const std::string& quantity) {
  const auto* d = Find(quantity);
  return d ? d->underlying : "";
}

std::string ObjectiveUnit(const std::string& quantity) {
  const auto* d = Find(quantity);
  return d ? d->unit : "";
}

QuasiStaticMultiObjectiveProblem::QuasiStaticMultiObjectiveProblem(const ActuatorParams<double>& base,
                                                                   QuasiStaticMultiObjectiveSpec spec)
    : spec_(std::move(spec)) {
  if (spec_.objectives.size() < 2 || spec_.objectives.size() > kMaxObjectives)
    throw std::invalid_argument("objective: " + std::to_string(spec_.objectives.size()) + " given; allowed 2 or 3");
  QuasiStaticDesignSpec inner;
  inner.variables = spec_.variables;
  inner.constraints = spec_.constraints;
  inner.target_normal_force = spec_.target_normal_force;
  inner.travel_points = spec_.travel_points;
  // The inner objective: cycle energy when asked for, else a cheap placeholder never used.
  inner.objective.measure = ObjectiveMeasure::at_target;
  inner.objective.quantity = "motor_angle_rad";
  inner.objective.scale = 1.0;
  for (std::size_t i = 0; i < spec_.objectives.size(); ++i) {
    const auto& o = spec_.objectives[i];
    const auto* d = Find(o.quantity);
    if (!d)
      throw std::invalid_argument("objective " + std::to_string(i + 1) + ": unknown quantity '" + o.quantity +
                                  "'; expected one of: " + JoinNames(QuasiStaticObjectiveQuantities()));
    const std::string allowed = d->sense;
    if (allowed != "either" && (allowed == "minimize") != (o.sense == ObjectiveSense::minimize))
      throw std::invalid_argument("objective " + std::to_string(i + 1) + ": " + o.quantity + " can only be " +
                                  (allowed == "minimize" ? "minimized" : "maximized"));
    for (std::size_t j = 0; j < i; ++j)
      if (spec_.objectives[j].quantity == o.quantity)
        throw std::invalid_argument("objective " + std::to_string(i + 1) + ": " + o.quantity + " is already objective " +
                                    std::to_string(j + 1));
    for (const auto& c : spec_.constraints)
      if (c.quantity == d->underlying)
        throw std::invalid_argument("objective " + std::to_string(i + 1) + ": " + o.quantity + " is also constraint '" + c.name +
                                    "' (" + c.quantity + "); an objective cannot be constrained as well");
    if (d->inner_objective) {
      inner.objective.measure = ObjectiveMeasure::cycle_energy;
      inner.objective.sense = o.sense;
      inner.objective.scale = 0.0;  // automatic
      continue;
    }
    QuasiStaticConstraintSpec helper;
    helper.name = "objective " + std::to_string(i + 1) + " (" + o.quantity + ")";
    helper.quantity = d->underlying;
    helper.location = d->location;
    helper.sense = ConstraintSense::at_least;
    helper.bound = 0.0;
    helper.scale = 1.0;
    helper.travel_from = d->location == ConstraintLocation::over_travel ? o.travel_from : 0.0;
    inner.constraints.push_back(helper);
  }
  inner_ = std::make_unique<QuasiStaticDesignProblem>(base, inner);

  variables_ = inner_->Variables();
  const auto& rows = inner_->Constraints();
  // Rows of the study's constraints come first (one group per spec, in order).
  std::size_t own = 0;
  while (own < rows.size() && rows[own].group.rfind("objective ", 0) != 0) ++own;
  own_rows_ = own;
  constraints_.assign(rows.begin(), rows.begin() + static_cast<std::ptrdiff_t>(own));

  // Objective sources and automatic scales (|value at the start design|, or 1).
  const auto start = StartDesign();
  std::vector<double> g(rows.size());
  double f = 0.0;
  if (!inner_->Evaluate(start, f, g, {}, {})) throw std::invalid_argument("the model cannot be evaluated at the start design");
  std::size_t row = own;
  for (std::size_t i = 0; i < spec_.objectives.size(); ++i) {
    const auto& o = spec_.objectives[i];
    const auto* d = Find(o.quantity);
    Source source;
    ObjectiveInfo info;
    info.name = o.quantity;
    info.unit = d->unit;
    info.sense = o.sense;
    double value = 0.0;
    if (d->inner_objective) {
      source.inner_objective = true;
      source.count = 1;
      value = f;
    } else {
      const std::string group = "objective " + std::to_string(i + 1) + " (" + o.quantity + ")";
      source.first = row;
      while (row < rows.size() && rows[row].group == group) ++row;
      source.count = row - source.first;
      source.absolute = d->absolute;
      value = g[source.first];
      for (std::size_t r = source.first; r < row; ++r)
        value = d->absolute ? std::max(value, std::abs(g[r])) : (o.sense == ObjectiveSense::minimize ? std::max(value, g[r]) : std::min(value, g[r]));
    }
    info.scale = std::abs(value) > 0.0 ? std::abs(value) : 1.0;
    sources_.push_back(source);
    objectives_.push_back(info);
    piece_counts_.push_back(source.absolute ? 2 * source.count : source.count);
  }
}

std::vector<double> QuasiStaticMultiObjectiveProblem::StartDesign() const {
  std::vector<double> x;
  for (const auto& v : inner_->Variables()) x.push_back(v.initial);
  return x;
}

bool QuasiStaticMultiObjectiveProblem::Evaluate(std::span<const double> x, std::span<double> pieces,
                                                std::span<double> constraints, std::span<double> pieces_jacobian,
                                                std::span<double> constraints_jacobian) const {
  const std::size_t n = variables_.size();
  const std::size_t rows = inner_->Constraints().size();
  const bool gradients = !pieces_jacobian.empty() || !constraints_jacobian.empty();
  std::vector<double> g(rows), gradient(gradients ? n : 0), jacobian(gradients ? rows * n : 0);
  double f = 0.0;
  if (!inner_->Evaluate(x, f, g, gradient, jacobian)) return false;
  std::copy(g.begin(), g.begin() + static_cast<std::ptrdiff_t>(own_rows_), constraints.begin());
  if (!constraints_jacobian.empty())
    std::copy(jacobian.begin(), jacobian.begin() + static_cast<std::ptrdiff_t>(own_rows_ * n), constraints_jacobian.begin());
  std::size_t piece = 0;
  for (const auto& source : sources_) {
    if (source.inner_objective) {
      pieces[piece] = f;
      if (!pieces_jacobian.empty()) std::copy(gradient.begin(), gradient.end(), pieces_jacobian.begin() + static_cast<std::ptrdiff_t>(piece * n));
      ++piece;
      continue;
    }
    for (double sign : source.absolute ? std::vector<double>{1.0, -1.0} : std::vector<double>{1.0})
      for (std::size_t r = source.first; r < source.first + source.count; ++r, ++piece) {
        pieces[piece] = sign * g[r];
        if (!pieces_jacobian.empty())
          for (std::size_t j = 0; j < n; ++j) pieces_jacobian[piece * n + j] = sign * jacobian[r * n + j];
      }
  }
  return true;
}

}  // namespace clutchopt::optimize
