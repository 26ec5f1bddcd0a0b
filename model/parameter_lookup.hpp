// Looking a parameter of ActuatorParams up by its full name ("spring.preload", the names of
// VisitFields): the field itself, a message for a misspelt name, and its CSV column.
// Pure functions of the field list; no files.
#pragma once

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include "model/actuator_params.hpp"
#include "model/field_info.hpp"

namespace clutchopt {

/// Looks a parameter field up by full name; nullptr when unknown. `info` receives its metadata.
inline double* FindField(ActuatorParams<double>& params, const std::string& name, FieldInfo* info = nullptr) {
  double* found = nullptr;
  VisitFields(params, [&](const char* group, double& x, const FieldInfo& field) {
    if (!found && name == std::string(group) + "." + field.name) {
      found = &x;
      if (info) *info = field;
    }
  });
  return found;
}

namespace parameter_lookup_detail {

/// Levenshtein distance (insertions, deletions, substitutions of one byte each).
inline std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace parameter_lookup_detail

/// "unknown parameter 'x'" plus the closest known name (a full name or its "_mm" spelling,
/// within 4 edits), for messages.
inline std::string UnknownParameterMessage(const std::string& name) {
  std::string best;
  std::size_t best_distance = 1000;
  for (const auto& candidate : ParameterNames()) {
    for (const std::string& spelled : {candidate, candidate + "_mm"}) {
      const std::size_t d = parameter_lookup_detail::EditDistance(name, spelled);
      if (d < best_distance) best_distance = d, best = spelled;
    }
  }
  std::string message = "unknown parameter '" + name + "'";
  if (best_distance <= 4) message += "; did you mean '" + best + "'?";
  message += " (`clutchopt params` lists them all)";
  return message;
}

/// CSV column with unit of a parameter ("spring.preload" → "spring.preload_N",
/// ColumnSafeUnit); a name that is no parameter is returned as it is.
inline std::string ParameterColumnName(const std::string& name) {
  ActuatorParams<double> p;
  FieldInfo info{};
  if (FindField(p, name, &info)) return name + "_" + ColumnSafeUnit(info.unit);
  return name;
}

}  // namespace clutchopt
