#include "studies/kinds/doe_section.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "studies/engine/case_records.hpp"
#include "uq/doe_sampling.hpp"
#include "studies/io/gnuplot_script.hpp"
#include "studies/io/json.hpp"
#include "studies/io/parameter_json.hpp"
#include "studies/io/section_fields.hpp"
#include "studies/io/setting_fields.hpp"
#include "studies/io/surface_output.hpp"
#include "studies/io/text.hpp"
#include "studies/io/version.hpp"

namespace clutchopt {
namespace {

using namespace section_fields;

// The keys of a [[doe]] section (studies/io/setting_fields.hpp): type, range, default and
// meaning, for the reading, the keys a table may hold and the docs' key table; the defaults
// are DoeSpec's and DoeFactor's member initialisers. Which method takes which setting, the
// ones required by the method and the other rules between keys stay after the reading.
constexpr const char* kDoeMethodNames[] = {"full-factorial", "latin-hypercube", "sobol"};  // DoeMethod's order

// latin-hypercube and sobol only (refused with full-factorial); samples is required there.
constexpr auto kDoeSampledFields = [](DoeSpec& spec, auto&& visit) {
  visit(spec.samples, SettingInfo{.key = "samples",
                                  .lower = 1,
                                  .upper = static_cast<double>(kMaxDoeCases),  // the cap on cases per section
                                  .presence = Presence::by_rule,
                                  .description = "number of cases; required for latin-hypercube and sobol, refused for "
                                                 "full-factorial"});
  visit(spec.seed, SettingInfo{.key = "seed",
                               .lower = 0,
                               .upper = 9223372036854775807.0,  // [0, 2^63 - 1]
                               .description = "seeds the permutations and jitter (latin-hypercube) or the digital shift "
                                              "(sobol); not for full-factorial"});
  visit(spec.main_effect_bins, SettingInfo{.key = "main_effect_bins",
                                           .lower = 2,
                                           .upper = 100,
                                           .description = "bins per factor of the main effects; not for full-factorial "
                                                          "(it uses its levels)"});
};
// sobol only.
constexpr auto kDoeSobolFields = [](DoeSpec& spec, auto&& visit) {
  visit(spec.digital_shift, SettingInfo{.key = "digital_shift",
                                        .description = "sobol only; false: the plain sequence from x_0 = 0 "
                                                       "([methods](doe.md#methods))"});
};
constexpr auto kDoeFields = [](DoeSpec& spec, auto&& visit) {
  visit(spec.name, SettingInfo{.key = "name", .presence = Presence::required, .description = "output sub-folder, a plain folder name"});
  visit(spec.title, SettingInfo{.key = "title", .description = "plot title"});
  visit(spec.method, SettingInfo{.key = "method", .presence = Presence::required, .values = kDoeMethodNames, .description = "the design"});
  ReadBySection by_section;
  visit(by_section, BySectionSetting("factors", "array of tables",
                                     "1 to 32 factors, the inputs in column order (`factors[]` below)",
                                     Presence::required));
  VisitCaseOutputKeys(spec, visit);
  visit(by_section, BySectionSetting("objective", "table", "picks the best feasible case (`objective.` below)"));
  visit(by_section, BySectionSetting("constraints", "array of tables",
                                     "the feasibility of a done case (`constraints[]` below)"));
  kDoeSobolFields(spec, visit);
  kDoeSampledFields(spec, visit);
};
// A factor. Its from and to have the range of its parameter (the model's field list,
// FieldInfo), checked in ReadFactor; levels: full-factorial only, and required there.
constexpr auto kDoeFactorFields = [](DoeFactor& factor, auto&& visit) {
  visit(factor.parameter, SettingInfo{.key = "parameter",
                                      .presence = Presence::required,
                                      .description = "any name of `clutchopt params`; lengths also as `NAME_mm`"});
  ReadBySection by_section;
  visit(by_section, ParameterBoundSetting("from", "lower bound, inside the parameter's range", Presence::required));
  visit(by_section, ParameterBoundSetting("to", "upper bound, inside the parameter's range and > from",
                                          Presence::required));
  visit(factor.levels, SettingInfo{.key = "levels",
                                   .lower = 2,
                                   .upper = 1000,
                                   .presence = Presence::by_rule,
                                   .description = "levels, equally spaced from `from` to `to`; required for "
                                                  "full-factorial, refused otherwise"});
};
// The objective and a constraint (outputs among `outputs`: checked after the reading).
enum class DoeSense { minimize, maximize };
constexpr const char* kDoeSenseNames[] = {"minimize", "maximize"};
struct DoeObjectiveSettings {
  std::string output;
  DoeSense sense = DoeSense::minimize;
};
constexpr auto kDoeObjectiveFields = [](DoeObjectiveSettings& o, auto&& visit) {
  visit(o.output, SettingInfo{.key = "output", .presence = Presence::required, .description = "one of `outputs`"});
  visit(o.sense, SettingInfo{.key = "sense", .values = kDoeSenseNames, .description = "of the best feasible case"});
};
constexpr auto kDoeConstraintFields = [](DoeConstraint& k, auto&& visit) {
  visit(k.output, SettingInfo{.key = "output", .presence = Presence::required, .description = "one of `outputs`"});
  visit(k.min, SettingInfo{.key = "min", .description = "feasible when output >= min; min, max or both, min <= max"});
  visit(k.max, SettingInfo{.key = "max", .description = "feasible when output <= max"});
};

DoeFactor ReadFactor(const TomlContext& f, DoeMethod method, std::vector<std::string>& seen) {
  DoeFactor factor;
  ReadSettings(f, factor, kDoeFactorFields);
  const std::string key = factor.parameter;
  const toml::node* key_node = f.table.get("parameter");
  ActuatorParams<double> probe;
  FieldInfo info{};
  double scale = 1.0;
  std::string shown_unit;
  if (FindField(probe, key, &info)) {
    factor.parameter = key;
    shown_unit = info.unit;
  } else if (key.size() > 3 && key.ends_with("_mm") && FindField(probe, key.substr(0, key.size() - 3), &info)) {
    if (std::string(info.unit) != "m")
      throw InputError(f.Where(key_node) + f.Field("parameter") + ": only lengths (unit m) take a _mm name; " +
                       key.substr(0, key.size() - 3) + " is in " + info.unit);
    factor.parameter = key.substr(0, key.size() - 3);
    scale = 1e-3;
    shown_unit = "mm";
  } else {
    throw InputError(f.Where(key_node) + f.Field("parameter") + ": " + UnknownParameterMessage(key));
  }
  if (Contains(seen, factor.parameter))
    throw InputError(f.Where(key_node) + f.Field("parameter") + ": '" + factor.parameter + "' is a factor twice");
  seen.push_back(factor.parameter);
  factor.unit = info.unit;
  factor.column = SurfaceColumnName(factor.parameter);
  const ParameterRange range{info.lower, info.upper, shown_unit, scale};
  const double from_shown = f.RequireNumber("from");
  const double to_shown = f.RequireNumber("to");
  factor.from = CheckParameterValue(f, "from", from_shown, range);
  factor.to = CheckParameterValue(f, "to", to_shown, range);
  if (!(factor.to > factor.from))
    throw InputError(f.Where(f.table.get("to")) + f.Field("to") + ": " + range.Text(to_shown) +
                     " must be greater than from = " + range.Text(from_shown));
  const SettingInfo levels = FieldInfoOf<DoeFactor>(kDoeFactorFields, "levels");
  const toml::node* node = f.table.get(levels.key);
  if (method == DoeMethod::full_factorial && !node)
    throw InputError(f.Where(nullptr) + f.Field(levels.key) + ": missing; full-factorial needs levels per factor, allowed " +
                     setting_fields::AllowedRange(levels, true));
  if (method != DoeMethod::full_factorial && node)
    throw InputError(f.Where(node) + f.Field(levels.key) + ": only full-factorial takes " + levels.key + "; " +
                     DoeMethodName(method) + " takes samples");
  return factor;
}

Json SpecJson(const DoeSpec& spec) {
  Json factors = Json::array();
  for (const auto& f : spec.factors) {
    Json j = {{"parameter", f.parameter}, {"column", f.column}, {"unit", f.unit}, {"from", f.from}, {"to", f.to}};
    if (spec.method == DoeMethod::full_factorial) j["levels"] = f.levels;
    factors.push_back(j);
  }
  Json j = {{"method", DoeMethodName(spec.method)}, {"cases", spec.CaseCount()}};
  if (spec.method != DoeMethod::full_factorial) j["seed"] = spec.seed;
  if (spec.method == DoeMethod::sobol) j["digital_shift"] = spec.digital_shift;
  j["factors"] = factors;
  AddCaseOutputsJson(spec, j);
  if (spec.objective) j["objective"] = {{"output", spec.objective->output}, {"sense", spec.objective->minimize ? "minimize" : "maximize"}};
  Json constraints = Json::array();
  for (const auto& c : spec.constraints) {
    Json k = {{"output", c.output}};
    if (c.min) k["min"] = *c.min;
    if (c.max) k["max"] = *c.max;
    constraints.push_back(k);
  }
  j["constraints"] = constraints;
  j["main_effect_bins"] = spec.main_effect_bins;
  return j;
}

// The design's cases; inputs from (spec, id) only.
class DoeCases : public engine::CaseSection {
 public:
  DoeCases(const DoeSpec& spec, const ResolvedParameters& params) : spec_(spec), base_(params.params), evaluator_(spec) {
    Validate(base_);
    if (spec_.method == DoeMethod::latin_hypercube)
      hypercube_ = std::make_unique<doe::LatinHypercube>(spec_.samples, spec_.factors.size(), spec_.seed);
    if (spec_.method == DoeMethod::sobol)
      sobol_ = std::make_unique<doe::SobolSequence>(
          spec_.factors.size(),
          spec_.digital_shift ? doe::SobolDigitalShift(spec_.factors.size(), spec_.seed) : std::vector<std::uint64_t>());
    for (const auto& f : spec_.factors) {
      levels_.push_back(f.levels);
      ActuatorParams<double> probe;
      int index = 0, found = -1;
      VisitFields(probe, [&](const char* group, double&, const FieldInfo& info) {
        if (found < 0 && f.parameter == std::string(group) + "." + info.name) found = index;
        ++index;
      });
      if (found < 0) throw std::invalid_argument("DoeCases: unknown parameter " + f.parameter);
      field_index_.push_back(found);
    }
    Json signature = SpecJson(spec_);
    signature["at_variable"] = spec_.at_variable;
    AddParametersToSignature(signature, base_);
    signature_ = signature.dump();
  }

  std::vector<std::string> InputColumns() const override {
    std::vector<std::string> columns;
    for (const auto& f : spec_.factors) columns.push_back(f.column);
    return columns;
  }
  std::vector<std::string> OutputColumns() const override { return spec_.Names(); }
  std::int64_t CaseCount() const override { return spec_.CaseCount(); }

  std::vector<double> CaseInputs(std::int64_t id) const override {
    if (id < 0 || id >= CaseCount()) throw std::out_of_range("case id " + std::to_string(id) + " outside the design");
    const std::size_t n = spec_.factors.size();
    std::vector<double> fractions(n);
    if (spec_.method == DoeMethod::full_factorial) {
      const auto index = doe::FullFactorialLevels(levels_, id);
      for (std::size_t f = 0; f < n; ++f) fractions[f] = double(index[f]) / double(levels_[f] - 1);
    } else if (spec_.method == DoeMethod::latin_hypercube) {
      fractions = hypercube_->Point(id);
    } else {
      fractions = sobol_->Point(id);
    }
    std::vector<double> inputs(n);
    for (std::size_t f = 0; f < n; ++f) {
      const auto& factor = spec_.factors[f];
      inputs[f] = fractions[f] >= 1.0 ? factor.to : factor.from + fractions[f] * (factor.to - factor.from);
    }
    return inputs;
  }

  std::vector<double> Evaluate(std::int64_t, const std::vector<double>& inputs) const override {
    if (inputs.size() != spec_.factors.size()) throw std::invalid_argument("Evaluate: one input per factor expected");
    ActuatorParams<double> p = base_;
    int index = 0;
    VisitFields(p, [&](const char*, double& x, const FieldInfo&) {
      for (std::size_t f = 0; f < field_index_.size(); ++f)
        if (field_index_[f] == index) x = inputs[f];
      ++index;
    });
    return evaluator_.Evaluate(p);
  }

  std::string Signature() const override { return signature_; }

 private:
  DoeSpec spec_;
  ActuatorParams<double> base_;
  CaseOutputEvaluator evaluator_;
  std::unique_ptr<doe::LatinHypercube> hypercube_;
  std::unique_ptr<doe::SobolSequence> sobol_;  ///< method sobol: the points (shifted when digital_shift)
  std::vector<int> levels_;
  std::vector<int> field_index_;
  std::string signature_;
};

bool Usable(const DoeSpec& spec, const engine::CaseRecord& r) { return RecordUsable(r, spec.factors.size(), spec.outputs.size()); }

}  // namespace

const char* DoeMethodName(DoeMethod method) { return kDoeMethodNames[static_cast<int>(method)]; }

std::int64_t DoeSpec::CaseCount() const {
  if (method != DoeMethod::full_factorial) return samples;
  std::vector<int> levels;
  for (const auto& f : factors) levels.push_back(f.levels);
  return doe::FullFactorialCount(levels, kMaxDoeCases);
}

DoeSpec ReadDoeSpec(const TomlContext& c, const ResolvedParameters& params) {
  DoeSpec spec;
  ReadSettings(c, spec, kDoeFields);
  spec.where = c.Where(nullptr) + c.path;
  const std::string method = DoeMethodName(spec.method);
  const bool sampled = spec.method != DoeMethod::full_factorial;
  {
    DoeSpec unused;
    bool first = true;
    kDoeSampledFields(unused, [&](auto&, const SettingInfo& info) {
      const toml::node* node = c.table.get(info.key);
      if (sampled && first && !node)
        throw InputError(c.Where(nullptr) + c.Field(info.key) + ": missing; " + method + " needs the number of cases, allowed " +
                         setting_fields::AllowedRange(info, true));
      if (!sampled && node)
        throw InputError(c.Where(node) + c.Field(info.key) + ": not used by full-factorial (" +
                         (std::string(info.key) == "main_effect_bins"
                              ? "its main effects are per level"
                              : "its cases are the level combinations; give levels per factor") +
                         ")");
      first = false;
    });
    kDoeSobolFields(unused, [&](auto&, const SettingInfo& info) {
      if (const toml::node* node = c.table.get(info.key); node && spec.method != DoeMethod::sobol)
        throw InputError(c.Where(node) + c.Field(info.key) + ": only sobol takes " + info.key);
    });
  }

  const toml::array* factors = ArrayOf(c, "factors");
  if (!factors || factors->empty() || factors->size() > kMaxDoeFactors)
    throw InputError(c.Where(factors) + c.Field("factors") + ": expected 1 to " + std::to_string(kMaxDoeFactors) +
                     " factors [{ parameter = \"group.field\", from = ..., to = ... }]");
  std::vector<std::string> seen;
  for (std::size_t k = 0; k < factors->size(); ++k)
    spec.factors.push_back(ReadFactor(ElementTable(c, "factors", *factors, k), spec.method, seen));
  if (spec.CaseCount() < 0) {
    const std::string cap = std::to_string(kMaxDoeCases);
    std::string product;
    for (const auto& f : spec.factors) product += (product.empty() ? "" : " x ") + std::to_string(f.levels);
    throw InputError(c.Where(factors) + c.Field("factors") + ": the full factorial " + product + " has more than " + cap +
                     " cases; allowed at most " + cap + " cases per section");
  }

  ReadCaseOutputs(c, spec);

  if (const toml::table* objective = c.Table("objective")) {
    const TomlContext o{*objective, c.file, c.Field("objective")};
    DoeObjectiveSettings read;
    ReadSettings(o, read, kDoeObjectiveFields);
    if (!spec.Find(read.output))
      throw InputError(o.Where(objective->get("output")) + o.Field("output") + ": '" + read.output +
                       "' is not one of the outputs (" + spec.NameList() + ")");
    spec.objective = DoeObjective{read.output, read.sense == DoeSense::minimize};
  }
  if (const toml::array* constraints = ArrayOf(c, "constraints")) {
    for (std::size_t k = 0; k < constraints->size(); ++k) {
      const TomlContext k_context = ElementTable(c, "constraints", *constraints, k);
      DoeConstraint constraint;
      ReadSettings(k_context, constraint, kDoeConstraintFields);
      if (!spec.Find(constraint.output))
        throw InputError(k_context.Where(k_context.table.get("output")) + k_context.Field("output") + ": '" + constraint.output +
                         "' is not one of the outputs (" + spec.NameList() + ")");
      if (!constraint.min && !constraint.max)
        throw InputError(k_context.Where(nullptr) + k_context.path + ": expected min, max or both");
      if (constraint.min && constraint.max && !(*constraint.min <= *constraint.max))
        throw InputError(k_context.Where(k_context.table.get("max")) + k_context.Field("max") + ": " + FormatNumber(*constraint.max) +
                         " must not be less than min = " + FormatNumber(*constraint.min));
      spec.constraints.push_back(constraint);
    }
  }
  // Cheap checks at the resolved parameters: the operating point and the over-travel
  // target exist for the study's diaphragm.
  std::vector<std::string> varied;
  for (const auto& factor : spec.factors) varied.push_back(factor.parameter);
  CheckCaseOutputsAt(c, spec, params.params, varied);
  return spec;
}

std::unique_ptr<engine::CaseSection> MakeDoeCases(const DoeSpec& spec, const ResolvedParameters& params) {
  return std::make_unique<DoeCases>(spec, params);
}

namespace {

// The statistics, best feasible case and main effects of a section's records, gathered in
// one pass (Add each record in id order): what WriteDoeProducts needs, without the records.
class DoeAccumulator {
 public:
  explicit DoeAccumulator(const DoeSpec& spec) : spec_(spec), sums_(spec.outputs.size(), 0.0) {
    for (const auto& o : spec.outputs) statistics_.outputs.push_back({o.name, 0, 0.0, 0.0, 0.0});
    for (const auto& c : spec.constraints)
      for (std::size_t k = 0; k < spec.outputs.size(); ++k)
        if (spec.outputs[k].name == c.output) constraint_index_.push_back(k);
    if (spec.objective)
      for (std::size_t k = 0; k < spec.outputs.size(); ++k)
        if (spec.outputs[k].name == spec.objective->output) objective_index_ = k;
    const std::size_t outputs = spec.outputs.size();
    for (const auto& factor : spec.factors) {
      DoeMainEffects::Factor e;
      const bool levels = spec.method == DoeMethod::full_factorial;
      const int bins = levels ? factor.levels : spec.main_effect_bins;
      for (int b = 0; b < bins; ++b) {
        const double fraction = levels ? double(b) / double(bins - 1) : (b + 0.5) / bins;
        e.fraction.push_back(fraction);
        e.centre.push_back(factor.from + fraction * (factor.to - factor.from));
      }
      e.mean.assign(outputs, std::vector<double>(static_cast<std::size_t>(bins), 0.0));
      e.count.assign(static_cast<std::size_t>(bins), 0);
      effects_.factors.push_back(e);
    }
  }

  /// The statistics part of record `position` (its place in the order the records come in).
  void AddToStatistics(const engine::CaseRecord& record, std::size_t position) {
    DoeStatistics& s = statistics_;
    ++s.cases;
    if (!Usable(spec_, record)) {
      ++s.failed;
      if (first_failures_.size() < 10) first_failures_.emplace_back(record.id, record.error);
      return;
    }
    ++s.done;
    for (std::size_t k = 0; k < spec_.outputs.size(); ++k) {
      const double v = record.outputs[k];
      auto& o = s.outputs[k];
      o.min = o.count == 0 ? v : std::min(o.min, v);
      o.max = o.count == 0 ? v : std::max(o.max, v);
      sums_[k] += v;
      ++o.count;
    }
    bool feasible = true;
    for (std::size_t c = 0; c < spec_.constraints.size(); ++c) {
      const double v = record.outputs[constraint_index_[c]];
      if (spec_.constraints[c].min && !(v >= *spec_.constraints[c].min)) feasible = false;
      if (spec_.constraints[c].max && !(v <= *spec_.constraints[c].max)) feasible = false;
    }
    if (!feasible) return;
    ++s.feasible;
    if (!spec_.objective) return;
    const double v = record.outputs[objective_index_];
    if (s.best && !(spec_.objective->minimize ? v < best_record_.outputs[objective_index_] : v > best_record_.outputs[objective_index_]))
      return;
    s.best = position;
    best_record_ = record;
  }

  /// The main-effects part of a record.
  void AddToMainEffects(const engine::CaseRecord& record) {
    if (!Usable(spec_, record)) return;
    for (std::size_t f = 0; f < spec_.factors.size(); ++f) {
      const auto& factor = spec_.factors[f];
      auto& e = effects_.factors[f];
      const auto bins = static_cast<int>(e.count.size());
      const double fraction = (record.inputs[f] - factor.from) / (factor.to - factor.from);
      int b = spec_.method == DoeMethod::full_factorial ? static_cast<int>(std::lround(fraction * (bins - 1)))
                                                        : static_cast<int>(std::floor(fraction * bins));
      b = std::clamp(b, 0, bins - 1);
      ++e.count[static_cast<std::size_t>(b)];
      for (std::size_t o = 0; o < spec_.outputs.size(); ++o) e.mean[o][static_cast<std::size_t>(b)] += record.outputs[o];
    }
  }

  DoeStatistics Statistics() const {
    DoeStatistics s = statistics_;
    for (std::size_t k = 0; k < spec_.outputs.size(); ++k)
      if (s.outputs[k].count > 0) s.outputs[k].mean = sums_[k] / double(s.outputs[k].count);
    return s;
  }
  DoeMainEffects MainEffects() const {
    DoeMainEffects effects = effects_;
    for (auto& e : effects.factors)
      for (auto& per_output : e.mean)
        for (std::size_t b = 0; b < per_output.size(); ++b)
          per_output[b] = e.count[b] > 0 ? per_output[b] / double(e.count[b]) : std::nan("");
    return effects;
  }
  /// The best feasible case's record (when Statistics().best).
  const engine::CaseRecord& best_record() const { return best_record_; }
  const std::vector<std::pair<std::int64_t, std::string>>& first_failures() const { return first_failures_; }

 private:
  const DoeSpec& spec_;
  DoeStatistics statistics_;
  std::vector<double> sums_;
  std::vector<std::size_t> constraint_index_;
  std::size_t objective_index_ = 0;
  engine::CaseRecord best_record_;
  DoeMainEffects effects_;
  std::vector<std::pair<std::int64_t, std::string>> first_failures_;
};


// The scatter matrix's gnuplot lines that read cases 0 .. last_case of cases.csv once, into the
// datablock $drawn: the `columns` factor and output columns (cases.csv's columns 2 ..
// columns + 1), each field as the text it is in the file (strcol: no digit lost, a failed
// case's empty output stays empty and is not drawn). Every panel then plots from it: gnuplot
// reads a data file to its end even past `every`'s last point, so panels reading cases.csv
// each read the whole file once per panel and terminal (docs/benchmarks.md, products).
std::string DrawnCasesBlock(std::size_t columns) {
  std::string fields;
  for (std::size_t c = 0; c < columns; ++c) fields += (c ? ":" : "") + std::string("(strcol(") + std::to_string(c + 2) + "))";
  return "# The drawn cases' factor and output columns, read once as text into $drawn; each panel draws from it.\n"
         "set table $drawn separator comma\n"
         "plot 'cases.csv' skip 1 every ::0::last_case using " + fields + " with table\n"
         "unset table\n";
}
}  // namespace

DoeStatistics ComputeDoeStatistics(const DoeSpec& spec, const std::vector<engine::CaseRecord>& records_by_id) {
  const auto ordered = OrderedRecords(records_by_id);
  DoeAccumulator accumulator(spec);
  for (std::size_t r = 0; r < ordered.size(); ++r) accumulator.AddToStatistics(*ordered[r], r);
  DoeStatistics s = accumulator.Statistics();
  // `best` indexes the ordered records; map it back to records_by_id.
  if (s.best) s.best = static_cast<std::size_t>(ordered[*s.best] - records_by_id.data());
  return s;
}

DoeMainEffects ComputeDoeMainEffects(const DoeSpec& spec, const std::vector<engine::CaseRecord>& records_by_id) {
  DoeAccumulator accumulator(spec);
  for (const auto& record : records_by_id) accumulator.AddToMainEffects(record);
  return accumulator.MainEffects();
}

Json WriteDoeProducts(const DoeSpec& spec, const std::vector<engine::CaseRecord>& records_by_id, const OutputDirectory& out,
                      const std::string& folder) {
  return WriteDoeProducts(spec, engine::RecordsInMemory(records_by_id), out, folder);
}

Json WriteDoeProducts(const DoeSpec& spec, const engine::RecordStream& records, const OutputDirectory& out,
                      const std::string& folder) {
  const std::string prefix = folder.empty() ? "" : folder + "/";
  const std::size_t factors = spec.factors.size(), outputs = spec.outputs.size();

  // cases.csv, streamed row by row: the scatter matrix draws from it, so it is written at any
  // size. The same pass gathers the statistics and main effects.
  std::vector<std::string> input_columns;
  for (const auto& f : spec.factors) input_columns.push_back(f.column);
  const std::vector<std::string> output_columns = spec.Names();
  DoeAccumulator accumulator(spec);
  out.WriteWith(prefix + "cases.csv", [&](std::ostream& csv) {
    WriteCasesCsvHeader(csv, input_columns, output_columns);
    std::size_t position = 0;
    records.ForEach([&](const engine::CaseRecord& r) {
      WriteCasesCsvRow(csv, factors, outputs, r);
      accumulator.AddToStatistics(r, position++);
      accumulator.AddToMainEffects(r);
    });
  });

  // summary.json
  const DoeStatistics statistics = accumulator.Statistics();
  Json per_output = Json::object();
  for (const auto& s : statistics.outputs) {
    if (s.count == 0) per_output[s.name] = {{"count", 0}, {"min", nullptr}, {"max", nullptr}, {"mean", nullptr}};
    else per_output[s.name] = {{"count", s.count}, {"min", s.min}, {"max", s.max}, {"mean", s.mean}};
  }
  Json best = nullptr;
  if (statistics.best) {
    const auto& r = accumulator.best_record();
    Json inputs = Json::object(), values = Json::object();
    for (std::size_t f = 0; f < factors; ++f) inputs[spec.factors[f].column] = r.inputs[f];
    for (std::size_t o = 0; o < outputs; ++o) values[spec.outputs[o].name] = r.outputs[o];
    best = {{"case_id", r.id}, {"inputs", inputs}, {"outputs", values}};
  }
  Json failures = Json::array();
  for (const auto& [id, error] : accumulator.first_failures()) failures.push_back({{"case_id", id}, {"error", error}});
  const std::vector<std::string> files = {prefix + "cases.csv",          prefix + "summary.json",       prefix + "scatter_matrix.gp",
                                          prefix + "scatter_matrix.png", prefix + "scatter_matrix.svg", prefix + "main_effects.csv",
                                          prefix + "main_effects.gp",    prefix + "main_effects.png",   prefix + "main_effects.svg"};
  Json summary = {{"kind", "doe"}, {"name", spec.name}, {"title", spec.title}, {"clutchopt_version", kVersion}};
  summary["design"] = SpecJson(spec);
  summary["counts"] = {{"cases", statistics.cases}, {"done", statistics.done}, {"failed", statistics.failed}};
  summary["statistics"] = per_output;
  if (spec.objective || !spec.constraints.empty()) {
    summary["feasible"] = statistics.feasible;
    summary["best_feasible"] = best;
  }
  summary["first_failures"] = failures;
  summary["files"] = files;
  out.Write(prefix + "summary.json", summary.dump(2) + "\n");

  // scatter_matrix.gp: rows = outputs, columns = factors; cases.csv column 1 is case_id.
  const std::string title = spec.title.empty() ? spec.name : spec.title;
  // At most the first 1000 cases of a Latin hypercube or Sobol design are drawn, so that
  // the SVG stays small: a prefix of a Sobol sequence is itself evenly spread, while
  // every k-th point of it is not (it aliases with the sequence's base-2 structure). A
  // full factorial is drawn whole (its points coincide on the level grid).
  const std::int64_t drawn = spec.method == DoeMethod::full_factorial ? statistics.cases
                                                                      : std::min<std::int64_t>(statistics.cases, 1000);
  std::ostringstream scatter;
  scatter << "set termoption noenhanced\nset multiplot layout " << outputs << "," << factors << " rowsfirst title "
          << GnuplotQuote(title + (drawn < statistics.cases ? " (cases 0 to " + std::to_string(drawn - 1) + " of " +
                                                                 std::to_string(statistics.cases) + " drawn)"
                                                           : std::string()))
          << "\n";
  // Every panel draws from $drawn (factors in columns 1 .. factors, then the outputs). The points
  // are small filled squares (pt 5 ps 0.25, about as much ink as the filled circles pt 7 ps 0.3
  // they replace, which pngcairo draws far more slowly: docs/benchmarks.md, products).
  for (std::size_t o = 0; o < outputs; ++o) {
    for (std::size_t f = 0; f < factors; ++f) {
      scatter << (o + 1 == outputs ? "set xlabel " + GnuplotQuote(spec.factors[f].column) : std::string("unset xlabel")) << "\n"
              << (f == 0 ? "set ylabel " + GnuplotQuote(spec.outputs[o].name) : std::string("unset ylabel")) << "\n"
              << "plot $drawn using " << f + 1 << ":" << factors + o + 1 << " with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle\n";
    }
  }
  scatter << "unset multiplot\n";
  const std::string scatter_preamble =
      "# Scatter matrix: each output (row) over each factor (column); data: cases.csv (failed cases have\n"
      "# empty outputs and are not drawn). Rerun: gnuplot scatter_matrix.gp\n"
      "# Cases 0 .. last_case are drawn (cases.csv has them all).\n"
      "last_case = " + std::to_string(std::max<std::int64_t>(drawn - 1, 0)) + "\n"
      "set datafile separator ','\nset key off\nset tics font ',8'\nset xtics rotate by 30 right\n" +
      DrawnCasesBlock(factors + outputs);
  const int width = std::max(900, 300 * static_cast<int>(factors));
  const int height = std::max(650, 230 * static_cast<int>(outputs));
  out.Write(prefix + "scatter_matrix.gp", scatter_preamble + GnuplotPngAndSvg("scatter_matrix", scatter.str(), width, height));
  out.RunGnuplot(prefix + "scatter_matrix.gp");

  // main_effects.csv: one row per bin; per factor its bin centre, the centre as a fraction
  // of the range and the count; then per factor and output the mean.
  const DoeMainEffects effects = accumulator.MainEffects();
  std::size_t rows = 0;
  for (const auto& e : effects.factors) rows = std::max(rows, e.count.size());
  std::ostringstream table;
  table << "bin";
  for (const auto& f : spec.factors) table << ',' << f.column << ',' << f.column << ".fraction_1," << f.column << ".cases_1";
  for (const auto& f : spec.factors)
    for (const auto& o : spec.outputs) table << ',' << o.name << ".mean_by." << f.column;
  table << '\n';
  const auto cell = CsvCell;
  for (std::size_t b = 0; b < rows; ++b) {
    table << b;
    for (const auto& e : effects.factors) {
      if (b < e.count.size()) table << ',' << cell(e.centre[b]) << ',' << cell(e.fraction[b]) << ',' << e.count[b];
      else table << ",,,";
    }
    for (const auto& e : effects.factors)
      for (std::size_t o = 0; o < outputs; ++o) table << ',' << (b < e.count.size() ? cell(e.mean[o][b]) : "");
    table << '\n';
  }
  out.Write(prefix + "main_effects.csv", table.str());

  // main_effects.gp: one panel per output, one line per factor over its range fraction.
  const auto columns = static_cast<std::size_t>(std::ceil(std::sqrt(double(outputs))));
  const std::size_t panel_rows = (outputs + columns - 1) / columns;
  std::ostringstream effects_plot;
  effects_plot << "set termoption noenhanced\nset multiplot layout " << panel_rows << "," << columns << " rowsfirst title "
               << GnuplotQuote(title + ": main effects (mean over bins of each factor)") << "\n";
  for (std::size_t o = 0; o < outputs; ++o) {
    effects_plot << "set title " << GnuplotQuote(spec.outputs[o].name) << "\nplot ";
    for (std::size_t f = 0; f < factors; ++f) {
      const std::size_t fraction_column = 2 + 3 * f + 1;
      const std::size_t mean_column = 1 + 3 * factors + f * outputs + o + 1;
      effects_plot << (f ? ", \\\n     " : "") << "'main_effects.csv' skip 1 using " << fraction_column << ":" << mean_column
                   << " with linespoints pt 7 ps 0.6 title " << GnuplotQuote(spec.factors[f].column);
    }
    effects_plot << "\n";
  }
  effects_plot << "unset multiplot\n";
  const std::string effects_preamble =
      "# Main effects: per output, the mean over the done cases in each bin of each factor, drawn over the\n"
      "# bin centre as a fraction of the factor's range (0 = from, 1 = to); data: main_effects.csv.\n"
      "# Rerun: gnuplot main_effects.gp\n"
      "set datafile separator ','\nset key outside right top font ',8'\nset xlabel 'position in the factor range [1]'\n"
      "set xrange [0:1]\nset tics font ',8'\n";
  out.Write(prefix + "main_effects.gp",
            effects_preamble + GnuplotPngAndSvg("main_effects", effects_plot.str(), std::max(900, 520 * static_cast<int>(columns)),
                                                std::max(650, 380 * static_cast<int>(panel_rows))));
  out.RunGnuplot(prefix + "main_effects.gp");
  return summary;
}

SectionWork EstimateDoeWork(const DoeSpec& spec) {
  return CasesWork(static_cast<double>(spec.CaseCount()), CaseOutputWork(spec));
}

// [[doe]]: a design of experiments, many cases on the engine.
namespace {

std::vector<KeyRow> DoeKeyRows() {
  std::vector<KeyRow> rows = KeyRows<DoeSpec>(kDoeFields);
  for (auto&& more : {KeyRows<DoeFactor>(kDoeFactorFields, "factors[]."), KeyRows<DoeObjectiveSettings>(kDoeObjectiveFields, "objective."),
                      KeyRows<DoeConstraint>(kDoeConstraintFields, "constraints[].")})
    rows.insert(rows.end(), more.begin(), more.end());
  return rows;
}

}  // namespace

StudySectionKind DoeSectionKind() {
  // The products need no parameters; one writer takes the records in memory and streamed.
  const auto write_products = [](const DoeSpec& spec, const ResolvedParameters&, const auto& records,
                                 const OutputDirectory& out, const std::string& folder) {
    return WriteDoeProducts(spec, records, out, folder);
  };
  return ManyCaseKind<DoeSpec>{
      .read = ReadDoeSpec,
      .make_cases = MakeDoeCases,
      .write_products = write_products,
      .keys = DoeKeyRows,
      .write_streamed_products = write_products,
      .estimate = EstimateDoeWork};
}

}  // namespace clutchopt
