// Design variables of the closed-loop problems (Problems 2 and 3): one scalar of a
// ForceAidedSystem (simulate/closed_loop.hpp) addressed by its full user-facing name,
//   "group.field"       a parameter of ActuatorParams (model/actuator_params.hpp),
//                       e.g. "spring.preload" [N], "limits.current_limit" [A];
//   "controller.field"  a gain of ControllerParams (model/controller.hpp),
//                       e.g. "controller.position_gain" [A/rad].
// The names, units and allowed ranges are those of the structs' VisitFields lists, so a
// study file spells a variable exactly as `clutchopt params` prints it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "model/actuator_params.hpp"
#include "model/controller.hpp"
#include "simulate/closed_loop.hpp"

namespace clutchopt::optimize {

/// Where one named scalar lives in a ForceAidedSystem.
struct SystemParameterRef {
  std::string name;         ///< full name, e.g. "controller.position_gain"
  bool in_controller = false;  ///< true: ControllerParams; false: ActuatorParams
  int index = -1;           ///< position in that struct's VisitFields order
  FieldInfo info{};         ///< unit and allowed range
};

/// The reference of `name`, or nothing when no actuator or controller parameter has it.
inline std::optional<SystemParameterRef> FindSystemParameter(const std::string& name) {
  SystemParameterRef ref;
  ref.name = name;
  int k = 0;
  ActuatorParams<double> actuator;
  VisitFields(actuator, [&](const char* group, double&, const FieldInfo& info) {
    if (ref.index < 0 && name == std::string(group) + "." + info.name) ref.index = k, ref.info = info;
    ++k;
  });
  if (ref.index >= 0) return ref;
  k = 0;
  ControllerParams<double> controller;
  VisitFields(controller, [&](double&, const FieldInfo& info) {
    if (ref.index < 0 && name == std::string("controller.") + info.name) ref.index = k, ref.info = info;
    ++k;
  });
  if (ref.index < 0) return std::nullopt;
  ref.in_controller = true;
  return ref;
}

/// Every name FindSystemParameter accepts, for error messages.
inline std::vector<std::string> SystemParameterNames() {
  std::vector<std::string> names;
  ActuatorParams<double> actuator;
  VisitFields(actuator, [&](const char* group, double&, const FieldInfo& info) {
    names.push_back(std::string(group) + "." + info.name);
  });
  ControllerParams<double> controller;
  VisitFields(controller, [&](double&, const FieldInfo& info) { names.push_back(std::string("controller.") + info.name); });
  return names;
}

/// The scalar `ref` addresses in `system` (valid while `system` lives).
template <class T>
T& SystemParameter(ForceAidedSystem<T>& system, const SystemParameterRef& ref) {
  T* found = nullptr;
  int k = 0;
  if (ref.in_controller) {
    VisitFields(system.controller, [&](T& value, const FieldInfo&) {
      if (k++ == ref.index) found = &value;
    });
  } else {
    VisitFields(system.actuator, [&](const char*, T& value, const FieldInfo&) {
      if (k++ == ref.index) found = &value;
    });
  }
  return *found;  // ref came from FindSystemParameter, so the index exists
}

}  // namespace clutchopt::optimize
