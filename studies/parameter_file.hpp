// Resolving the actuator parameters a user asks for: a named parameter set and diaphragm,
// then overrides from a TOML parameter file, then `--set name=value` assignments.
//
// Keys are the full field names of model/actuator_params.hpp ("spring.stiffness", or a
// [spring] table with `stiffness = ...`), in SI units. A field whose unit is m also takes
// a "_mm" key in millimetres ("lever.slider_arm_mm = 180"). Top-level keys
// `parameter_set` (paper, paper-printed-ks, no-spring), `diaphragm` (upward, downward)
// and `piston_arm_model` (as-printed, virtual-work) choose the base; `diaphragm_fit =
// "fit/summary.json"` (relative to the file; or an array of such paths) then loads the
// diaphragm fields a `clutchopt fit` result determines (see studies/fit_section.hpp).
// Any bad input throws InputError naming the file, line, field and allowed range.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "model/actuator_params.hpp"

namespace clutchopt {

struct ResolvedParameters {
  ActuatorParams<double> params;
  std::string parameter_set = "paper";
  std::string diaphragm = "upward";
  /// Where each overridden field was set: "file:line" or "--set"; absent = default.
  std::map<std::string, std::string> origin;
};

/// Collects overrides in order, then resolves them (base set first, fields after).
class ParameterBuilder {
 public:
  /// Adds every key of a parameter table read from `file` (a parameter file, or the
  /// [parameters] table of a study file).
  void AddTable(const toml::table& table, const std::string& file);
  /// Adds a parameter file by path.
  void AddFile(const std::string& path);
  /// Adds one "name=value" assignment from the command line.
  void AddAssignment(const std::string& assignment);
  /// Builds and validates the parameters.
  ResolvedParameters Resolve() const;

 private:
  struct Entry {
    std::string key;
    std::string text;  // for choice keys
    std::optional<double> number;
    std::string where;  // "file:line" or "--set"
  };
  std::vector<Entry> entries_;
};

/// Parses a TOML file, turning a syntax error into InputError with file and line.
toml::table ParseTomlFile(const std::string& path);

/// Looks a parameter field up by full name; nullptr when unknown.
double* FindField(ActuatorParams<double>& params, const std::string& name, FieldInfo* info = nullptr);

/// "unknown parameter 'x'" plus the closest known name, for messages.
std::string UnknownParameterMessage(const std::string& name);

}  // namespace clutchopt
