#include "uq/parameter_target.hpp"

#include "model/parameter_lookup.hpp"

namespace clutchopt {

bool ResolveParameterTarget(const std::string& name, ParameterTarget& target, std::string* why, bool allow_controller) {
  if (name == kPistonForceScaleName) {
    target = ParameterTarget{name, std::string(kPistonForceScaleName) + "_1", "1", "1", 1.0, 0.0, 10.0, -1, -1};
    return true;
  }
  if (name.starts_with("controller.")) {
    ControllerParams<double> probe;
    int index = 0, found = -1;
    FieldInfo info{};
    VisitFields(probe, [&](double&, const FieldInfo& field) {
      if (found < 0 && name == std::string("controller.") + field.name) found = index, info = field;
      ++index;
    });
    if (found < 0 || !allow_controller) {
      if (why)
        *why = found < 0 ? "unknown controller setting '" + name + "' (model/controller.hpp: controller.position_gain, ...)"
                         : "controller settings ('" + name + "') are allowed only as sensitivity factors";
      return false;
    }
    target = ParameterTarget{name, name + "_" + ColumnSafeUnit(info.unit), info.unit, info.unit, 1.0, info.lower, info.upper, -1, found};
    return true;
  }
  ActuatorParams<double> probe;
  FieldInfo info{};
  std::string parameter = name;
  double scale = 1.0;
  if (!FindField(probe, parameter, &info)) {
    if (!(name.size() > 3 && name.ends_with("_mm") && FindField(probe, name.substr(0, name.size() - 3), &info))) {
      if (why) *why = UnknownParameterMessage(name) + "; besides the parameters: " + kPistonForceScaleName;
      return false;
    }
    parameter = name.substr(0, name.size() - 3);
    if (std::string(info.unit) != "m") {
      if (why) *why = "only lengths (unit m) take a _mm name; " + parameter + " is in " + info.unit;
      return false;
    }
    scale = 1e-3;
  }
  int index = 0, found = -1;
  VisitFields(probe, [&](const char* group, double&, const FieldInfo& field) {
    if (found < 0 && parameter == std::string(group) + "." + field.name) found = index;
    ++index;
  });
  target = ParameterTarget{parameter, ParameterColumnName(parameter), info.unit, scale == 1.0 ? info.unit : "mm",
                           scale, info.lower, info.upper, found, -1};
  return true;
}

double ControllerTargetValue(const ParameterTarget& target, const ControllerParams<double>& controller) {
  auto copy = controller;
  double value = 0.0;
  int index = 0;
  VisitFields(copy, [&](double& x, const FieldInfo&) {
    if (index++ == target.controller_index) value = x;
  });
  return value;
}

void SetControllerTarget(const ParameterTarget& target, double value, ControllerParams<double>& controller) {
  int index = 0;
  VisitFields(controller, [&](double& x, const FieldInfo&) {
    if (index++ == target.controller_index) x = value;
  });
}

}  // namespace clutchopt
