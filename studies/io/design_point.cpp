#include "studies/io/design_point.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>

#include "studies/io/input_files.hpp"
#include "uq/parameter_target.hpp"
#include "studies/io/setting_fields.hpp"
#include "studies/io/summary_file.hpp"
#include "studies/io/text.hpp"
#include "studies/io/toml_fields.hpp"

namespace clutchopt {
namespace {

// Sets a parameter by full SI name; false when unknown.
bool SetParameter(ActuatorParams<double>& p, const std::string& name, double value) {
  double* field = FindField(p, name);
  if (!field) return false;
  *field = value;
  return true;
}

// The optimize section of an optimisation summary (a study's or a single optimize run's).
const Json& FindOptimizeSection(const Json& summary, const std::string& section, const std::string& prefix) {
  if (JsonString(summary, "kind") == "optimize") return summary;
  if (JsonString(summary, "kind") != "study" || !summary.contains("sections") || !summary["sections"].is_array())
    throw InputError(prefix + "not an optimisation summary (expected \"kind\": \"study\" with sections, or \"optimize\")");
  std::vector<const Json*> candidates;
  std::string names;
  for (const auto& s : summary["sections"]) {
    if (!s.is_object() || JsonString(s, "kind") != "optimize") continue;
    names += (names.empty() ? "" : ", ") + JsonString(s, "name", "?");
    if (section.empty() || JsonString(s, "name") == section || JsonString(s, "folder") == section) candidates.push_back(&s);
  }
  if (candidates.empty())
    throw InputError(prefix + (section.empty() ? "no optimize section" : "no optimize section '" + section + "'") +
                     "; optimize sections: " + (names.empty() ? "(none)" : names));
  if (candidates.size() > 1) throw InputError(prefix + "several optimize sections (" + names + "); name one with section = \"...\"");
  return *candidates.front();
}

}  // namespace

DesignPoint ReadDesignPoint(const TomlContext& c, const ResolvedParameters& resolved) {
  DesignPoint design;
  design.params = resolved.params;
  design.source = "study parameters";
  if (const toml::table* from = c.Table("design_from")) {
    const TomlContext f{*from, c.file, c.Field("design_from")};
    f.CheckKeys({"summary", "section"});
    const std::string given = f.RequireString("summary");
    RefuseEmptyPath(given, f.Where(from->get("summary")) + f.Field("summary"));
    const std::string path = (std::filesystem::path(c.file).parent_path() / given).lexically_normal().string();
    RecordInputFile(path, f.Where(from->get("summary")) + f.Field("summary"));  // the output may not hold it
    const std::string prefix = f.Where(from->get("summary")) + f.Field("summary") + ": " + PathInMessage(path) + ": ";
    const Json summary = ReadSummaryFile(path, prefix, "the summary.json of an optimisation");
    const std::string section = f.String("section").value_or("");
    const Json& optimize = FindOptimizeSection(summary, section, prefix);
    if (!JsonBool(optimize, "feasible") || !optimize.contains("objective") || !optimize["objective"].is_number())
      throw InputError(prefix + "the optimisation found no feasible optimum (feasible = false); nothing to evaluate");
    const double objective = optimize["objective"].get<double>();
    const Json* best = nullptr;
    const Json results = JsonArray(optimize, "results");  // a copy: `best` points into it
    for (const auto& r : results)
      if (r.is_object() && JsonBool(r, "feasible") && r.contains("objective") && r["objective"].is_number() &&
          (!best || std::abs(r["objective"].get<double>() - objective) < std::abs((*best)["objective"].get<double>() - objective)))
        best = &r;
    if (!best || !best->contains("variables") || !(*best)["variables"].is_array())
      throw InputError(prefix + "no feasible result with variables in results[]");
    for (const auto& v : (*best)["variables"]) {
      if (!v.is_object() || JsonBool(v, "auxiliary")) continue;
      const std::string name = JsonString(v, "name");
      if (!v.contains("value") || !v["value"].is_number() || !std::isfinite(v["value"].get<double>()))
        throw InputError(prefix + "variable '" + name + "' has no finite value");
      if (!SetParameter(design.params, name, v["value"].get<double>()))
        throw InputError(prefix + "variable '" + name + "' is not a model parameter");
      design.values.push_back({name, v["value"].get<double>()});
    }
    design.source = path + " (section " + JsonString(optimize, "name", "?") + ", " + JsonString(*best, "algorithm", "?") + ")";
    // How far the optimisation's other parameters are from the study's.
    static const Json no_fields = Json::object();
    const bool has_fields = summary.is_object() && summary.contains("parameters") && summary["parameters"].is_object() &&
                            summary["parameters"].contains("fields") && summary["parameters"]["fields"].is_object();
    const Json& fields = has_fields ? summary["parameters"]["fields"] : no_fields;
    for (const auto& [name, entry] : fields.items()) {
      bool is_variable = false;
      for (const auto& [variable, value] : design.values) is_variable = is_variable || variable == name;
      ActuatorParams<double> copy = design.params;
      const double* ours = FindField(copy, name);
      if (is_variable || !ours || !entry.is_object() || !entry.contains("value") || !entry["value"].is_number()) continue;
      const double theirs = entry["value"].get<double>();
      const double difference = std::abs(*ours - theirs) / std::max(std::abs(theirs), 1e-300);
      if (*ours != theirs && difference > design.largest_parameter_difference) {
        design.largest_parameter_difference = difference;
        design.largest_difference_parameter = name;
      }
    }
  }
  if (const toml::table* values = c.Table("design")) {
    const TomlContext d{*values, c.file, c.Field("design")};
    for (const auto& [key, node] : *values) {
      const std::string name(key.str());
      ParameterTarget target;
      std::string why;
      if (!ResolveParameterTarget(name, target, &why) || target.IsPistonForceScale())
        throw InputError(d.Where(&node) + d.Field(name) + ": " + (why.empty() ? "not a model parameter" : why));
      const double value = CheckParameterValue(d, name, d.RequireNumber(name),
                                               ParameterRange{target.lower, target.upper, target.shown_unit, target.shown_scale});
      SetParameter(design.params, target.parameter, value);
      design.values.push_back({target.parameter, value});
    }
    design.source += " with the section's design values";
  }
  try {
    Validate(design.params);
  } catch (const std::invalid_argument& error) {
    const toml::node* node = c.table.get("design") ? c.table.get("design") : c.table.get("design_from");
    throw InputError(c.Where(node) + c.Field(c.table.get("design") ? "design" : "design_from") + ": the design is invalid: " + error.what());
  }
  return design;
}

Json DesignPointJson(const DesignPoint& design) {
  Json values = Json::object();
  for (const auto& [name, value] : design.values) values[name] = value;
  Json j = {{"source", design.source}, {"values", values}};
  if (!design.largest_difference_parameter.empty())
    j["largest_relative_difference_from_the_optimisation_parameters"] = {{"parameter", design.largest_difference_parameter},
                                                                         {"relative_difference", design.largest_parameter_difference}};
  return j;
}

}  // namespace clutchopt
