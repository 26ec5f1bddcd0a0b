#include "studies/kinds/montecarlo_section.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "studies/engine/case_records.hpp"
#include "studies/io/gnuplot_script.hpp"
#include "studies/io/json.hpp"
#include "studies/io/parameter_json.hpp"
#include "studies/io/section_fields.hpp"
#include "studies/io/setting_fields.hpp"
#include "studies/io/text.hpp"
#include "studies/io/version.hpp"

namespace clutchopt {
namespace {

using namespace section_fields;

std::string LimitText(const MonteCarloLimit& l) {
  if (l.min && l.max) return l.output + " in [" + FormatNumber(*l.min) + ", " + FormatNumber(*l.max) + "]";
  return l.output + (l.min ? " >= " + FormatNumber(*l.min) : " <= " + FormatNumber(*l.max));
}

Json SpecJson(const MonteCarloSpec& spec) {
  Json j = {{"samples", spec.samples}};
  j["uncertain_inputs"] = UncertainInputsJson(spec.inputs);
  j["design"] = DesignPointJson(spec.design);
  AddCaseOutputsJson(spec, j);
  Json limits = Json::array();
  for (const auto& l : spec.limits) {
    Json k = {{"name", l.name}, {"output", l.output}, {"requirement", LimitText(l)}};
    if (l.min) k["min"] = *l.min;
    if (l.max) k["max"] = *l.max;
    limits.push_back(k);
  }
  j["limits"] = limits;
  j["confidence"] = spec.confidence;
  j["histogram_bins"] = spec.histogram_bins;
  return j;
}

class MonteCarloCases : public engine::CaseSection {
 public:
  explicit MonteCarloCases(const MonteCarloSpec& spec)
      : spec_(spec), sampler_(spec.inputs, spec.samples), evaluator_(static_cast<const CaseOutputSpec&>(spec)) {
    Json signature = SpecJson(spec_);
    AddParametersToSignature(signature, spec_.design.params);
    signature_ = signature.dump();
  }
  std::vector<std::string> InputColumns() const override { return spec_.inputs.Columns(); }
  std::vector<std::string> OutputColumns() const override { return spec_.Names(); }
  std::int64_t CaseCount() const override { return spec_.samples; }
  std::vector<double> CaseInputs(std::int64_t id) const override {
    return SampleValues(spec_.inputs, sampler_.Point(id), spec_.design.params);
  }
  std::vector<double> Evaluate(std::int64_t, const std::vector<double>& inputs) const override {
    return evaluator_.Evaluate(ApplySampleValues(spec_.inputs, spec_.design.params, inputs));
  }
  std::string Signature() const override { return signature_; }

 private:
  MonteCarloSpec spec_;
  UncertainSampler sampler_;
  CaseOutputEvaluator evaluator_;
  std::string signature_;
};

bool Usable(const MonteCarloSpec& spec, const engine::CaseRecord& r) { return RecordUsable(r, spec.inputs.Dimension(), spec.outputs.size()); }

const auto Cell = CsvCell;

Json ProbabilityJson(const montecarlo::ProbabilityEstimate& e, double confidence) {
  return {{"violations", e.events},
          {"cases", e.trials},
          {"probability", e.probability},
          {"standard_error", e.standard_error},
          {"confidence", confidence},
          {"clopper_pearson", {e.clopper_pearson_lower, e.clopper_pearson_upper}},
          {"wilson", {e.wilson_lower, e.wilson_upper}}};
}

// Vertical lines at the limits' bounds of output k (gnuplot arrows in graph y).
std::string LimitArrows(const MonteCarloSpec& spec, std::size_t k) {
  std::ostringstream s;
  s << "unset arrow\n";
  for (const auto& l : spec.limits) {
    if (l.output != spec.outputs[k].name) continue;
    for (const auto& bound : {l.min, l.max})
      if (bound)
        s << "set arrow from " << FormatNumber(*bound) << ", graph 0 to " << FormatNumber(*bound)
          << ", graph 1 nohead front dt 2 lw 2 lc rgb '#d62728'\n";
  }
  return s.str();
}

// The keys of a [[montecarlo]] section (studies/io/setting_fields.hpp); the defaults are
// MonteCarloSpec's member initialisers. The uncertain inputs' keys (sampling, seed, fits,
// tolerances), the design's and the outputs' are read by their shared readers.
constexpr auto kMonteCarloFields = [](MonteCarloSpec& spec, auto&& visit) {
  visit(spec.name, SettingInfo{.key = "name", .presence = Presence::required, .description = "output sub-folder, a plain folder name"});
  visit(spec.title, SettingInfo{.key = "title", .description = "plot title"});
  VisitUncertainInputKeys(visit);
  VisitDesignPointKeys(visit);
  VisitCaseOutputKeys(spec, visit);
  ReadBySection by_section;
  visit(by_section, BySectionSetting("limits", "array of tables", "design limits (`limits[]` below)"));
  visit(spec.samples, SettingInfo{.key = "samples",
                                  .lower = 2,
                                  .upper = static_cast<double>(kMaxMonteCarloSamples),
                                  .presence = Presence::required,
                                  .description = "the number of samples"});
  visit(spec.confidence, SettingInfo{.key = "confidence", .lower = 0.5, .upper = 0.9999, .description = "of the probability intervals"});
  visit(spec.histogram_bins, SettingInfo{.key = "histogram_bins", .lower = 2, .upper = 1000, .description = "bins of each histogram"});
};

// A limit (its output among `outputs`, min and max, a name used once: checked after the reading).
struct MonteCarloLimitSettings {
  std::string output;
  std::optional<double> min, max;
  std::optional<std::string> name;
};
constexpr auto kMonteCarloLimitFields = [](MonteCarloLimitSettings& l, auto&& visit) {
  visit(l.output, SettingInfo{.key = "output", .presence = Presence::required, .description = "one of `outputs`"});
  visit(l.min, SettingInfo{.key = "min", .description = "violated when output < min; min, max or both, min <= max"});
  visit(l.max, SettingInfo{.key = "max", .description = "violated when output > max"});
  visit(l.name, SettingInfo{.key = "name", .description = "used once per section; default the requirement, e.g. `min_fail_safe_margin_N >= 50`"});
};

std::vector<KeyRow> MonteCarloKeyRows() {
  std::vector<KeyRow> rows = KeyRows<MonteCarloSpec>(kMonteCarloFields);
  const std::vector<KeyRow> limits = KeyRows<MonteCarloLimitSettings>(kMonteCarloLimitFields, "limits[].");
  rows.insert(rows.end(), limits.begin(), limits.end());
  return rows;
}

}  // namespace

MonteCarloSpec ReadMonteCarloSpec(const TomlContext& c, const ResolvedParameters& params) {
  MonteCarloSpec spec;
  ReadSettings(c, spec, kMonteCarloFields);
  spec.where = c.Where(nullptr) + c.path;
  spec.design = ReadDesignPoint(c, params);
  spec.inputs = ReadUncertainInputs(c);
  if (spec.inputs.Empty())
    throw InputError(c.Where(nullptr) + c.path + ": no uncertain inputs; give diaphragm_fit = \"SUMMARY.json\" and/or tolerances = [...]");
  ReadCaseOutputs(c, spec);
  if (const toml::array* limits = ArrayOf(c, "limits")) {
    for (std::size_t k = 0; k < limits->size(); ++k) {
      const TomlContext l = ElementTable(c, "limits", *limits, k);
      MonteCarloLimitSettings read;
      ReadSettings(l, read, kMonteCarloLimitFields);
      MonteCarloLimit limit;
      limit.output = read.output;
      if (!spec.Find(limit.output))
        throw InputError(l.Where(l.table.get("output")) + l.Field("output") + ": '" + limit.output + "' is not one of the outputs (" +
                         spec.NameList() + ")");
      limit.min = read.min;
      limit.max = read.max;
      if (!limit.min && !limit.max) throw InputError(l.Where(nullptr) + l.path + ": expected min, max or both");
      if (limit.min && limit.max && !(*limit.min <= *limit.max))
        throw InputError(l.Where(l.table.get("max")) + l.Field("max") + ": " + FormatNumber(*limit.max) + " must not be less than min = " +
                         FormatNumber(*limit.min));
      limit.name = read.name.value_or(LimitText(limit));
      for (const auto& other : spec.limits)
        if (other.name == limit.name) throw InputError(l.Where(l.table.get("name")) + l.Field("name") + ": '" + limit.name + "' is used twice");
      spec.limits.push_back(limit);
    }
  }
  std::vector<std::string> varied;  // a fit's uncertainty varies the diaphragm
  if (!spec.inputs.fits.empty()) varied.push_back("diaphragm.");
  for (const auto& tolerance : spec.inputs.tolerances) varied.push_back(tolerance.target.parameter);
  CheckCaseOutputsAt(c, spec, spec.design.params, varied);
  return spec;
}

std::unique_ptr<engine::CaseSection> MakeMonteCarloCases(const MonteCarloSpec& spec) { return std::make_unique<MonteCarloCases>(spec); }

namespace {

// The index of limit `limit`'s output among spec.outputs (the reader checked it is one).
std::size_t LimitOutputIndex(const MonteCarloSpec& spec, std::size_t limit) {
  for (std::size_t k = 0; k < spec.outputs.size(); ++k)
    if (spec.outputs[k].name == spec.limits[limit].output) return k;
  return spec.outputs.size();
}

bool ViolatesBounds(const MonteCarloLimit& l, double v) { return (l.min && !(v >= *l.min)) || (l.max && !(v <= *l.max)); }

// What the products need of a section's records, as numbers: per output the done cases'
// values in record order (8 bytes a case an output), the counts, the first failures.
struct MonteCarloColumns {
  std::int64_t cases = 0, failed = 0;
  std::vector<std::vector<double>> values;  ///< [output][k-th done case]
  std::vector<std::pair<std::int64_t, std::string>> first_failures;  ///< id and error, the first 10
};

constexpr std::size_t kFirstFailures = 10;

void AddRecord(const MonteCarloSpec& spec, const engine::CaseRecord& record, MonteCarloColumns& columns) {
  ++columns.cases;
  if (!Usable(spec, record)) {
    ++columns.failed;
    if (columns.first_failures.size() < kFirstFailures) columns.first_failures.emplace_back(record.id, record.error);
    return;
  }
  for (std::size_t k = 0; k < spec.outputs.size(); ++k) columns.values[k].push_back(record.outputs[k]);
}

MonteCarloColumns ReadColumns(const MonteCarloSpec& spec, const engine::RecordStream& records) {
  MonteCarloColumns columns;
  columns.values.resize(spec.outputs.size());
  records.ForEach([&](const engine::CaseRecord& record) { AddRecord(spec, record, columns); });
  return columns;
}

// Violations of limit l among the first n done cases.
std::int64_t Violations(const MonteCarloSpec& spec, const MonteCarloColumns& columns, std::size_t l, std::size_t n) {
  const std::size_t k = LimitOutputIndex(spec, l);
  if (k == spec.outputs.size()) return 0;
  std::int64_t events = 0;
  for (std::size_t i = 0; i < n; ++i) events += ViolatesBounds(spec.limits[l], columns.values[k][i]) ? 1 : 0;
  return events;
}

MonteCarloResults ResultsOf(const MonteCarloSpec& spec, const MonteCarloColumns& columns) {
  MonteCarloResults r;
  r.cases = columns.cases;
  r.failed = columns.failed;
  r.done = columns.cases - columns.failed;
  for (const auto& v : columns.values) r.outputs.push_back(montecarlo::ComputeSampleStatistics(v));
  for (std::size_t l = 0; l < spec.limits.size(); ++l) {
    const std::int64_t violations = Violations(spec, columns, l, static_cast<std::size_t>(r.done));
    if (r.done > 0) r.limits.push_back(montecarlo::EstimateProbability(violations, r.done, spec.confidence));
    if (r.cases > 0) r.limits_if_failed_violate.push_back(montecarlo::EstimateProbability(violations + r.failed, r.cases, spec.confidence));
  }
  return r;
}

}  // namespace

bool ViolatesLimit(const MonteCarloSpec& spec, std::size_t limit, const std::vector<double>& outputs) {
  const std::size_t k = LimitOutputIndex(spec, limit);
  return k < spec.outputs.size() && ViolatesBounds(spec.limits[limit], outputs[k]);
}

MonteCarloResults ComputeMonteCarloResults(const MonteCarloSpec& spec, const std::vector<engine::CaseRecord>& records) {
  MonteCarloColumns columns;
  columns.values.resize(spec.outputs.size());
  for (const auto& record : records) AddRecord(spec, record, columns);
  return ResultsOf(spec, columns);
}

Json WriteMonteCarloProducts(const MonteCarloSpec& spec, const std::vector<engine::CaseRecord>& records_by_id, const OutputDirectory& out,
                             const std::string& folder) {
  return WriteMonteCarloProducts(spec, engine::RecordsInMemory(records_by_id), out, folder);
}

Json WriteMonteCarloProducts(const MonteCarloSpec& spec, const engine::RecordStream& records, const OutputDirectory& out,
                             const std::string& folder, std::int64_t max_cases_csv_rows) {
  const std::string prefix = folder.empty() ? "" : folder + "/";
  const std::size_t outputs = spec.outputs.size();
  const std::vector<std::string> input_columns = spec.inputs.Columns();
  const std::string title = spec.title.empty() ? spec.name : spec.title;

  // One pass for the numbers, and for cases.csv a second one that streams the rows to the file.
  const MonteCarloColumns numbers = ReadColumns(spec, records);
  const std::vector<std::string> output_columns = spec.Names();
  const bool cases_csv = numbers.cases <= max_cases_csv_rows;
  if (cases_csv)
    out.WriteWith(prefix + "cases.csv", [&](std::ostream& csv) {
      WriteCasesCsvHeader(csv, input_columns, output_columns);
      records.ForEach([&](const engine::CaseRecord& r) { WriteCasesCsvRow(csv, input_columns.size(), outputs, r); });
    });
  else
    out.Write(prefix + kCasesCsvExportFile,
              CasesCsvExportNote(folder, numbers.cases, max_cases_csv_rows, input_columns, output_columns));
  const MonteCarloResults results = ResultsOf(spec, numbers);

  // The nominal design (the fits' means, no tolerance): its outputs for reference.
  Json nominal = Json::object();
  std::vector<double> nominal_values(outputs, std::nan(""));
  try {
    std::vector<double> centre;  // the fits' means and the tolerated parameters' nominal values
    for (const auto& fit : spec.inputs.fits) centre.insert(centre.end(), fit.mean.data(), fit.mean.data() + fit.mean.size());
    for (const auto& t : spec.inputs.tolerances) centre.push_back(TargetValue(t.target, spec.design.params));
    nominal_values = CaseOutputEvaluator(static_cast<const CaseOutputSpec&>(spec)).Evaluate(ApplySampleValues(spec.inputs, spec.design.params, centre));
    for (std::size_t k = 0; k < outputs; ++k) nominal[spec.outputs[k].name] = nominal_values[k];
  } catch (const std::exception& error) {
    nominal = {{"error", error.what()}};
  }

  // statistics.csv
  std::ostringstream table;
  table << "output,cases,mean,mean_standard_error,standard_deviation,standard_deviation_standard_error,min";
  for (double p : montecarlo::kReportedQuantiles) {
    const std::string q = "q" + FormatNumber(p * 100.0);
    table << ',' << q << ',' << q << "_standard_error";
  }
  table << ",max,nominal\n";
  Json statistics = Json::object();
  for (std::size_t k = 0; k < outputs; ++k) {
    const auto& s = results.outputs[k];
    table << spec.outputs[k].name << ',' << s.count;
    Json quantiles = Json::array();
    if (s.count > 0) {
      table << ',' << Cell(s.mean) << ',' << Cell(s.mean_standard_error) << ',' << Cell(s.standard_deviation) << ','
            << Cell(s.standard_deviation_standard_error) << ',' << Cell(s.min);
      for (const auto& q : s.quantiles) {
        table << ',' << Cell(q.value) << ',' << Cell(q.standard_error);
        quantiles.push_back({{"probability", q.probability}, {"value", q.value}, {"standard_error", q.standard_error}});
      }
      table << ',' << Cell(s.max);
    } else {
      table << ",,,,,";
      for (std::size_t q = 0; q < std::size(montecarlo::kReportedQuantiles); ++q) table << ",,";
      table << ',';
    }
    table << ',' << Cell(nominal_values[k]) << '\n';
    statistics[spec.outputs[k].name] =
        s.count == 0 ? Json{{"count", 0}}
                     : Json{{"count", s.count},
                            {"mean", s.mean},
                            {"mean_standard_error", s.mean_standard_error},
                            {"standard_deviation", s.standard_deviation},
                            {"standard_deviation_standard_error", s.standard_deviation_standard_error},
                            {"min", s.min},
                            {"max", s.max},
                            {"quantiles", quantiles}};
  }
  out.Write(prefix + "statistics.csv", table.str());

  // limits.csv
  std::ostringstream limits_csv;
  limits_csv << "limit,output,min,max,violations,cases,probability_1,standard_error_1,clopper_pearson_lower_1,clopper_pearson_upper_1,"
                "wilson_lower_1,wilson_upper_1,failed_cases,probability_if_failed_violate_1\n";
  Json limits = Json::array();
  for (std::size_t l = 0; l < spec.limits.size(); ++l) {
    const auto& limit = spec.limits[l];
    limits_csv << CsvQuotedLine(limit.name) << ',' << limit.output << ',' << (limit.min ? FormatNumber(*limit.min) : "") << ','
               << (limit.max ? FormatNumber(*limit.max) : "");
    Json j = {{"name", limit.name}, {"output", limit.output}, {"requirement", LimitText(limit)}};
    if (l < results.limits.size()) {
      const auto& e = results.limits[l];
      limits_csv << ',' << e.events << ',' << e.trials << ',' << Cell(e.probability) << ',' << Cell(e.standard_error) << ','
                 << Cell(e.clopper_pearson_lower) << ',' << Cell(e.clopper_pearson_upper) << ',' << Cell(e.wilson_lower) << ','
                 << Cell(e.wilson_upper);
      j["violation"] = ProbabilityJson(e, spec.confidence);
    } else {
      limits_csv << ",0,0,,,,,,";
      j["violation"] = nullptr;
    }
    limits_csv << ',' << results.failed << ','
               << (l < results.limits_if_failed_violate.size() ? Cell(results.limits_if_failed_violate[l].probability) : "") << '\n';
    if (l < results.limits_if_failed_violate.size())
      j["if_failed_cases_violate"] = ProbabilityJson(results.limits_if_failed_violate[l], spec.confidence);
    if (std::isfinite(nominal_values[0])) j["nominal_violates"] = ViolatesLimit(spec, l, nominal_values);
    limits.push_back(j);
  }
  out.Write(prefix + "limits.csv", limits_csv.str());

  // Values per output over the done cases, in id order.
  const std::vector<std::vector<double>>& values = numbers.values;

  // histograms.csv: long form, one row per (output, bin).
  std::ostringstream histograms;
  histograms << "output_index,output,bin_from,bin_centre,bin_to,count,density_per_unit\n";
  for (std::size_t k = 0; k < outputs; ++k) {
    const montecarlo::Histogram h = montecarlo::MakeHistogram(values[k], spec.histogram_bins);
    for (std::size_t b = 0; b < h.counts.size() && !values[k].empty(); ++b) {
      const double from = h.from + double(b) * h.width;
      histograms << k << ',' << spec.outputs[k].name << ',' << FormatNumber(from) << ',' << FormatNumber(from + 0.5 * h.width) << ','
                 << FormatNumber(from + h.width) << ',' << h.counts[b] << ','
                 << FormatNumber(double(h.counts[b]) / (double(values[k].size()) * h.width)) << '\n';
    }
  }
  out.Write(prefix + "histograms.csv", histograms.str());

  // cdf.csv: long form, the empirical CDF F(y_(i)) = i / n at every order statistic, or at
  // 1001 of them spread evenly over the ranks (first and last included) when n > 1001, so
  // that the file and the SVG stay small.
  std::ostringstream cdf;
  cdf << "output_index,output,value,cumulative_probability_1\n";
  constexpr std::size_t kCdfPoints = 1001;
  for (std::size_t k = 0; k < outputs; ++k) {
    std::vector<double> sorted = values[k];
    std::sort(sorted.begin(), sorted.end());
    const std::size_t n = sorted.size(), shown = std::min(n, kCdfPoints);
    for (std::size_t j = 0; j < shown; ++j) {
      const std::size_t i = shown == n ? j : static_cast<std::size_t>(std::llround(double(j) * double(n - 1) / double(shown - 1)));
      cdf << k << ',' << spec.outputs[k].name << ',' << FormatNumber(sorted[i]) << ',' << FormatNumber(double(i + 1) / double(n)) << '\n';
    }
  }
  out.Write(prefix + "cdf.csv", cdf.str());

  // convergence.csv: the estimates on the first N done cases (in id order).
  const auto sizes = montecarlo::ConvergenceSizes(results.done);
  std::ostringstream convergence;
  convergence << "samples";
  for (const auto& o : spec.outputs) convergence << ',' << o.name << ".mean," << o.name << ".mean_lower," << o.name << ".mean_upper";
  for (std::size_t l = 0; l < spec.limits.size(); ++l)
    convergence << ",limit" << l + 1 << ".probability_1,limit" << l + 1 << ".lower_1,limit" << l + 1 << ".upper_1";
  convergence << '\n';
  for (std::int64_t n : sizes) {
    convergence << n;
    for (std::size_t k = 0; k < outputs; ++k) {
      const auto s = montecarlo::ComputeSampleStatistics(std::span<const double>(values[k].data(), static_cast<std::size_t>(n)), {});
      convergence << ',' << Cell(s.mean) << ',' << Cell(s.mean - 2.0 * s.mean_standard_error) << ',' << Cell(s.mean + 2.0 * s.mean_standard_error);
    }
    for (std::size_t l = 0; l < spec.limits.size(); ++l) {
      const std::int64_t events = Violations(spec, numbers, l, static_cast<std::size_t>(n));
      const auto e = montecarlo::EstimateProbability(events, n, spec.confidence);
      convergence << ',' << Cell(e.probability) << ',' << Cell(e.clopper_pearson_lower) << ',' << Cell(e.clopper_pearson_upper);
    }
    convergence << '\n';
  }
  out.Write(prefix + "convergence.csv", convergence.str());

  // Plots.
  const auto [rows, columns] = PanelLayout(outputs);
  std::ostringstream histogram_plot, cdf_plot;
  histogram_plot << "set termoption noenhanced\nset multiplot layout " << rows << "," << columns << " rowsfirst title "
                 << GnuplotQuote(title + ": histograms of " + std::to_string(results.done) + " samples (dashed: limits, dotted: nominal)") << "\n";
  cdf_plot << "set termoption noenhanced\nset multiplot layout " << rows << "," << columns << " rowsfirst title "
           << GnuplotQuote(title + ": empirical CDFs of " + std::to_string(results.done) + " samples (dashed: limits)") << "\n";
  for (std::size_t k = 0; k < outputs; ++k) {
    const std::string nominal_arrow =
        std::isfinite(nominal_values[k]) ? "set arrow from " + FormatNumber(nominal_values[k]) + ", graph 0 to " + FormatNumber(nominal_values[k]) +
                                               ", graph 1 nohead front dt 3 lw 2 lc rgb '#2ca02c'\n"
                                         : std::string();
    histogram_plot << LimitArrows(spec, k) << nominal_arrow << "set xlabel " << GnuplotQuote(spec.outputs[k].name) << "\n"
                   << "plot 'histograms.csv' skip 1 using ($1 == " << k << " ? $4 : 1/0):7:($5 - $3) with boxes fs solid 0.5 lc rgb '#1f77b4' notitle\n";
    cdf_plot << LimitArrows(spec, k) << "set xlabel " << GnuplotQuote(spec.outputs[k].name) << "\n"
             << "plot 'cdf.csv' skip 1 using ($1 == " << k << " ? $3 : 1/0):4 with steps lw 2 lc rgb '#1f77b4' notitle\n";
  }
  histogram_plot << "unset multiplot\n";
  cdf_plot << "unset multiplot\n";
  const int width = std::max(900, 450 * columns), height = std::max(650, 330 * rows);
  out.Write(prefix + "histograms.gp", "# Histograms of each output over the done samples; data: histograms.csv. Rerun: gnuplot histograms.gp\n"
                                      "set datafile separator ','\nset key off\nset ylabel 'density [1/unit]'\nset tics font ',8'\n"
                                      "set style fill solid 0.5\n" +
                                          GnuplotPngAndSvg("histograms", histogram_plot.str(), width, height));
  out.RunGnuplot(prefix + "histograms.gp");
  out.Write(prefix + "cdf.gp", "# Empirical CDF of each output; data: cdf.csv. Rerun: gnuplot cdf.gp\n"
                               "set datafile separator ','\nset key off\nset ylabel 'F [1]'\nset yrange [0:1]\nset tics font ',8'\n" +
                                   GnuplotPngAndSvg("cdf", cdf_plot.str(), width, height));
  out.RunGnuplot(prefix + "cdf.gp");

  const std::size_t panels = outputs + spec.limits.size();
  const auto [c_rows, c_columns] = PanelLayout(panels);
  std::ostringstream convergence_plot;
  convergence_plot << "set termoption noenhanced\nset multiplot layout " << c_rows << "," << c_columns << " rowsfirst title "
                   << GnuplotQuote(title + ": estimates on the first N samples (band: mean ± 2 se; Clopper-Pearson " +
                                   FormatNumber(spec.confidence * 100.0) + " % for probabilities)")
                   << "\n";
  for (std::size_t k = 0; k < outputs; ++k)
    convergence_plot << "set title " << GnuplotQuote("mean of " + spec.outputs[k].name) << "\nplot 'convergence.csv' skip 1 using 1:"
                     << 3 + 3 * k << ":" << 4 + 3 * k << " with filledcurves fs transparent solid 0.3 lc rgb '#1f77b4' notitle, '' skip 1 using 1:"
                     << 2 + 3 * k << " with linespoints pt 7 ps 0.5 lc rgb '#1f77b4' notitle\n";
  for (std::size_t l = 0; l < spec.limits.size(); ++l) {
    const std::size_t base = 2 + 3 * outputs + 3 * l;
    convergence_plot << "set title " << GnuplotQuote("P(violate " + spec.limits[l].name + ")") << "\nplot 'convergence.csv' skip 1 using 1:"
                     << base + 1 << ":" << base + 2 << " with filledcurves fs transparent solid 0.3 lc rgb '#d62728' notitle, '' skip 1 using 1:"
                     << base << " with linespoints pt 7 ps 0.5 lc rgb '#d62728' notitle\n";
  }
  convergence_plot << "unset multiplot\n";
  out.Write(prefix + "convergence.gp", "# Convergence of the estimates with the number of samples N; data: convergence.csv.\n"
                                       "# Rerun: gnuplot convergence.gp\nset datafile separator ','\nset key off\nset logscale x 2\n"
                                       "set autoscale xfix\nset xlabel 'samples N'\nset tics font ',8'\nset title font ',10'\n" +
                                           GnuplotPngAndSvg("convergence", convergence_plot.str(), std::max(900, 450 * c_columns),
                                                            std::max(650, 330 * c_rows)));
  out.RunGnuplot(prefix + "convergence.gp");

  // summary.json
  Json failures = Json::array();
  for (const auto& [id, error] : numbers.first_failures) failures.push_back({{"case_id", id}, {"error", error}});
  std::vector<std::string> files;
  for (const char* f : {cases_csv ? "cases.csv" : kCasesCsvExportFile, "statistics.csv", "limits.csv", "histograms.csv", "histograms.gp", "histograms.png", "histograms.svg",
                        "cdf.csv", "cdf.gp", "cdf.png", "cdf.svg", "convergence.csv", "convergence.gp", "convergence.png", "convergence.svg",
                        "summary.json"})
    files.push_back(prefix + f);
  Json summary = {{"kind", "montecarlo"}, {"name", spec.name}, {"title", spec.title}, {"clutchopt_version", kVersion}};
  summary["spec"] = SpecJson(spec);
  summary["counts"] = {{"cases", results.cases}, {"done", results.done}, {"failed", results.failed}};
  summary["nominal"] = nominal;
  summary["statistics"] = statistics;
  summary["limits"] = limits;
  summary["first_failures"] = failures;
  if (!cases_csv)
    summary["cases_csv"] = {{"written", false},
                            {"reason", "more than " + std::to_string(max_cases_csv_rows) + " cases: the cases are in the study's cases.sqlite"},
                            {"export", prefix + kCasesCsvExportFile}};
  summary["files"] = files;
  out.Write(prefix + "summary.json", summary.dump(2) + "\n");
  return summary;
}

SectionWork EstimateMonteCarloWork(const MonteCarloSpec& spec) {
  return CasesWork(static_cast<double>(spec.samples), CaseOutputWork(spec));
}

StudySectionKind MonteCarloSectionKind() {
  // The products need no parameters; one writer takes the records in memory and streamed.
  const auto write_products = [](const MonteCarloSpec& spec, const ResolvedParameters&, const auto& records,
                                 const OutputDirectory& out, const std::string& folder) {
    return WriteMonteCarloProducts(spec, records, out, folder);
  };
  return ManyCaseKind<MonteCarloSpec>{
      .read = ReadMonteCarloSpec,
      .make_cases = [](const MonteCarloSpec& spec, const ResolvedParameters&) { return MakeMonteCarloCases(spec); },
      .write_products = write_products,
      .keys = MonteCarloKeyRows,
      .write_streamed_products = write_products,
      .estimate = EstimateMonteCarloWork};
}

}  // namespace clutchopt
