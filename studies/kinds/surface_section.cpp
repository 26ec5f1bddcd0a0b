#include "studies/kinds/surface_section.hpp"

#include "studies/io/surface_output.hpp"

#include <cmath>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <vector>

#include "model/quasi_static.hpp"
#include "studies/io/decimal_number.hpp"
#include "studies/io/json.hpp"
#include "studies/io/setting_fields.hpp"
#include "studies/io/stop_request.hpp"
#include "studies/io/text.hpp"

namespace clutchopt {
namespace {

// The keys of a [[surface]] section and its axes (studies/io/setting_fields.hpp), also the
// range of the POINTS of `clutchopt surface --x/--y`; the defaults are SurfaceSpec's and
// SurfaceAxis' member initialisers. An axis' from and to are in the unit of its variable
// (a model parameter's inside its range, checked in ReadAxis); CheckSurfaceSpec checks the
// names, to > from, a log axis' from > 0 and the cell count.
constexpr auto kSurfaceFields = [](SurfaceSpec& spec, auto&& visit) {
  visit(spec.name, SettingInfo{.key = "name", .presence = Presence::required, .description = "output sub-folder, a plain folder name"});
  visit(spec.title, SettingInfo{.key = "title", .description = "plot title"});
  visit(spec.output, SettingInfo{.key = "output", .description = "any quasi-static output (`clutchopt quasi-static`)"});
  ReadBySection by_section;
  visit(by_section, BySectionSetting("x", "table", "the x axis (`x.` below)", Presence::required));
  visit(by_section, BySectionSetting("y", "table", "the y axis, as x", Presence::required));
  visit(by_section, BySectionSetting("at", "table with one operating variable",
                                     "the operating point when no axis is one; default `{ motor_angle_rad = 36.0 }`"));
  visit(by_section, BySectionSetting("color_range", "array of two numbers, the output's unit",
                                     "colour-scale limits `[min, max]` of the plot, max > min; default automatic"));
};
constexpr auto kSurfaceAxisFields = [](SurfaceAxis& axis, auto&& visit) {
  visit(axis.variable, SettingInfo{.key = "variable",
                                   .presence = Presence::required,
                                   .description = "an operating variable (`lever_angle_rad`, `piston_travel_mm`, ...), a model "
                                                  "parameter by full name (a length also as NAME_mm, in mm) or a lever ratio"});
  visit(axis.from, SettingInfo{.key = "from",
                               .unit = "the variable's unit (mm for a _mm name)",
                               .presence = Presence::required,
                               .description = "first value; a parameter's inside its range"});
  visit(axis.to, SettingInfo{.key = "to", .unit = "the variable's unit", .presence = Presence::required, .description = "last value, > from"});
  visit(axis.points, SettingInfo{.key = "points", .lower = kMinAxisPoints, .upper = kMaxAxisPoints, .description = "grid values"});
  visit(axis.log, SettingInfo{.key = "log", .description = "logarithmic spacing (from > 0)"});
};

// An axis' variable as written, in SI: its SI name, the factor from a written value to SI,
// and, for a model parameter, its range (its field list's, in the written unit: mm for a
// length's NAME_mm, as --set and a [[doe]] factor take it). The [[surface]] key and
// `clutchopt surface --x/--y` are checked against it. A lever ratio, or a name none of these
// know (CheckSurfaceSpec names it), is kept as it is.
struct AxisVariable {
  std::string si_name;
  double to_si = 1.0;
  std::optional<ParameterRange> range;
};
AxisVariable ResolveAxisVariable(const std::string& written) {
  if (const OperatingKey* key = FindOperatingKey(written)) return {key->si_name, key->to_si, std::nullopt};
  ActuatorParams<double> probe;
  FieldInfo info{};
  if (FindField(probe, written, &info)) return {written, 1.0, ParameterRange::Of(info)};
  const std::string base = written.size() > 3 && written.ends_with("_mm") ? written.substr(0, written.size() - 3) : "";
  if (!base.empty() && FindField(probe, base, &info) && std::string(info.unit) == "m")
    return {base, 1e-3, ParameterRange{info.lower, info.upper, "mm", 1e-3}};
  return {written, 1.0, std::nullopt};
}

SurfaceAxis ReadAxis(const TomlContext& parent, const std::string& key, WrittenName& written) {
  const toml::table* table = parent.Table(key);
  if (!table) throw InputError(parent.Where(nullptr) + parent.Field(key) + ": missing; expected a table "
                               "{ variable = \"...\", from = ..., to = ..., points = ... }");
  const TomlContext axis{*table, parent.file, parent.Field(key)};
  SurfaceAxis result;
  ReadSettings(axis, result, kSurfaceAxisFields);
  const AxisVariable variable = ResolveAxisVariable(result.variable);
  written = variable.si_name == result.variable ? WrittenName{} : WrittenName{result.variable, variable.to_si};
  result.variable = variable.si_name;
  if (variable.range) {
    result.from = CheckParameterValue(axis, "from", result.from, *variable.range);
    result.to = CheckParameterValue(axis, "to", result.to, *variable.range);
  } else {
    result.from *= variable.to_si, result.to *= variable.to_si;
  }
  return result;
}

}  // namespace

SurfaceSpec ReadSurfaceSpec(const TomlContext& context) {
  SurfaceSpec spec;
  ReadSettings(context, spec, kSurfaceFields);
  spec.x = ReadAxis(context, "x", spec.x_written);
  spec.y = ReadAxis(context, "y", spec.y_written);
  if (const toml::table* at = context.Table("at")) {
    if (at->size() != 1)
      throw InputError(context.Where(at) + context.Field("at") + ": expected exactly one operating variable, e.g. { motor_angle_rad = 36 }");
    const TomlContext at_context{*at, context.file, context.Field("at")};
    const std::string variable(at->begin()->first.str());
    SetSurfaceAt(spec, variable, at_context.RequireNumber(variable));
  }
  if (const toml::node* range = context.table.get("color_range")) {
    const toml::array* array = range->as_array();
    const auto low = array && array->size() == 2 ? array->get(0)->value<double>() : std::nullopt;
    const auto high = array && array->size() == 2 ? array->get(1)->value<double>() : std::nullopt;
    if (!low || !high || !(*high > *low))
      throw InputError(context.Where(range) + context.Field("color_range") + ": expected [min, max] with max > min");
    spec.color_min = *low;
    spec.color_max = *high;
  }
  try {
    CheckSurfaceSpec(spec);
  } catch (const std::invalid_argument& error) {
    throw InputError(context.Where(nullptr) + context.path + "." + error.what());
  }
  return spec;
}

SurfaceAxis ParseAxisArgument(const std::string& option, const std::string& text, WrittenName* written) {
  const auto equals = text.find('=');
  const std::string usage = option + " " + text + ": expected NAME=FROM:TO:POINTS[:log] with plain decimal numbers and no spaces, e.g. lever_angle_rad=0:0.5:51";
  if (equals == std::string::npos) throw InputError(usage);
  SurfaceAxis axis;
  axis.variable = Trim(text.substr(0, equals));
  std::vector<std::string> parts;
  std::stringstream rest(text.substr(equals + 1));
  // The numbers as written: a blank around one is refused by ParseDecimalNumber.
  for (std::string part; std::getline(rest, part, ':');) parts.push_back(part);
  if (parts.size() < 3 || parts.size() > 4) throw InputError(usage);
  const auto from = ParseDecimalNumber(parts[0]);
  const auto to = ParseDecimalNumber(parts[1]);
  if (!from || !to) throw InputError(usage);
  // A count is a whole number in decimal digits: "3.0" or "3e0" read as 3 before.
  const std::string allowed_points = "allowed a whole number in [" + std::to_string(kMinAxisPoints) + ", " +
                                     std::to_string(kMaxAxisPoints) + "], in decimal digits";
  if (parts[2].empty() || parts[2].find_first_not_of("0123456789") != std::string::npos)
    throw InputError(option + " " + text + ": POINTS '" + parts[2] + "' is not a whole number in decimal digits; " + allowed_points);
  const double points = std::strtod(parts[2].c_str(), nullptr);  // digits only: exact below 2^53, huge ones refused next
  // Range-checked (the [[surface]] key's range) before narrowing to int.
  CheckOptionSetting<SurfaceAxis>(kSurfaceAxisFields, "points", points, option + " " + text + ": POINTS");
  if (parts.size() == 4 && parts[3] != "log") throw InputError(usage);
  const AxisVariable variable = ResolveAxisVariable(axis.variable);
  if (written) *written = variable.si_name == axis.variable ? WrittenName{} : WrittenName{axis.variable, variable.to_si};
  axis.variable = variable.si_name;
  axis.from = *from * variable.to_si;
  axis.to = *to * variable.to_si;
  if (variable.range) {
    axis.from = CheckParameterOption(option + " " + text + ": FROM " + FormatNumber(*from), *from, *variable.range);
    axis.to = CheckParameterOption(option + " " + text + ": TO " + FormatNumber(*to), *to, *variable.range);
  }
  axis.points = static_cast<int>(points);
  axis.log = parts.size() == 4;
  return axis;
}

void SetSurfaceAt(SurfaceSpec& spec, const std::string& variable, double value) {
  const OperatingKey* key = FindOperatingKey(variable);
  if (value == 0.0) value = 0.0;  // -0 as 0
  spec.at_variable = key ? key->si_name : variable;
  spec.at_value = key ? value * key->to_si : value;
  if (spec.at_variable != variable) spec.at_written = {variable, key->to_si};
}

namespace {

// What refuses the grid as input (FindSurfaceInputProblem: a point beyond reach, a cell's
// invalid parameters or, for an output of the diaphragm's laws, a piston travel outside its
// valid travel) refused at FILE:LINE of the axis' from/to key or the `at` key that asks for
// it, before the study runs: a surface after a [[doe]] ran the doe's cases first (review of
// 27069c5).
void CheckSurfaceInputs(const TomlContext& section, const ResolvedParameters& params, const SurfaceSpec& spec) {
  const auto problem = FindSurfaceInputProblem(params.params, spec);
  if (!problem) return;
  const toml::node* node = section.table.get(problem->axis);
  const toml::table* table = node ? node->as_table() : nullptr;
  if (table && problem->axis != "at")
    if (const toml::node* key = table->get(problem->key))
      throw InputError(section.Where(key) + section.Field(problem->axis) + "." + problem->key + ": " + problem->message);
  if (table && problem->axis == "at" && table->size() == 1) node = &table->begin()->second;  // the key's own line
  throw InputError(section.Where(node) + section.Field(problem->axis) + ": " + problem->message);
}

void CheckSurfaceSection(const TomlContext& section, const ResolvedParameters& params) {
  CheckSurfaceInputs(section, params, ReadSurfaceSpec(section));
}

std::vector<KeyRow> SurfaceKeyRows() {
  std::vector<KeyRow> rows = KeyRows<SurfaceSpec>(kSurfaceFields);
  const std::vector<KeyRow> axis = KeyRows<SurfaceAxis>(kSurfaceAxisFields, "x.");
  rows.insert(rows.end(), axis.begin(), axis.end());
  return rows;
}

Json RunSurfaceSection(const TomlContext& section, const ResolvedParameters& params,
                                 const OutputDirectory& out, const std::string& folder) {
  const SurfaceSpec spec = ReadSurfaceSpec(section);  // its inputs were checked with the study (CheckSurfaceSection)
  SurfaceResult surface;
  try {
    surface = ComputeSurface(params.params, spec, [&](std::size_t rows_done) {
      if (StopSignal() != 0)
        ThrowIfStopRequested("in surface '" + spec.name + "' after " + std::to_string(rows_done) + " of " +
                             std::to_string(spec.x.points) + " rows");
    });
  } catch (const std::invalid_argument& error) {
    throw InputError(section.Where(nullptr) + section.path + ": " + error.what());
  }
  return WriteSurface(surface, params, out, folder + "/");
}

}  // namespace

SectionWork EstimateSurfaceWork(const SurfaceSpec& spec) {
  const double x = spec.x.points, y = spec.y.points;
  return {x * y, FormatWorkCount(x) + " x " + FormatWorkCount(y) + " quasi-static points"};
}

StudySectionKind SurfaceSectionKind() {
  return SingleRunKind{.check = CheckSurfaceSection,
                       .run = RunSurfaceSection,
                       .keys = SurfaceKeyRows,
                       .estimate = EstimateOfSpec<ReadSurfaceSpec, EstimateSurfaceWork>};
}

}  // namespace clutchopt
