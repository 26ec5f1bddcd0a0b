#include "analysis/surface.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <utility>

#include "model/format_number.hpp"
#include "model/parameter_lookup.hpp"
#include "model/quasi_static.hpp"

namespace clutchopt {
namespace {

// An operating variable in SI (the readers convert a key in another unit, piston_travel_mm).
bool IsOperating(const std::string& name) {
  const OperatingKey* key = FindOperatingKey(name);
  return key && key->to_si == 1.0;
}
bool IsRatio(const std::string& name) { return name == "lever.l1_over_l2" || name == "lever.l0_over_l2"; }

// Sets a parameter or ratio axis value on params.
void ApplyAxis(ActuatorParams<double>& params, const std::string& name, double value) {
  if (name == "lever.l1_over_l2") {
    params.lever.piston_arm = value * params.lever.spring_pivot_distance;
  } else if (name == "lever.l0_over_l2") {
    params.lever.spring_attachment_arm = value * params.lever.spring_pivot_distance;
  } else if (double* field = FindField(params, name)) {
    *field = value;
  }
}

double OutputValue(QuasiStaticPoint<double>& q, const std::string& output) {
  double result = std::nan("");
  VisitOutputs(q, [&](const char* name, double& value) {
    if (output == name) result = value;
  });
  return result;
}

// The name and value of an axis as the user wrote them.
const WrittenName& WrittenOf(const SurfaceSpec& spec, const SurfaceAxis* axis) {
  return axis == &spec.x ? spec.x_written : spec.y_written;
}
std::string ShownName(const SurfaceSpec& spec, const SurfaceAxis* axis) { return WrittenOf(spec, axis).Shown(axis->variable); }
std::string ShownValue(const SurfaceSpec& spec, const SurfaceAxis* axis, double value_si) {
  return FormatShortest(WrittenOf(spec, axis).Shown(value_si));
}

// "grid point x = X, y = Y" of the cell at the SI values x, y of the axes (an operating
// axis' too), as written; " at NAME = V" after it for the fixed operating point.
std::string CellText(const SurfaceSpec& spec, double x, double y) {
  std::string text = "grid point " + ShownName(spec, &spec.x) + " = " + ShownValue(spec, &spec.x, x) + ", " +
                     ShownName(spec, &spec.y) + " = " + ShownValue(spec, &spec.y, y);
  if (!IsOperating(spec.x.variable) && !IsOperating(spec.y.variable))
    text += " at " + spec.at_written.Shown(spec.at_variable) + " = " + FormatShortest(spec.at_written.Shown(spec.at_value));
  return text;
}

}  // namespace

std::vector<double> SurfaceAxis::Values() const {
  std::vector<double> values(static_cast<std::size_t>(points));
  for (int k = 0; k < points; ++k) {
    const double t = static_cast<double>(k) / (points - 1);
    values[static_cast<std::size_t>(k)] =
        log ? std::exp(std::log(from) + t * (std::log(to) - std::log(from))) : from + t * (to - from);
  }
  values.back() = to;
  return values;
}

std::string SurfaceColumnName(const std::string& variable) {
  if (IsRatio(variable)) return variable + "_1";
  return ParameterColumnName(variable);  // operating variables carry their unit already
}

bool IsSurfaceVariable(const std::string& name) {
  ActuatorParams<double> p;
  return IsOperating(name) || IsRatio(name) || FindField(p, name) != nullptr;
}

void CheckSurfaceSpec(const SurfaceSpec& spec) {
  const auto outputs = QuasiStaticOutputNames();
  if (std::find(outputs.begin(), outputs.end(), spec.output) == outputs.end()) {
    std::string list;
    for (const auto& n : outputs) list += (list.empty() ? "" : ", ") + n;
    throw std::invalid_argument("output: unknown quasi-static output '" + spec.output + "'; expected one of: " + list);
  }
  for (const auto* axis : {&spec.x, &spec.y}) {
    const std::string which = axis == &spec.x ? "x" : "y";
    if (!IsSurfaceVariable(axis->variable))
      throw std::invalid_argument(which + ".variable: unknown variable '" + axis->variable +
                                  "'; expected an operating variable (" + OperatingKeyList() +
                                  "), lever.l1_over_l2, lever.l0_over_l2 or a parameter name, a length also as NAME_mm in mm "
                                  "(clutchopt params)");
    if (axis->points < kMinAxisPoints || axis->points > kMaxAxisPoints)
      throw std::invalid_argument(which + ".points: " + std::to_string(axis->points) + " is out of range; allowed [" +
                                  std::to_string(kMinAxisPoints) + ", " + std::to_string(kMaxAxisPoints) + "]");
    if (!(axis->to > axis->from))
      throw std::invalid_argument(which + ": 'to' (" + FormatNumber(axis->to) + ") must be greater than 'from' (" +
                                  FormatNumber(axis->from) + ")");
    if (axis->log && !(axis->from > 0.0))
      throw std::invalid_argument(which + ".from: a log axis needs from > 0, got " + FormatNumber(axis->from));
  }
  const long long cells = static_cast<long long>(spec.x.points) * spec.y.points;
  if (cells > kMaxSurfaceCells)
    throw std::invalid_argument("y.points: x.points x y.points = " + std::to_string(spec.x.points) + " x " +
                                std::to_string(spec.y.points) + " = " + std::to_string(cells) +
                                " cells; allowed at most " + std::to_string(kMaxSurfaceCells));
  if (spec.x.variable == spec.y.variable) throw std::invalid_argument("y.variable: x and y are the same variable");
  if (IsOperating(spec.x.variable) && IsOperating(spec.y.variable))
    throw std::invalid_argument("y.variable: at most one axis may be an operating variable");
  if (!IsOperating(spec.at_variable))
    throw std::invalid_argument("at: '" + spec.at_variable +
                                "' is not an operating variable (" + OperatingKeyList() + ")");
  if (const std::string error = OperatingValueError(ParseOperatingVariable(spec.at_variable), spec.at_value); !error.empty())
    throw std::invalid_argument("at: " + spec.at_variable + " = " + FormatNumber(spec.at_value) + ": " + error);
  for (const auto* axis : {&spec.x, &spec.y})
    if (IsOperating(axis->variable))
      if (const std::string error = OperatingValueError(ParseOperatingVariable(axis->variable), axis->from); !error.empty())
        throw std::invalid_argument(std::string(axis == &spec.x ? "x" : "y") + ".from: " + axis->variable + " = " +
                                    FormatNumber(axis->from) + ": " + error);
}

std::optional<SurfaceReachProblem> FindUnreachableSurfacePoint(const ActuatorParams<double>& params, const SurfaceSpec& spec) {
  const SurfaceAxis* sweeping = IsOperating(spec.x.variable) ? &spec.x : IsOperating(spec.y.variable) ? &spec.y : nullptr;
  const std::string operating = sweeping ? sweeping->variable : spec.at_variable;
  // The refusal names the operating key and the cell as written, values in their units (mm).
  const WrittenName& operating_as_written = sweeping ? WrittenOf(spec, sweeping) : spec.at_written;
  const std::string operating_written = operating_as_written.Shown(operating);
  const char* travel_unit = operating_as_written.to_si == 1e-3 ? "mm" : "m";
  const OperatingVariable kind = ParseOperatingVariable(operating);
  const bool force = kind == OperatingVariable::normal_force || kind == OperatingVariable::piston_force;
  const std::string axis = sweeping == &spec.x ? "x" : sweeping == &spec.y ? "y" : "at";
  // Only a parameter axis changes what the diaphragm reaches or the lever's range in the
  // operating coordinate; the largest force asked for is the operating axis' `to` (or the
  // fixed point's value) in every cell, and an angle or a travel is checked at both ends.
  const double high = sweeping ? std::max(sweeping->from, sweeping->to) : spec.at_value;
  const double low = sweeping ? std::min(sweeping->from, sweeping->to) : spec.at_value;
  const SurfaceAxis* parameter_axes[] = {&spec.x, &spec.y};
  const std::vector<double> xs = IsOperating(spec.x.variable) ? std::vector<double>{0.0} : spec.x.Values();
  const std::vector<double> ys = IsOperating(spec.y.variable) ? std::vector<double>{0.0} : spec.y.Values();
  for (double x : xs) {
    for (double y : ys) {
      ActuatorParams<double> p = params;
      if (!IsOperating(spec.x.variable)) ApplyAxis(p, spec.x.variable, x);
      if (!IsOperating(spec.y.variable)) ApplyAxis(p, spec.y.variable, y);
      try {
        Validate(p);
      } catch (const std::invalid_argument&) {
        continue;  // ComputeSurface names the invalid cell
      }
      double asked = high;
      std::string error = OperatingReachError(p, kind, asked, travel_unit);
      if (error.empty() && !force) error = OperatingReachError(p, kind, asked = low, travel_unit);
      if (error.empty()) continue;
      std::string cell;
      for (const SurfaceAxis* other : parameter_axes)  // the cell, when an axis changes what the diaphragm reaches
        if (!IsOperating(other->variable) && (force ? other->variable.starts_with("diaphragm.")
                                                         : other->variable.starts_with("lever.") || other->variable.starts_with("screw.")))
          cell += (cell.empty() ? " (at " : ", ") + ShownName(spec, other) + " = " + ShownValue(spec, other, other == &spec.x ? x : y);
      if (!cell.empty()) cell += ")";
      const bool at_from = sweeping && asked == sweeping->from && asked != sweeping->to;
      return SurfaceReachProblem{axis, operating_written + " = " + FormatShortest(operating_as_written.Shown(asked)) + cell + ": " + error,
                                 at_from ? "from" : "to"};
    }
  }
  return std::nullopt;
}

namespace {

// The axis a cell's invalid parameters stem from: the one whose variable (or, for a lever
// ratio, the arm it sets) is the field Validate names, else the later parameter axis.
const SurfaceAxis* AxisOfInvalidField(const SurfaceSpec& spec, const std::string& field) {
  const auto sets = [&](const SurfaceAxis& a) {
    return a.variable == field || (a.variable == "lever.l1_over_l2" && field == "lever.piston_arm") ||
           (a.variable == "lever.l0_over_l2" && field == "lever.spring_attachment_arm");
  };
  for (const SurfaceAxis* a : {&spec.x, &spec.y})
    if (!IsOperating(a->variable) && sets(*a)) return a;
  return IsOperating(spec.y.variable) ? &spec.x : &spec.y;
}

// "allowed lever_angle_rad in [0, 0.165148677] rad here": the operating values whose piston
// travel lies in [0, valid_travel_max] with the cell's lever and screw, in the unit written
// (travels and angles grow together from 0 at the open position, (14), (17)); a force's
// reach was checked before (FindUnreachableSurfacePoint).
std::string ValidTravelRangeText(const ActuatorParams<double>& p, OperatingVariable kind, const std::string& name,
                                 const WrittenName& written) {
  const double end = p.diaphragm.valid_travel_max;
  const double tangent = LeverTangentFromPistonTravel(p.lever, end);
  double largest = 0.0;
  const char* unit = "";
  switch (kind) {
    case OperatingVariable::piston_travel: largest = written.Shown(end), unit = written.to_si == 1.0 ? "m" : "mm"; break;
    case OperatingVariable::lever_angle: largest = std::atan(tangent), unit = "rad"; break;
    case OperatingVariable::motor_angle: largest = MotorAngleFromLeverTangent(p.lever, ScrewTravelPerRadian(p.screw), tangent), unit = "rad"; break;
    default: return "allowed: axis ranges that keep the piston travel within it";
  }
  return "allowed " + name + " in [0, " + FormatAtMost(largest) + "] " + unit + " there";
}

}  // namespace

std::optional<SurfaceReachProblem> FindSurfaceInputProblem(const ActuatorParams<double>& params, const SurfaceSpec& spec) {
  if (auto unreachable = FindUnreachableSurfacePoint(params, spec)) return unreachable;
  const SurfaceAxis* sweeping = IsOperating(spec.x.variable) ? &spec.x : IsOperating(spec.y.variable) ? &spec.y : nullptr;
  const OperatingVariable kind = ParseOperatingVariable(sweeping ? sweeping->variable : spec.at_variable);
  const WrittenName& operating_written = sweeping ? WrittenOf(spec, sweeping) : spec.at_written;
  const std::string operating_name = operating_written.Shown(sweeping ? sweeping->variable : spec.at_variable);
  const std::vector<double> operating = sweeping ? sweeping->Values() : std::vector<double>{spec.at_value};
  const std::vector<double> xs = IsOperating(spec.x.variable) ? std::vector<double>{0.0} : spec.x.Values();
  const std::vector<double> ys = IsOperating(spec.y.variable) ? std::vector<double>{0.0} : spec.y.Values();
  const bool needs_laws = DependsOnDiaphragmLaws(spec.output);
  // The cell as written, the operating axis at `value`.
  const auto cell_text = [&](double x, double y, double value) {
    return CellText(spec, sweeping == &spec.x ? value : x, sweeping == &spec.y ? value : y);
  };
  for (std::size_t i = 0; i < xs.size(); ++i) {
    for (std::size_t j = 0; j < ys.size(); ++j) {
      ActuatorParams<double> p = params;
      if (!IsOperating(spec.x.variable)) ApplyAxis(p, spec.x.variable, xs[i]);
      if (!IsOperating(spec.y.variable)) ApplyAxis(p, spec.y.variable, ys[j]);
      try {
        Validate(p);
      } catch (const ValidationError& error) {
        const SurfaceAxis* axis = AxisOfInvalidField(spec, error.field());
        const std::size_t index = axis == &spec.x ? i : j;
        return SurfaceReachProblem{axis == &spec.x ? "x" : "y",
                                   cell_text(xs[i], ys[j], operating.front()) + " gives invalid parameters: " + error.what(),
                                   index == 0 ? "from" : "to"};
      }
      if (!needs_laws) continue;
      const double travel_per_radian = ScrewTravelPerRadian(p.screw);
      for (std::size_t k = 0; k < operating.size(); ++k) {
        const double travel = LeverPositionAt(p, travel_per_radian, kind, operating[k]).piston_travel;
        if (WithinValidTravel(p.diaphragm, travel)) continue;
        return SurfaceReachProblem{sweeping == &spec.x ? "x" : sweeping == &spec.y ? "y" : "at",
                                   cell_text(xs[i], ys[j], operating[k]) + ": the " + OutsideValidTravelText(p.diaphragm, travel) +
                                       ", and " + spec.output + " needs them; " +
                                       ValidTravelRangeText(p, kind, operating_name, operating_written) +
                                       " (or an output of the lever or the spring)",
                                   k == 0 ? "from" : "to"};
      }
    }
  }
  return std::nullopt;
}

SurfaceResult ComputeSurface(const ActuatorParams<double>& params, const SurfaceSpec& spec,
                             const std::function<void(std::size_t rows_done)>& before_row) {
  CheckSurfaceSpec(spec);
  if (const auto problem = FindSurfaceInputProblem(params, spec)) throw std::invalid_argument(problem->axis + ": " + problem->message);
  SurfaceResult result{spec, spec.x.Values(), spec.y.Values(), {}};
  result.values.resize(result.x.size() * result.y.size());
  std::string operating = spec.at_variable;
  double operating_value = spec.at_value;
  for (std::size_t i = 0; i < result.x.size(); ++i) {
    if (before_row) before_row(i);
    for (std::size_t j = 0; j < result.y.size(); ++j) {
      ActuatorParams<double> p = params;
      for (const auto& [axis, value] : {std::pair{&spec.x, result.x[i]}, std::pair{&spec.y, result.y[j]}}) {
        if (IsOperating(axis->variable)) {
          operating = axis->variable;
          operating_value = value;
        } else {
          ApplyAxis(p, axis->variable, value);
        }
      }
      // Every cell's parameters and piston travel were checked above (FindSurfaceInputProblem).
      auto q = EvaluateQuasiStaticAt(p, ParseOperatingVariable(operating), operating_value);
      const double value = OutputValue(q, spec.output);
      // A non-finite cell would reach the CSV, the plot and the summary's extremes.
      if (!std::isfinite(value))
        throw std::invalid_argument(CellText(spec, result.x[i], result.y[j]) + ": " + spec.output +
                                    " is not finite there; allowed: axis ranges where the output is defined");
      result.values[i * result.y.size() + j] = value;
    }
  }
  return result;
}

}  // namespace clutchopt
