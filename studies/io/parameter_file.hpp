// Resolving the actuator parameters a user asks for: a named parameter set and diaphragm,
// then overrides from a TOML parameter file, then `--set name=value` assignments.
//
// Keys are the full field names of model/actuator_params.hpp ("spring.stiffness", or a
// [spring] table with `stiffness = ...`), in SI units. A field whose unit is m also takes
// a "_mm" key in millimetres ("lever.slider_arm_mm = 180"). Top-level keys
// `parameter_set` (paper, paper-printed-ks, no-spring), `diaphragm` (upward, downward)
// and `piston_arm_model` (as-printed, virtual-work) choose the base; `diaphragm_fit =
// "fit/summary.json"` (relative to the file; or an array of such paths) then loads the
// diaphragm fields a `clutchopt fit` result determines (see studies/kinds/fit_section.hpp).
// Any bad input throws InputError naming the file, line, field and allowed range.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "model/actuator_params.hpp"
#include "model/parameter_lookup.hpp"  // FindField, UnknownParameterMessage (pure lookups below studies/)

namespace clutchopt {

struct TomlContext;  // studies/io/toml_fields.hpp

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
  /// Adds every key of a parameter table (a parameter file, or the [parameters] table of a
  /// study file): `table.table` read from `table.file`. Messages name the file, the line and
  /// the field by its full name (`table.path` only tells a study's [parameters], "parameters",
  /// from a parameter file, "", in the refusal of a study's top-level key such as
  /// parameters_file written among the parameters).
  void AddTable(const TomlContext& table);
  /// Adds a parameter file by path.
  void AddFile(const std::string& path);
  /// Adds one "name=value" assignment from the command line.
  void AddAssignment(const std::string& assignment);
  /// Builds and validates the parameters. A field set twice in one source (one file or
  /// table, or the command line), e.g. as lever.piston_arm and lever.piston_arm_mm, is an
  /// error naming both places; a later source overrides an earlier one.
  ResolvedParameters Resolve() const;

 private:
  struct Entry {
    std::string key;
    std::string text;  // for choice keys
    std::optional<double> number;
    std::string where;  // "file:line" or "--set"
    int source = 0;     // one number per file or table added; all --set assignments share kCommandLine
  };
  static constexpr int kCommandLine = -1;
  std::vector<Entry> entries_;
  int sources_ = 0;
};

/// Largest parameter or study file accepted [bytes] (the shipped ones are below 6 kB).
inline constexpr std::uintmax_t kMaxTomlFileBytes = 1 << 20;
/// Deepest nesting of tables, dotted keys, arrays and inline tables accepted in a TOML
/// file (ParseTomlFile, studies/io/toml_file.hpp), as CheckTomlNesting counts it (the shipped
/// files measure at most 4).
inline constexpr long kMaxTomlNesting = 64;

/// Throws InputError "FILE: ..." when a user's input file does not exist, is not a regular
/// file (a folder, /dev/zero, a pipe: reading one would never end or never start) or has
/// more than `max_bytes` bytes. Reads nothing.
void CheckInputFile(const std::string& path, std::uintmax_t max_bytes);
/// The kind and size refusals of CheckInputFile alone (no name check, not recorded as an
/// input): for a file clutchopt reads from a folder it also writes (`clutchopt page`).
void CheckFileKindAndSize(const std::string& path, std::uintmax_t max_bytes);

/// The whole content of a user's input file, after CheckInputFile.
std::string ReadInputFile(const std::string& path, std::uintmax_t max_bytes);

}  // namespace clutchopt
