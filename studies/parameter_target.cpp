#include "studies/parameter_target.hpp"

#include "studies/parameter_file.hpp"
#include "studies/surface_output.hpp"

namespace clutchopt {

bool ResolveParameterTarget(const std::string& name, ParameterTarget& target, std::string* why) {
  if (name == kPistonForceScaleName) {
    target = ParameterTarget{name, std::string(kPistonForceScaleName) + "_1", "1", "1", 1.0, 0.0, 10.0, -1};
    return true;
  }
  ActuatorParams<double> probe;
  FieldInfo info{};
  std::string parameter = name;
  double scale = 1.0;
  if (!FindField(probe, parameter, &info)) {
    if (!(name.size() > 3 && name.ends_with("_mm") && FindField(probe, name.substr(0, name.size() - 3), &info))) {
      if (why) *why = UnknownParameterMessage(name) + " (or " + kPistonForceScaleName + ")";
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
  target = ParameterTarget{parameter, SurfaceColumnName(parameter), info.unit, scale == 1.0 ? info.unit : "mm",
                           scale, info.lower, info.upper, found};
  return true;
}

}  // namespace clutchopt
