#include "studies/kinds/fit_section.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "studies/io/gnuplot_script.hpp"
#include "studies/io/input_error.hpp"
#include "studies/io/input_files.hpp"
#include "studies/io/key_table.hpp"
#include "studies/io/parameter_file.hpp"
#include "studies/io/setting_fields.hpp"
#include "studies/io/summary_file.hpp"
#include "studies/io/text.hpp"
#include "studies/io/version.hpp"

namespace clutchopt {
namespace {

// NaN and infinities become null in JSON (nlohmann does so too); keep it explicit.
Json Number(double value) { return std::isfinite(value) ? Json(value) : Json(nullptr); }

Json ParametersJson(const fit::FitResult& fit) {
  Json parameters = Json::array();
  for (const auto& p : fit.parameters)
    parameters.push_back({{"name", p.name},
                          {"unit", p.unit},
                          {"value", Number(p.value)},
                          {"standard_error", Number(p.standard_error)},
                          {"ci95_lower", Number(p.lower_95)},
                          {"ci95_upper", Number(p.upper_95)},
                          {"at_bound", p.at_bound},
                          {"description", p.description}});
  return parameters;
}

Json FitJson(const fit::FitResult& fit) {
  Json fixed = Json::array();
  for (const auto& q : fit.fixed) fixed.push_back({{"name", q.name}, {"unit", q.unit}, {"value", q.value}, {"description", q.description}});
  Json covariance = Json::array();
  for (Eigen::Index i = 0; i < fit.covariance.rows(); ++i) {
    Json row = Json::array();
    for (Eigen::Index j = 0; j < fit.covariance.cols(); ++j) row.push_back(Number(fit.covariance(i, j)));
    covariance.push_back(row);
  }
  Json names = Json::array();
  for (const auto& p : fit.parameters) names.push_back(p.name);
  Json downward = Json::array();
  for (const auto& r : fit.downward_regions)
    downward.push_back({{"from_m", r.from_m}, {"to_m", r.to_m}, {"from_mm", r.from_m * 1e3}, {"to_mm", r.to_m * 1e3},
                        {"force_from_N", r.force_from_N}, {"force_to_N", r.force_to_N}});
  Json model = Json::object();
  for (const auto& [key, value] : fit.model_diaphragm) model[key] = Number(value);
  return {{"form", fit.form},
          {"description", fit.description},
          {"status", fit.converged ? "converged" : fit.worse_than_mean ? "worse than the mean" : "not converged"},
          {"solver", fit.solver},
          {"solver_report", fit.status},
          {"iterations", fit.iterations},
          {"loss", fit.loss},
          {"points", fit.points},
          {"free_parameters", fit.free_parameters},
          {"degrees_of_freedom", fit.points - fit.free_parameters},
          {"parameters", ParametersJson(fit)},
          {"fixed_quantities", fixed},
          {"covariance", {{"parameters", names}, {"matrix", covariance}, {"available", fit.covariance_available}}},
          {"rss_N2", Number(fit.rss)},
          {"rmse_N", Number(fit.rmse)},
          {"r_squared", Number(fit.r_squared)},
          {"residual_scale_N", Number(fit.residual_scale_N)},
          {"log_likelihood", Number(fit.log_likelihood)},
          {"aic", Number(fit.aic)},
          {"bic", Number(fit.bic)},
          {"t_quantile_95", Number(fit.t_quantile_95)},
          {"condition_number", Number(fit.condition_number)},
          {"raw_monomial_condition_number", Number(fit.raw_monomial_condition_number)},
          {"travel_range_m", {fit.travel_min_m, fit.travel_max_m}},
          {"downward_regions", downward},
          {"model_diaphragm", model},
          {"warnings", fit.warnings}};
}

std::string BranchName(fit::Branch branch) { return branch == fit::Branch::kLoading ? "loading" : "unloading"; }

void WriteCurve(const fit::FitResult& fit, const OutputDirectory& out, const std::string& prefix) {
  std::ostringstream csv;
  csv << "travel_m,travel_mm,force_N,standard_error_N,band95_lower_N,band95_upper_N,slope_N_per_m\n";
  constexpr int kPoints = 401;
  for (int i = 0; i < kPoints; ++i) {
    const double travel = fit.travel_min_m + (fit.travel_max_m - fit.travel_min_m) * i / (kPoints - 1);
    const fit::Prediction p = fit.Predict(travel);
    const double half = fit.t_quantile_95 * p.standard_error_N;
    csv << FormatNumber(travel) << ',' << FormatNumber(travel * 1e3) << ',' << FormatNumber(p.force_N) << ','
        << FormatNumber(p.standard_error_N) << ',' << FormatNumber(p.force_N - half) << ',' << FormatNumber(p.force_N + half) << ','
        << FormatNumber(p.slope_N_per_m) << '\n';
  }
  out.Write(prefix + "curve.csv", csv.str());
}

// FormatNumber's text ("%.15g", or "%.17g" when that does not read back) by std::to_chars
// (the same digits; printf and strtod per cell made a 1e6-point points.csv take ~10 s),
// appended to `text`.
void AppendNumber(std::string& text, double value) {
  char buffer[40];
  auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, 15);
  double back = 0.0;
  const auto read = std::from_chars(buffer, end, back);
  if (error != std::errc() || read.ec != std::errc() || back != value) {
    if (!std::isfinite(value)) {
      text += FormatNumber(value);
      return;
    }
    end = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, 17).ptr;
  }
  text.append(buffer, end);
}

// Every row of the file with the fit's force and residual (computed here from the fitted
// curve: FitResult keeps no per-point arrays); `fitted_data` are the points the fit used.
void WritePoints(const fit::ForceTravelData& all, const fit::ForceTravelData& fitted_data, const fit::FitResult& fit, const OutputDirectory& out,
                 const std::string& prefix) {
  // Which source lines the fit used (lines are positive and at most the file's length).
  long last_line = 0;
  for (long line : all.line) last_line = std::max(last_line, line);
  std::vector<unsigned char> fitted(static_cast<std::size_t>(last_line) + 1, 0);
  for (long line : fitted_data.line)
    if (line >= 0 && line <= last_line) fitted[static_cast<std::size_t>(line)] = 1;
  std::string csv = "source_line,branch,in_fit,travel_m,travel_mm,force_N,weight_1,fitted_force_N,residual_N\n";
  csv.reserve(csv.size() + all.size() * 100);
  for (std::size_t i = 0; i < all.size(); ++i) {
    const double model = fit.Force(all.travel_m[i]);
    const bool in_fit = all.line[i] >= 0 && fitted[static_cast<std::size_t>(all.line[i])] != 0;
    csv += std::to_string(all.line[i]);
    csv += ',';
    csv += BranchName(all.branch[i]);
    csv += in_fit ? ",1," : ",0,";
    for (const double value : {all.travel_m[i], all.travel_m[i] * 1e3, all.force_N[i], all.weight[i], model, all.force_N[i] - model}) {
      AppendNumber(csv, value);
      csv += ',';
    }
    csv.back() = '\n';
  }
  out.Write(prefix + "points.csv", csv);
}

// The plot draws at most about this many data points (every k-th row of points.csv); the
// CSV keeps every point. 1e6 points drawn one by one made a 134 MB SVG.
constexpr std::size_t kPlottedPoints = 5000;

// The plot draws rows 0, k, 2k, ... of points.csv: k and how many rows that is.
std::size_t PlotStride(std::size_t rows) { return std::max<std::size_t>(1, (rows + kPlottedPoints - 1) / kPlottedPoints); }
std::size_t PlottedRows(std::size_t rows) { return (rows + PlotStride(rows) - 1) / PlotStride(rows); }

void WritePlot(const FitSpec& spec, const fit::FitResult& fit, std::size_t rows, const OutputDirectory& out, const std::string& prefix) {
  const std::size_t stride = PlotStride(rows);
  const std::string every = stride > 1 ? " every " + std::to_string(stride) : "";
  const std::string drawn = stride > 1 ? ", " + std::to_string(PlottedRows(rows)) + " of " + std::to_string(rows) + " points drawn" : "";
  const std::string title = (spec.title.empty() ? spec.name : spec.title) + ": " + fit.description + ", RMSE " +
                            FormatNumber(std::round(fit.rmse * 100) / 100) + " N";
  std::ostringstream plot;
  plot << "set multiplot layout 2,1 title " << GnuplotQuote(title) << " noenhanced\n"
       << "set size 1,0.66\nset origin 0,0.32\nset tmargin 3\nset key bottom right noenhanced\nset grid\n"
       << "set ylabel 'force [N]'\nset format x ''\nunset xlabel\n";
  for (const auto& region : fit.downward_regions)
    plot << "set object rect from " << FormatNumber(region.from_m * 1e3) << ", graph 0 to " << FormatNumber(region.to_m * 1e3)
         << ", graph 1 fc rgb '#f4d6d6' fs solid 0.5 noborder behind\n";
  plot << "plot 'curve.csv' using 2:5:6 with filledcurves fc rgb '#9ecae1' fs solid 0.6 title '95 % confidence band', \\\n"
       << "     'points.csv'" << every << " using 5:($3==0 ? $6 : 1/0) with points pt 6 ps 0.6 lc rgb '#aaaaaa' title 'not fitted (other branch)', \\\n"
       << "     'points.csv'" << every << " using 5:($3==1 ? $6 : 1/0) with points pt 7 ps 0.5 lc rgb '#222222' title 'data (fitted" << drawn << ")', \\\n"
       << "     'curve.csv' using 2:3 with lines lw 2 lc rgb '#d62728' title 'fit'\n"
       << "set size 1,0.32\nset origin 0,0\nset tmargin 1\nset format x '%g'\nset xlabel 'travel [mm]'\nset ylabel 'residual [N]'\nunset key\n"
       << "unset object\nplot 'points.csv'" << every << " using 5:($3==1 ? $9 : 1/0) with impulses lc rgb '#444444', 0 lc rgb '#d62728'\n"
       << "unset multiplot\n";
  const std::string thinning = stride > 1 ? "# Draws one row in " + std::to_string(stride) + " of the " + std::to_string(rows) +
                                                 " rows of points.csv (at most ~" + std::to_string(kPlottedPoints) +
                                                 " points); the CSV keeps every point.\n"
                                           : "";
  const std::string preamble = "# Data, fit, 95 % band and residuals; data: curve.csv, points.csv. Rerun: gnuplot fit.gp\n"
                               "# Shaded travel ranges: the fitted force falls there (downward regions).\n" + thinning +
                               "set datafile separator ','\n";
  out.Write(prefix + "fit.gp", preamble + GnuplotPngAndSvg("fit", plot.str(), 900, 750));
  out.RunGnuplot(prefix + "fit.gp");
}

void WriteComparison(const fit::Comparison& comparison, const OutputDirectory& out, const std::string& prefix) {
  std::ostringstream csv;
  csv << "rank_1,form,description,free_parameters_1,rss_N2,rmse_N,r_squared_1,aic_1,bic_1,delta_aic_1,akaike_weight_1,converged_1,downward_regions_1\n";
  for (std::size_t i = 0; i < comparison.rows.size(); ++i) {
    const auto& r = comparison.rows[i];
    csv << i + 1 << ',' << r.form << ",\"" << r.description << "\"," << r.free_parameters << ',' << FormatNumber(r.rss) << ','
        << FormatNumber(r.rmse) << ',' << FormatNumber(r.r_squared) << ',' << FormatNumber(r.aic) << ',' << FormatNumber(r.bic) << ','
        << FormatNumber(r.delta_aic) << ',' << FormatNumber(r.akaike_weight) << ',' << (r.converged ? 1 : 0) << ',' << r.downward_regions
        << '\n';
  }
  out.Write(prefix + "compare.csv", csv.str());
}

constexpr const char* kFitBranchNames[] = {"loading", "unloading", "all"};   // fit::BranchSelection's order
constexpr const char* kFitFormNames[] = {"poly", "exp-tanh", "almen-laszlo"};  // fit::CurveFormNames()

// The keys of a [[fit]] section, declared once (studies/io/setting_fields.hpp); the numeric
// ones also range the flags of `clutchopt fit`. The defaults are the member initialisers of
// fit::CsvColumns and fit::CurveFormOptions. `data` is read as given and then taken
// relative to the study file; `loss` is parsed by fit::ParseLoss. The cross-field rule
// inner_diameter_m < outer_diameter_m stays after the reading (CheckFitDiameters).
constexpr auto kFitFields = [](FitSpec& spec, auto&& visit) {
  fit::CurveFormOptions& form = spec.options.form;
  visit(spec.name, SettingInfo{.key = "name", .presence = Presence::required, .description = "output sub-folder"});
  visit(spec.title, SettingInfo{.key = "title", .description = "plot title"});
  visit(spec.data_file, SettingInfo{.key = "data", .presence = Presence::required,
                                    .description = "the force-travel CSV, relative to the study file"});
  visit(spec.columns.travel, SettingInfo{.key = "travel_column", .description = "travel column, suffix _m or _mm"});
  visit(spec.columns.force, SettingInfo{.key = "force_column", .description = "force column, suffix _N or _kN"});
  visit(spec.columns.direction, SettingInfo{.key = "direction_column",
                                            .description = "loading/unloading column; otherwise split at the largest travel"});
  visit(spec.columns.weight, SettingInfo{.key = "weight_column", .description = "weight column, each > 0; otherwise all 1"});
  visit(spec.branch, SettingInfo{.key = "branch", .values = kFitBranchNames, .description = "the points fitted"});
  visit(form.form, SettingInfo{.key = "model", .values = kFitFormNames, .description = "the curve form"});
  visit(form.degree, SettingInfo{.key = "degree", .lower = 1, .upper = 10, .description = "poly: the degree"});
  visit(form.intercept, SettingInfo{.key = "intercept", .description = "poly: with a constant term c0"});
  ReadBySection loss;
  visit(loss, BySectionSetting("loss", "string",
                               "`squared` (default), `huber:SCALE_N` or `cauchy:SCALE_N`, SCALE_N a decimal > 0"));
  visit(form.gate_gain_free, SettingInfo{.key = "gate_gain_free", .description = "exp-tanh: fit the gate gain too"});
  visit(form.gate_gain_per_m, SettingInfo{.key = "gate_gain_per_m", .unit = "1/m", .lower = 0.0, .upper = 1e8, .open_lower = true,
                                          .open_upper = true, .description = "exp-tanh: the gate gain (the start value when free)"});
  visit(form.outer_diameter_m, SettingInfo{.key = "outer_diameter_m", .unit = "m", .lower = 0.0, .upper = 2.0, .open_lower = true,
                                           .open_upper = true, .description = "almen-laszlo: outer diameter De"});
  visit(form.inner_diameter_m, SettingInfo{.key = "inner_diameter_m", .unit = "m", .lower = 0.0, .upper = 2.0, .open_lower = true,
                                           .open_upper = true, .description = "almen-laszlo: inner diameter Di, < outer_diameter_m"});
  visit(form.youngs_modulus_Pa, SettingInfo{.key = "youngs_modulus_Pa", .unit = "Pa", .lower = 0.0, .upper = 1e13, .open_lower = true,
                                            .open_upper = true, .description = "almen-laszlo: Young's modulus E"});
  visit(form.poissons_ratio, SettingInfo{.key = "poissons_ratio", .lower = 0.0, .upper = 0.5, .open_lower = true, .open_upper = true,
                                         .description = "almen-laszlo: Poisson's ratio"});
  visit(spec.compare, SettingInfo{.key = "compare", .description = "fit every form and poly degree and select by AIC"});
};

}  // namespace

void CheckFitDiameters(const fit::CurveFormOptions& form, const std::string& message) {
  if (!(form.inner_diameter_m < form.outer_diameter_m)) throw InputError(message + FormatNumber(form.outer_diameter_m) + " m");
}

void CheckFitSetting(const char* key, double value, const std::string& option) {
  CheckOptionSetting<FitSpec>(kFitFields, key, value, option);
}

SettingInfo FitSetting(const char* key) { return FindSetting<FitSpec>(kFitFields, key); }

FitSpec ReadFitSpec(const TomlContext& context) {
  FitSpec spec;
  ReadSettings(context, spec, kFitFields);
  RefuseEmptyPath(spec.data_file, context.Where(context.table.get("data")) + context.Field("data"));
  const std::filesystem::path folder = std::filesystem::path(context.file).parent_path();
  spec.data_file = (folder / spec.data_file).lexically_normal().string();
  RecordInputFile(spec.data_file, context.Where(context.table.get("data")) + context.Field("data"));
  auto where = [&](const char* key) { return context.Where(context.table.get(key)) + context.Field(key) + ": "; };
  try {
    spec.options.loss = fit::ParseLoss(context.String("loss").value_or("squared"));
  } catch (const std::invalid_argument& error) {
    throw InputError(where("loss") + error.what());
  }
  CheckFitDiameters(spec.options.form, where("inner_diameter_m") + FormatNumber(spec.options.form.inner_diameter_m) +
                                            " m must be less than outer_diameter_m = ");
  return spec;
}

namespace {

struct FitData {
  fit::ForceTravelData all;   ///< every row of the file
  fit::ForceTravelData data;  ///< the selected branch
};

// Reads the data file and selects the branch; InputError for an unreadable file, missing
// columns, bad rows or an empty branch.
FitData LoadFitData(const FitSpec& spec) {
  FitData loaded;
  // The path as every reader shows it (quoted and escaped when it holds blanks, quotes or
  // bytes outside printable ASCII); the CSV reader's messages begin with it.
  const std::string shown = PathInMessage(spec.data_file);
  try {
    loaded.all = fit::ParseForceTravelCsv(spec.data_text ? *spec.data_text : ReadInputFile(spec.data_file, kMaxDataFileBytes),
                                          shown, spec.columns);
    loaded.data = fit::SelectBranch(loaded.all, spec.branch);
  } catch (const fit::DataError& error) {
    throw InputError(error.what());
  } catch (const std::invalid_argument& error) {
    throw InputError(shown + ": " + error.what());
  }
  if (loaded.data.size() == 0)
    throw InputError(shown + ": branch " + fit::ToString(spec.branch) + ": no points on this branch; expected loading, unloading or all");
  return loaded;
}

}  // namespace

// The data read, and what the fit refuses of them before fitting (fit::CheckFitInputs: points
// out of range, forces that do not vary, too few points for the form), as ComputeFit words it.
void CheckFitData(const FitSpec& spec) {
  const FitData loaded = LoadFitData(spec);
  try {
    fit::CheckFitInputs(loaded.data, spec.options, spec.compare);
  } catch (const fit::DataError& error) {
    throw InputError(error.what());
  } catch (const std::invalid_argument& error) {
    throw InputError(PathInMessage(spec.data_file) + ": " + error.what());
  }
}

FitComputation ComputeFit(const FitSpec& spec) {
  FitData loaded = LoadFitData(spec);
  FitComputation computed{std::move(loaded.all), std::move(loaded.data), {}, {}};
  try {
    if (spec.compare) {
      computed.comparison = fit::CompareForms(computed.data, spec.options);
      computed.result = computed.comparison.fits[computed.comparison.best_aic];
    } else {
      computed.result = fit::FitCurve(computed.data, spec.options);
    }
  } catch (const fit::DataError& error) {
    throw InputError(error.what());
  } catch (const std::invalid_argument& error) {
    throw InputError(PathInMessage(spec.data_file) + ": " + error.what());
  }
  return computed;
}

Json FitSummary(const FitSpec& spec, const FitComputation& computed) {
  const fit::ForceTravelData& all = computed.all;
  const fit::ForceTravelData& data = computed.data;
  const fit::Comparison& comparison = computed.comparison;
  Json summary = {{"kind", "fit"},
                  {"name", spec.name},
                  {"title", spec.title},
                  {"clutchopt_version", kVersion},
                  {"inputs",
                   {{"data_file", spec.data_file},
                    {"travel_column", spec.columns.travel},
                    {"force_column", spec.columns.force},
                    {"direction_column", spec.columns.direction},
                    {"weight_column", spec.columns.weight},
                    {"branch", fit::ToString(spec.branch)},
                    {"points_in_file", all.size()},
                    {"points_fitted", data.size()},
                    {"points_not_fitted", all.size() - data.size()},
                    {"model", spec.compare ? "compare" : spec.options.form.form},
                    {"degree", spec.options.form.degree},
                    {"intercept", spec.options.form.intercept},
                    {"loss", spec.options.loss.ToString()},
                    {"gate_gain_free", spec.options.form.gate_gain_free},
                    {"gate_gain_per_m", spec.options.form.gate_gain_per_m}}}};
  summary.update(FitJson(computed.result));
  if (data.size() < all.size())
    summary["warnings"].push_back("fitted " + std::to_string(data.size()) + " of the " + std::to_string(all.size()) + " points (branch " +
                                  fit::ToString(spec.branch) + "); the other " + std::to_string(all.size() - data.size()) +
                                  " are on the other branch and not fitted (--branch all fits every point)");
  if (spec.compare) {
    Json rows = Json::array();
    for (const auto& r : comparison.rows)
      rows.push_back({{"form", r.form}, {"description", r.description}, {"free_parameters", r.free_parameters}, {"rss_N2", Number(r.rss)},
                      {"rmse_N", Number(r.rmse)}, {"r_squared", Number(r.r_squared)}, {"aic", Number(r.aic)}, {"bic", Number(r.bic)},
                      {"delta_aic", Number(r.delta_aic)}, {"akaike_weight", Number(r.akaike_weight)}, {"converged", r.converged},
                      {"downward_regions", r.downward_regions}});
    summary["comparison"] = {{"selected_by", "lowest AIC"},
                             {"best_aic", comparison.rows[comparison.best_aic].description},
                             {"best_bic", comparison.rows[comparison.best_bic].description},
                             {"rows", rows},
                             {"notes", comparison.notes}};
  }
  return summary;
}

Json RunFit(const FitSpec& spec, const OutputDirectory& out, const std::string& prefix) {
  const FitComputation computed = ComputeFit(spec);
  const fit::ForceTravelData& all = computed.all;
  WriteCurve(computed.result, out, prefix);
  WritePoints(all, computed.data, computed.result, out, prefix);
  Json summary = FitSummary(spec, computed);
  Json files = {prefix + "summary.json", prefix + "curve.csv", prefix + "points.csv", prefix + "fit.gp", prefix + "fit.png", prefix + "fit.svg"};
  if (spec.compare) {
    WriteComparison(computed.comparison, out, prefix);
    files.push_back(prefix + "compare.csv");
  }
  summary["files"] = files;
  summary["plot"] = {{"points_drawn", PlottedRows(all.size())},
                     {"points_in_file", all.size()},
                     {"every", PlotStride(all.size())},
                     {"note", "fit.png and fit.svg draw every k-th row of points.csv (at most ~" + std::to_string(kPlottedPoints) +
                                  " points); points.csv keeps every point"}};
  out.Write(prefix + "summary.json", summary.dump(2) + "\n");
  WritePlot(spec, computed.result, all.size(), out, prefix);
  return summary;
}

namespace {

// A data file that cannot be read or parsed is named with the study line of `data`.
void CheckFitSection(const TomlContext& section, const ResolvedParameters&) {
  const FitSpec spec = ReadFitSpec(section);
  try {
    CheckFitData(spec);
  } catch (const InputError& error) {
    throw InputError(section.Where(section.table.get("data")) + section.Field("data") + ": " + error.what());
  }
}

Json RunFitSection(const TomlContext& section, const ResolvedParameters&, const OutputDirectory& out,
                   const std::string& folder) {
  return RunFit(ReadFitSpec(section), out, folder + "/");
}

}  // namespace

SectionWork EstimateFitWork(const FitSpec& spec) {
  std::error_code error;
  const double bytes =
      spec.data_text ? static_cast<double>(spec.data_text->size()) : static_cast<double>(std::filesystem::file_size(spec.data_file, error));
  const double rows = error ? 0.0 : std::ceil(bytes / 8.0);
  const double forms = spec.compare ? kComparedForms : 1.0;
  return {rows * forms * kFitPassesPerForm, FormatWorkCount(rows) + " rows (bytes / 8) x " + FormatWorkCount(forms) + " form(s) x " +
                                                FormatWorkCount(kFitPassesPerForm) + " passes"};
}

namespace {

std::vector<KeyRow> FitKeyRows() { return KeyRows<FitSpec>(kFitFields); }

}  // namespace

StudySectionKind FitSectionKind() {
  return SingleRunKind{.check = CheckFitSection,
                       .run = RunFitSection,
                       .keys = FitKeyRows,
                       .estimate = EstimateOfSpec<ReadFitSpec, EstimateFitWork>};
}

}  // namespace clutchopt
