#include "studies/kinds/sensitivity_section.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "studies/engine/case_records.hpp"
#include "uq/doe_sampling.hpp"
#include "studies/io/gnuplot_script.hpp"
#include "studies/io/json.hpp"
#include "studies/io/parameter_json.hpp"
#include "analysis/local_sensitivity.hpp"
#include "studies/io/section_fields.hpp"
#include "studies/io/setting_fields.hpp"
#include "uq/sobol_indices.hpp"
#include "studies/io/text.hpp"
#include "studies/io/version.hpp"

namespace clutchopt {
namespace {

using namespace section_fields;

constexpr const char* kSensitivityMethodNames[] = {"local", "sobol", "morris"};  // SensitivityMethod's order

// A factor's value at the design (a controller setting: the default controller's).
double FactorNominal(const ParameterTarget& target, const ActuatorParams<double>& design) {
  return target.IsController() ? ControllerTargetValue(target, ControllerParams<double>{}) : TargetValue(target, design);
}

std::vector<std::string> LocalColumns(const SensitivitySpec& spec) {
  std::vector<std::string> columns;
  for (const auto& o : spec.outputs) {
    columns.push_back(o.name + ".value");
    columns.push_back(o.name + ".derivative");
    columns.push_back(o.name + ".elasticity_1");
  }
  return columns;
}

Json SpecJson(const SensitivitySpec& spec) {
  Json factors = Json::array();
  for (const auto& f : spec.factors) {
    Json j = {{"parameter", f.target.parameter}, {"column", f.target.column}, {"unit", f.target.unit}};
    if (spec.method != SensitivityMethod::local) j["from"] = f.from, j["to"] = f.to;
    factors.push_back(j);
  }
  Json j = {{"method", SensitivityMethodName(spec.method)}, {"cases", spec.CaseCount()}, {"seed", spec.seed}};
  if (spec.method == SensitivityMethod::sobol) j["samples"] = spec.samples, j["bootstrap"] = spec.bootstrap, j["confidence"] = spec.confidence;
  if (spec.method == SensitivityMethod::morris) j["trajectories"] = spec.trajectories, j["levels"] = spec.levels;
  j["design"] = DesignPointJson(spec.design);
  j["factors"] = factors;
  AddCaseOutputsJson(spec, j);
  return j;
}

class SensitivityCases : public engine::CaseSection {
 public:
  explicit SensitivityCases(const SensitivitySpec& spec) : spec_(spec), evaluator_(static_cast<const CaseOutputSpec&>(spec)) {
    if (spec_.method == SensitivityMethod::sobol)
      sobol_ = std::make_unique<doe::SobolSequence>(2 * spec_.factors.size(),
                                                    doe::SobolDigitalShift(2 * spec_.factors.size(), spec_.seed));
    Json signature = SpecJson(spec_);
    AddParametersToSignature(signature, spec_.design.params);
    signature_ = signature.dump();
  }
  std::vector<std::string> InputColumns() const override {
    if (spec_.method == SensitivityMethod::local) return {"factor_index_1", "factor_value"};
    std::vector<std::string> columns;
    for (const auto& f : spec_.factors) columns.push_back(f.target.column);
    return columns;
  }
  std::vector<std::string> OutputColumns() const override {
    if (spec_.method == SensitivityMethod::local) return LocalColumns(spec_);
    return spec_.Names();
  }
  std::int64_t CaseCount() const override { return spec_.CaseCount(); }
  std::vector<double> CaseInputs(std::int64_t id) const override {
    if (id < 0 || id >= CaseCount()) throw std::out_of_range("case id " + std::to_string(id) + " outside the design");
    const std::size_t d = spec_.factors.size();
    if (spec_.method == SensitivityMethod::local)
      return {double(id), FactorNominal(spec_.factors[static_cast<std::size_t>(id)].target, spec_.design.params)};
    std::vector<double> u;
    if (spec_.method == SensitivityMethod::sobol) {
      const sensitivity::SaltelliLayout layout{spec_.samples, d};
      const std::int64_t row = id / static_cast<std::int64_t>(d + 2);
      u = sensitivity::SaltelliPoint(layout, id, sobol_->Point(row));
    } else {
      u = Morris().Point(id);
    }
    std::vector<double> x(d);
    for (std::size_t i = 0; i < d; ++i) x[i] = spec_.factors[i].from + u[i] * (spec_.factors[i].to - spec_.factors[i].from);
    return x;
  }
  std::vector<double> Evaluate(std::int64_t, const std::vector<double>& inputs) const override {
    if (spec_.method == SensitivityMethod::local) {
      const auto index = static_cast<std::size_t>(inputs.at(0));
      const LocalSensitivity s = ComputeLocalSensitivity(evaluator_, spec_.design.params, ControllerParams<double>{}, spec_.factors.at(index).target);
      std::vector<double> outputs;
      for (std::size_t k = 0; k < spec_.outputs.size(); ++k) {
        outputs.push_back(s.values[k]);
        outputs.push_back(s.derivatives[k]);
        if (!std::isfinite(s.elasticities[k]))
          throw std::domain_error(spec_.outputs[k].name + " is 0 at the design: its elasticity d ln y / d ln p is undefined");
        outputs.push_back(s.elasticities[k]);
      }
      return outputs;
    }
    ActuatorParams<double> p = spec_.design.params;
    ControllerParams<double> controller;
    for (std::size_t i = 0; i < spec_.factors.size(); ++i) {
      if (spec_.factors[i].target.IsController()) SetControllerTarget(spec_.factors[i].target, inputs.at(i), controller);
      else SetTarget(spec_.factors[i].target, inputs.at(i), p);
    }
    return evaluator_.Evaluate(p, controller);
  }
  std::string Signature() const override { return signature_; }
  sensitivity::MorrisDesign Morris() const { return {spec_.trajectories, spec_.factors.size(), spec_.levels, spec_.seed}; }

 private:
  SensitivitySpec spec_;
  CaseOutputEvaluator evaluator_;
  std::unique_ptr<doe::SobolSequence> sobol_;  ///< the Saltelli rows' Sobol points (method sobol)
  std::string signature_;
};

// The value of output k of each case in id order (NaN for a failed case).
std::vector<double> OutputValues(const std::vector<const engine::CaseRecord*>& ordered, std::size_t k, std::int64_t cases) {
  std::vector<double> values(static_cast<std::size_t>(cases), std::nan(""));
  for (const auto* r : ordered)
    if (r->done && k < r->outputs.size() && r->id >= 0 && r->id < cases) values[static_cast<std::size_t>(r->id)] = r->outputs[k];
  return values;
}


std::string FactorTics(const SensitivitySpec& spec) {
  std::string tics = "set xtics (";
  for (std::size_t i = 0; i < spec.factors.size(); ++i)
    tics += (i ? ", " : "") + GnuplotQuote(spec.factors[i].target.parameter) + " " + std::to_string(i);
  return tics + ") rotate by 30 right\n";
}

}  // namespace

const char* SensitivityMethodName(SensitivityMethod method) { return kSensitivityMethodNames[static_cast<int>(method)]; }

std::int64_t SensitivitySpec::CaseCount() const {
  const auto d = static_cast<std::int64_t>(factors.size());
  switch (method) {
    case SensitivityMethod::local: return d;
    case SensitivityMethod::sobol: return samples * (d + 2);
    case SensitivityMethod::morris: return trajectories * (d + 1);
  }
  return 0;
}

namespace {

// The keys of a [[sensitivity]] section (studies/io/setting_fields.hpp): those of every
// method, and those only one method takes (refused with the others; its first setting is
// required). Defaults: SensitivitySpec's member initialisers. Rules between keys (a
// method's settings, an even levels, the case count, the Sobol dimension) stay after the
// reading; the design's and the outputs' keys are read by their shared readers.
constexpr auto kSobolFields = [](SensitivitySpec& spec, auto&& visit) {
  visit(spec.samples, SettingInfo{.key = "samples",
                                  .lower = 2,
                                  .upper = 100000,
                                  .presence = Presence::by_rule,
                                  .description = "N, the rows of Saltelli's scheme, N (d + 2) cases; sobol only, required there"});
  visit(spec.bootstrap, SettingInfo{.key = "bootstrap",
                                    .lower = 0,
                                    .upper = 10000,
                                    .description = "resamples of the confidence intervals (0: none); sobol only"});
};
constexpr auto kMorrisFields = [](SensitivitySpec& spec, auto&& visit) {
  visit(spec.trajectories, SettingInfo{.key = "trajectories",
                                       .lower = 2,
                                       .upper = 100000,
                                       .presence = Presence::by_rule,
                                       .description = "r, the trajectories, r (d + 1) cases; morris only, required there"});
  visit(spec.levels, SettingInfo{.key = "levels", .lower = 2, .upper = 100, .description = "p, the grid levels, even; morris only"});
};
constexpr auto kSensitivityFields = [](SensitivitySpec& spec, auto&& visit) {
  visit(spec.name, SettingInfo{.key = "name", .presence = Presence::required, .description = "output sub-folder, a plain folder name"});
  visit(spec.title, SettingInfo{.key = "title", .description = "plot title"});
  visit(spec.method, SettingInfo{.key = "method",
                                 .presence = Presence::required,
                                 .values = kSensitivityMethodNames,
                                 .description = "[methods](sensitivity.md#methods)"});
  VisitDesignPointKeys(visit);
  ReadBySection by_section;
  visit(by_section, BySectionSetting("factors", "array of tables", "1 to 64 factors (`factors[]` below)",
                                     Presence::required));
  VisitCaseOutputKeys(spec, visit);
  kMorrisFields(spec, visit);
  kSobolFields(spec, visit);
  visit(spec.confidence, SettingInfo{.key = "confidence", .lower = 0.5, .upper = 0.9999, .description = "of the bootstrap intervals"});
  visit(spec.seed, SettingInfo{.key = "seed",
                               .lower = 0,
                               .upper = 9223372036854775807.0,  // [0, 2^63 - 1]
                               .description = "the Sobol digital shift, the bootstrap, the Morris trajectories"});
};

// A factor's spread about the design (sobol, morris; one of these, or from and to): the
// half-width in the unit the factor is given in (`unit`: "mm" for a "_mm" name), or a
// percentage of |nominal|. from and to have the range of the factor's parameter
// (setting_fields' ParameterRange), as have nominal -/+ the spread.
struct FactorSpread {
  double plus_minus = 0.0;
  double plus_minus_percent = 0.0;
};
auto FactorSpreadFields(const char* unit) {
  return [unit](FactorSpread& spread, auto&& visit) {
    visit(spread.plus_minus, SettingInfo{.key = "plus_minus",
                                         .unit = unit,
                                         .lower = 0.0,
                                         .upper = 1e12,
                                         .open_lower = true,
                                         .presence = Presence::by_rule,
                                         .description = "sobol, morris: the range is the design value ± this"});
    visit(spread.plus_minus_percent, SettingInfo{.key = "plus_minus_percent",
                                                 .unit = "%",
                                                 .lower = 0.0,
                                                 .upper = 100.0,
                                                 .open_lower = true,
                                                 .presence = Presence::by_rule,
                                                 .description = "sobol, morris: the range is the design value ± this % of it"});
  };
}
// A factor: its parameter, then its range (sobol and morris: from and to, in the parameter's
// range, or one spread; local: none), read once the parameter and its unit are known.
struct SensitivityFactorSettings {
  std::string parameter;
  FactorSpread spread;
};
auto SensitivityFactorFields(const char* spread_unit) {
  return [spread_unit](SensitivityFactorSettings& s, auto&& visit) {
    visit(s.parameter, SettingInfo{.key = "parameter",
                                   .presence = Presence::required,
                                   .description = "any name of `clutchopt params` (lengths also `NAME_mm`), "
                                                  "`diaphragm.piston_force_scale` (a factor on the whole law (15), nominal 1), "
                                                  "or a controller setting of the scenarios (`controller.position_gain`, ...: "
                                                  "nominal the default controller's)"});
    ReadBySection by_section;
    visit(by_section, ParameterBoundSetting("from",
                                            "sobol, morris: the range's lower end, inside the parameter's range",
                                            Presence::by_rule));
    visit(by_section, ParameterBoundSetting("to",
                                            "sobol, morris: the range's upper end, > from, inside the parameter's range",
                                            Presence::by_rule));
    FactorSpreadFields(spread_unit)(s.spread, visit);
  };
}

std::vector<KeyRow> SensitivityKeyRows() {
  std::vector<KeyRow> rows = KeyRows<SensitivitySpec>(kSensitivityFields);
  const std::vector<KeyRow> factors =
      KeyRows<SensitivityFactorSettings>(SensitivityFactorFields("the parameter's unit (mm for `_mm`)"), "factors[].");
  rows.insert(rows.end(), factors.begin(), factors.end());
  return rows;
}

// Refuses the settings of `fields` unless the method is `owner`; when it is, refuses a
// missing first setting ("missing; `meaning`, allowed RANGE").
template <class FieldList>
void CheckMethodSettings(const TomlContext& c, const SensitivitySpec& spec, SensitivityMethod owner, FieldList&& fields,
                         const char* meaning) {
  SensitivitySpec unused;
  bool first = true;
  fields(unused, [&](auto&, const SettingInfo& info) {
    const toml::node* node = c.table.get(info.key);
    if (node && spec.method != owner)
      throw InputError(c.Where(node) + c.Field(info.key) + ": only method = \"" + SensitivityMethodName(owner) + "\" takes " + info.key);
    if (first && !node && spec.method == owner)
      throw InputError(c.Where(nullptr) + c.Field(info.key) + ": missing; " + SensitivityMethodName(owner) + " needs " + meaning +
                       ", allowed " + setting_fields::AllowedRange(info, true));
    first = false;
  });
}

}  // namespace

SensitivitySpec ReadSensitivitySpec(const TomlContext& c, const ResolvedParameters& params) {
  SensitivitySpec spec;
  ReadSettings(c, spec, kSensitivityFields);
  spec.where = c.Where(nullptr) + c.path;
  CheckMethodSettings(c, spec, SensitivityMethod::sobol, kSobolFields, "N, the rows of Saltelli's scheme");
  CheckMethodSettings(c, spec, SensitivityMethod::morris, kMorrisFields, "r, the trajectories");
  spec.design = ReadDesignPoint(c, params);

  const toml::array* factors = ArrayOf(c, "factors");
  if (!factors || factors->empty() || factors->size() > 64)
    throw InputError(c.Where(factors) + c.Field("factors") + ": expected 1 to 64 factors [{ parameter = \"group.field\", ... }]");
  for (std::size_t k = 0; k < factors->size(); ++k) {
    const TomlContext f = ElementTable(c, "factors", *factors, k);
    // The unit of plus_minus is the factor's (checked once the parameter is known).
    SensitivityFactorSettings settings;
    f.CheckKeys(SettingKeys<SensitivityFactorSettings>(SensitivityFactorFields("")));
    setting_fields::Read(f, settings.parameter, FieldInfoOf<SensitivityFactorSettings>(SensitivityFactorFields(""), "parameter"));
    SensitivityFactor factor;
    const std::string name = settings.parameter;
    std::string why;
    if (!ResolveParameterTarget(name, factor.target, &why, true)) throw InputError(f.Where(f.table.get("parameter")) + f.Field("parameter") + ": " + why);
    const ParameterRange parameter_range{factor.target.lower, factor.target.upper, factor.target.shown_unit, factor.target.shown_scale};
    const std::string spread_unit = parameter_range.ShownUnit();
    const auto spread_fields = FactorSpreadFields(spread_unit.c_str());
    FactorSpread spread;
    for (const auto& other : spec.factors)
      if (other.target.parameter == factor.target.parameter)
        throw InputError(f.Where(f.table.get("parameter")) + f.Field("parameter") + ": '" + factor.target.parameter + "' is a factor twice");
    const double nominal = FactorNominal(factor.target, spec.design.params);
    const bool range = f.table.get("from") || f.table.get("to"), percent = f.table.get("plus_minus_percent") != nullptr,
               plus_minus = f.table.get("plus_minus") != nullptr;
    const int ways = int(range) + int(percent) + int(plus_minus);
    if (spec.method == SensitivityMethod::local) {
      if (ways > 0)
        throw InputError(f.Where(nullptr) + f.path + ": method = \"local\" takes no range (the derivative at the design); give only parameter");
      if (nominal == 0.0)
        throw InputError(f.Where(f.table.get("parameter")) + f.Field("parameter") + ": " + factor.target.parameter +
                         " is 0 at the design; d ln y / d ln p is undefined there");
    } else if (ways != 1) {
      throw InputError(f.Where(nullptr) + f.path + ": expected one of: from and to, plus_minus, plus_minus_percent (" +
                       std::to_string(ways) + " given)");
    } else if (plus_minus) {
      ReadSettingValues(f, spread, spread_fields);
      const double half = spread.plus_minus * factor.target.shown_scale;
      factor.from = nominal - half;
      factor.to = nominal + half;
    } else if (percent) {
      ReadSettingValues(f, spread, spread_fields);
      const double fraction = spread.plus_minus_percent / 100.0;
      factor.from = nominal - fraction * std::abs(nominal);
      factor.to = nominal + fraction * std::abs(nominal);
      if (!(factor.to > factor.from))
        throw InputError(f.Where(f.table.get("plus_minus_percent")) + f.Field("plus_minus_percent") + ": " + factor.target.parameter +
                         " is 0 at the design; give from and to");
    } else {
      factor.from = CheckParameterValue(f, "from", f.RequireNumber("from"), parameter_range);
      factor.to = CheckParameterValue(f, "to", f.RequireNumber("to"), parameter_range);
      if (!(factor.to > factor.from))
        throw InputError(f.Where(f.table.get("to")) + f.Field("to") + ": must be greater than from");
    }
    // nominal -/+ the spread in the parameter's range (cross-field: the design's value and the spread).
    if (plus_minus || percent)
      for (const auto& [end, value] : {std::pair{"from", factor.from}, std::pair{"to", factor.to}}) {
        const double given = value / factor.target.shown_scale;
        const char* key = percent ? "plus_minus_percent" : "plus_minus";
        if (!parameter_range.Contains(given))
          throw setting_fields::OutOfRange(f.Where(f.table.get(key)), f.Field(key), std::string(end) + " = " + parameter_range.Text(given),
                                           parameter_range.Allowed());
      }
    spec.factors.push_back(factor);
  }
  if (spec.method == SensitivityMethod::sobol && 2 * spec.factors.size() > doe::SobolMaxDimension())
    throw InputError(c.Where(factors) + c.Field("factors") + ": too many factors for the Sobol sequence");
  if (spec.method == SensitivityMethod::morris && spec.levels % 2 != 0)
    throw InputError(c.Where(c.table.get("levels")) + c.Field("levels") + ": " + std::to_string(spec.levels) + " is odd; allowed an even number in [2, 100]");
  if (spec.CaseCount() > kMaxSensitivityCases)
    throw InputError(c.Where(nullptr) + c.path + ": " + std::to_string(spec.CaseCount()) + " cases; allowed at most " +
                     std::to_string(kMaxSensitivityCases));
  ReadCaseOutputs(c, spec);
  std::vector<std::string> varied;
  for (const auto& factor : spec.factors) varied.push_back(factor.target.parameter);
  CheckCaseOutputsAt(c, spec, spec.design.params, varied);
  return spec;
}

std::unique_ptr<engine::CaseSection> MakeSensitivityCases(const SensitivitySpec& spec) { return std::make_unique<SensitivityCases>(spec); }

Json WriteSensitivityProducts(const SensitivitySpec& spec, const std::vector<engine::CaseRecord>& records_by_id, const OutputDirectory& out,
                              const std::string& folder) {
  const std::string prefix = folder.empty() ? "" : folder + "/";
  const auto ordered = OrderedRecords(records_by_id);
  const SensitivityCases cases(spec);
  const std::vector<std::string> input_columns = cases.InputColumns(), output_columns = cases.OutputColumns();
  const std::string title = spec.title.empty() ? spec.name : spec.title;
  const std::size_t outputs = spec.outputs.size(), d = spec.factors.size();

  std::int64_t failed = 0;
  Json failures = Json::array();
  for (const auto* r : ordered)
    if (!RecordUsable(*r, input_columns.size(), output_columns.size())) {
      ++failed;
      if (failures.size() < 10) failures.push_back({{"case_id", r->id}, {"error", r->error}});
    }
  out.Write(prefix + "cases.csv", CasesCsv(input_columns, output_columns, ordered));

  Json summary = {{"kind", "sensitivity"}, {"name", spec.name}, {"title", spec.title}, {"clutchopt_version", kVersion}};
  summary["spec"] = SpecJson(spec);
  summary["counts"] = {{"cases", static_cast<std::int64_t>(ordered.size())}, {"failed", failed}};
  std::vector<std::string> files = {prefix + "cases.csv", prefix + "summary.json"};
  const auto [rows, columns] = PanelLayout(outputs);
  const int width = std::max(1150, 480 * columns), height = std::max(650, 360 * rows);  // room for the title
  std::ostringstream plot;
  plot << "set termoption noenhanced\nset multiplot layout " << rows << "," << columns << " rowsfirst title ";

  if (spec.method == SensitivityMethod::local) {
    // sensitivities.csv: one row per factor; tornado.csv: per output, factors by |elasticity|.
    std::ostringstream table, tornado;
    table << "factor,column,value";
    for (const auto& o : spec.outputs) table << ',' << o.name << ".derivative," << o.name << ".elasticity_1";
    table << '\n';
    tornado << "output_index,output,rank,factor,elasticity_1\n";
    Json results = Json::object();
    std::vector<std::vector<std::pair<double, std::size_t>>> by_output(outputs);
    for (std::size_t i = 0; i < d; ++i) {
      const engine::CaseRecord* r = nullptr;
      for (const auto* candidate : ordered)
        if (candidate->id == static_cast<std::int64_t>(i) && candidate->done) r = candidate;
      table << spec.factors[i].target.parameter << ',' << spec.factors[i].target.column << ','
            << FormatNumber(FactorNominal(spec.factors[i].target, spec.design.params));
      Json per_output = Json::object();
      for (std::size_t k = 0; k < outputs; ++k) {
        if (r) {
          table << ',' << FormatNumber(r->outputs[3 * k + 1]) << ',' << FormatNumber(r->outputs[3 * k + 2]);
          per_output[spec.outputs[k].name] = {{"value", r->outputs[3 * k]}, {"derivative", r->outputs[3 * k + 1]}, {"elasticity", r->outputs[3 * k + 2]}};
          by_output[k].push_back({r->outputs[3 * k + 2], i});
        } else {
          table << ",,";
        }
      }
      table << '\n';
      results[spec.factors[i].target.parameter] = per_output;
    }
    for (std::size_t k = 0; k < outputs; ++k) {
      auto& list = by_output[k];
      std::sort(list.begin(), list.end(), [](const auto& a, const auto& b) { return std::abs(a.first) < std::abs(b.first); });
      for (std::size_t rank = 0; rank < list.size(); ++rank)
        tornado << k << ',' << spec.outputs[k].name << ',' << rank << ',' << spec.factors[list[rank].second].target.parameter << ','
                << FormatNumber(list[rank].first) << '\n';
    }
    out.Write(prefix + "sensitivities.csv", table.str());
    out.Write(prefix + "tornado.csv", tornado.str());
    summary["local"] = results;
    plot << GnuplotQuote(title + ": d ln y / d ln p at the design") << "\n";
    for (std::size_t k = 0; k < outputs; ++k)
      plot << "set title " << GnuplotQuote(spec.outputs[k].name) << "\nplot 'tornado.csv' skip 1 using ($1 == " << k
           << " ? $5 / 2 : 1/0):3:(abs($5) / 2):(0.35):ytic(4) with boxxyerror fs solid 0.6 lc rgb '#1f77b4' notitle\n";
    plot << "unset multiplot\n";
    out.Write(prefix + "tornado.gp", "# Tornado plot: per output, each factor's elasticity d ln y / d ln p (largest on top); data: tornado.csv.\n"
                                     "# Rerun: gnuplot tornado.gp\nset datafile separator ','\nset key off\nset xzeroaxis\nset grid x\n"
                                     "set xlabel 'd ln y / d ln p [1]'\nset tics font ',8'\nset title font ',10'\n" +
                                         GnuplotPngAndSvg("tornado", plot.str(), width, height));
    out.RunGnuplot(prefix + "tornado.gp");
    for (const char* f : {"sensitivities.csv", "tornado.csv", "tornado.gp", "tornado.png", "tornado.svg"}) files.push_back(prefix + f);
  } else if (spec.method == SensitivityMethod::sobol) {
    const sensitivity::SaltelliLayout layout{spec.samples, d};
    std::ostringstream table;
    table << "output_index,output,factor_index,factor,first_order_1,first_order_lower_1,first_order_upper_1,total_1,total_lower_1,total_upper_1\n";
    Json results = Json::object();
    std::string no_indices_reason;  // the first output's reason, when no output has indices
    bool no_indices_reason_needed = true;
    for (std::size_t k = 0; k < outputs; ++k) {
      std::int64_t left_out = 0;
      Json entry;
      try {
        const auto indices = sensitivity::EstimateSobolIndices(layout, OutputValues(ordered, k, spec.CaseCount()), spec.bootstrap, spec.confidence,
                                                               spec.seed, &left_out);
        Json factors = Json::object();
        double sum_first = 0.0;
        for (std::size_t i = 0; i < d; ++i) {
          const auto& s = indices.first_order[i];
          const auto& t = indices.total[i];
          sum_first += s.value;
          table << k << ',' << spec.outputs[k].name << ',' << i << ',' << spec.factors[i].target.parameter << ',' << CsvCell(s.value) << ','
                << CsvCell(s.lower) << ',' << CsvCell(s.upper) << ',' << CsvCell(t.value) << ',' << CsvCell(t.lower) << ',' << CsvCell(t.upper) << '\n';
          factors[spec.factors[i].target.parameter] = {{"first_order", s.value}, {"first_order_interval", {s.lower, s.upper}},
                                                       {"total", t.value}, {"total_interval", {t.lower, t.upper}}};
        }
        entry = {{"mean", indices.mean}, {"variance", indices.variance}, {"standard_deviation", std::sqrt(indices.variance)},
                 {"sum_of_first_order", sum_first}, {"rows_used", spec.samples - left_out}, {"rows_left_out", left_out}, {"factors", factors}};
      } catch (const std::invalid_argument& error) {
        entry = {{"error", error.what()}};
        if (no_indices_reason.empty()) no_indices_reason = error.what();
      }
      if (!entry.contains("error")) no_indices_reason_needed = false;
      results[spec.outputs[k].name] = entry;
    }
    out.Write(prefix + "indices.csv", table.str());
    summary["sobol"] = results;
    plot << GnuplotQuote(title + ": Sobol indices, first order (blue) and total (orange), " + FormatNumber(spec.confidence * 100.0) +
                         " % bootstrap intervals")
         << "\n";
    for (std::size_t k = 0; k < outputs; ++k)
      plot << "set title " << GnuplotQuote(spec.outputs[k].name) << "\nplot 'indices.csv' skip 1 using ($1 == " << k
           << " ? $3 - 0.18 : 1/0):5:(0.34) with boxes fs solid 0.7 lc rgb '#1f77b4' notitle, \\\n"
           << "     '' skip 1 using ($1 == " << k << " ? $3 - 0.18 : 1/0):5:6:7 with yerrorbars pt 0 lc rgb 'black' notitle, \\\n"
           << "     '' skip 1 using ($1 == " << k << " ? $3 + 0.18 : 1/0):8:(0.34) with boxes fs solid 0.7 lc rgb '#ff7f0e' notitle, \\\n"
           << "     '' skip 1 using ($1 == " << k << " ? $3 + 0.18 : 1/0):8:9:10 with yerrorbars pt 0 lc rgb 'black' notitle\n";
    plot << "unset multiplot\n";
    out.Write(prefix + "indices.gp", "# Sobol first-order and total indices per output with bootstrap intervals; data: indices.csv.\n"
                                     "# Rerun: gnuplot indices.gp\nset datafile separator ','\nset key off\nset yrange [-0.05:1.05]\nset grid y\n"
                                     "set xrange [-0.6:" + FormatNumber(double(d) - 0.4) + "]\nset tics font ',8'\nset title font ',10'\nset lmargin 14\n" +
                                         FactorTics(spec) + GnuplotPngAndSvg("indices", plot.str(), width, height));
    files.push_back(prefix + "indices.csv");
    files.push_back(prefix + "indices.gp");
    if (no_indices_reason_needed && outputs > 0 && !out.PlotsSkipped()) {
      // indices.csv holds its header only: a plot would show empty panels as if drawn.
      out.Write(prefix + "indices.no-plot.txt", "No plot: no output has Sobol indices (" + no_indices_reason +
                                                    "). The script indices.gp is kept: `gnuplot indices.gp` in this "
                                                    "folder draws it once indices.csv has rows.\n");
      files.push_back(prefix + "indices.no-plot.txt");
    } else {
      out.RunGnuplot(prefix + "indices.gp");
      files.push_back(prefix + "indices.png");
      files.push_back(prefix + "indices.svg");
    }
  } else {
    const sensitivity::MorrisDesign design = cases.Morris();
    std::ostringstream table;
    table << "output_index,output,factor_index,factor,mu,mu_star,sigma,effects\n";
    Json results = Json::object();
    for (std::size_t k = 0; k < outputs; ++k) {
      const auto effects = sensitivity::EstimateMorrisEffects(design, OutputValues(ordered, k, spec.CaseCount()));
      Json factors = Json::object();
      for (std::size_t i = 0; i < d; ++i) {
        table << k << ',' << spec.outputs[k].name << ',' << i << ',' << spec.factors[i].target.parameter << ',' << CsvCell(effects.mu[i]) << ','
              << CsvCell(effects.mu_star[i]) << ',' << CsvCell(effects.sigma[i]) << ',' << effects.effects[i] << '\n';
        factors[spec.factors[i].target.parameter] = {{"mu", effects.mu[i]}, {"mu_star", effects.mu_star[i]}, {"sigma", effects.sigma[i]},
                                                     {"effects", effects.effects[i]}};
      }
      results[spec.outputs[k].name] = factors;
    }
    out.Write(prefix + "morris.csv", table.str());
    summary["morris"] = results;
    plot << GnuplotQuote(title + ": mu* against sigma (per unit of the factor's range)") << "\n";
    for (std::size_t k = 0; k < outputs; ++k)
      plot << "set title " << GnuplotQuote(spec.outputs[k].name) << "\nplot 'morris.csv' skip 1 using ($1 == " << k
           << " ? $6 : 1/0):7 with points pt 7 ps 1 lc rgb '#1f77b4' notitle, '' skip 1 using ($1 == " << k
           << " ? $6 : 1/0):7:4 with labels offset 0.5,0.5 left font ',7' notitle\n";
    plot << "unset multiplot\n";
    out.Write(prefix + "morris.gp", "# Morris screening per output: mean absolute elementary effect mu* and its standard deviation sigma;\n"
                                    "# data: morris.csv. Rerun: gnuplot morris.gp\nset datafile separator ','\nset key off\nset grid\n"
                                    "set xlabel 'mu*'\nset ylabel 'sigma'\nset tics font ',8'\nset title font ',10'\n"
                                    "set offsets graph 0, graph 0.35, graph 0.1, 0\n" +
                                        GnuplotPngAndSvg("morris", plot.str(), std::max(1100, 600 * columns), height));
    out.RunGnuplot(prefix + "morris.gp");
    for (const char* f : {"morris.csv", "morris.gp", "morris.png", "morris.svg"}) files.push_back(prefix + f);
  }
  summary["first_failures"] = failures;
  summary["files"] = files;
  out.Write(prefix + "summary.json", summary.dump(2) + "\n");
  return summary;
}

SectionWork EstimateSensitivityWork(const SensitivitySpec& spec) {
  SectionWork work = CasesWork(static_cast<double>(spec.CaseCount()), CaseOutputWork(spec));
  if (spec.method == SensitivityMethod::sobol && spec.bootstrap > 0) {
    // Each resample draws `samples` rows of d + 2 values, for every output.
    const double values =
        double(spec.bootstrap) * double(spec.outputs.size()) * double(spec.samples) * double(spec.factors.size() + 2);
    work.model_evaluations += values * kWorkPerBootstrapValue;
    work.detail += " + " + FormatWorkCount(values) + " bootstrap values (" + std::to_string(spec.bootstrap) +
                   " resamples x " + std::to_string(spec.outputs.size()) + " outputs x " +
                   std::to_string(spec.samples) + " rows x " + std::to_string(spec.factors.size() + 2) + "), x " +
                   FormatWorkFactor(kWorkPerBootstrapValue) + " each";
  }
  return work;
}

StudySectionKind SensitivitySectionKind() {
  return ManyCaseKind<SensitivitySpec>{
      .read = ReadSensitivitySpec,
      .make_cases = [](const SensitivitySpec& spec, const ResolvedParameters&) { return MakeSensitivityCases(spec); },
      .write_products = [](const SensitivitySpec& spec, const ResolvedParameters&, const std::vector<engine::CaseRecord>& records,
                           const OutputDirectory& out, const std::string& folder) {
        return WriteSensitivityProducts(spec, records, out, folder);
      },
      .keys = SensitivityKeyRows,
      .estimate = EstimateSensitivityWork};
}

}  // namespace clutchopt
