// `clutchopt fit DATA.csv`: fit a diaphragm force-travel curve with uncertainty.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "studies/cli/cli_options.hpp"
#include "studies/cli/commands.hpp"
#include "studies/cli/decimal_options.hpp"
#include "studies/kinds/fit_section.hpp"
#include "studies/io/input_error.hpp"
#include "studies/io/json.hpp"
#include "studies/study_runner.hpp"
#include "studies/io/text.hpp"

namespace clutchopt {

void RegisterFitCommand(CLI::App& app) {
  auto* command = app.add_subcommand("fit", "fit a diaphragm force-travel curve (eqs. 15, 16 or Almen-Laszlo) with uncertainty");
  struct Options {
    std::string data, out, model = "poly", loss = "squared", branch = "loading", title;
    std::string x = "travel_mm", y = "force_N", direction, weight;
    int degree = 5;
    bool intercept = false, gate_gain_free = false, compare = false;
    double gate_gain = 1e5, outer_diameter = 0.200, inner_diameter = 0.150, youngs_modulus = 206e9, poissons_ratio = 0.3;
  };
  auto o = std::make_shared<Options>();
  command->add_option("data", o->data, "CSV file with a header line (lines starting with # are comments)")->required();
  command->add_option("--x", o->x, "travel column; unit from its suffix: _m or _mm")
      ->capture_default_str()
      ->check(kUtf8Text);
  command->add_option("--y", o->y, "force column; unit from its suffix: _N or _kN")
      ->capture_default_str()
      ->check(kUtf8Text);
  command
      ->add_option("--direction", o->direction,
                   "direction column (loading/unloading, up/down, +1/-1); "
                   "default: loading up to the largest travel, unloading after")
      ->check(kUtf8Text);
  command->add_option("--weight", o->weight, "weight column (> 0, relative 1/variance)")->check(kUtf8Text);
  command->add_option("--branch", o->branch, "points to fit: loading, unloading, all")->capture_default_str();
  command->add_option("--model", o->model, "curve form: poly, exp-tanh, almen-laszlo")->capture_default_str();
  const SettingInfo degree = FitSetting("degree");  // the [[fit]] key's range, also beyond int
  command->add_option("--degree", o->degree, "poly: degree 1..10")
      ->capture_default_str()
      ->check(SettingRange(degree, "--degree"));
  command->add_flag("--intercept", o->intercept, "poly: fit c0 too (eq. 15 has none)");
  command->add_option("--loss", o->loss, "squared, huber:SCALE_N or cauchy:SCALE_N (residual scale in N)")->capture_default_str();
  command->add_flag("--gate-gain-free", o->gate_gain_free, "exp-tanh: fit the gate gain too");
  command->add_option("--gate-gain", o->gate_gain, "exp-tanh: gate gain [1/m] (paper 100/mm)")->capture_default_str();
  command->add_option("--outer-diameter", o->outer_diameter, "almen-laszlo: disc outer diameter De [m]")->capture_default_str();
  command->add_option("--inner-diameter", o->inner_diameter, "almen-laszlo: disc inner diameter Di [m]")->capture_default_str();
  command->add_option("--youngs-modulus", o->youngs_modulus, "almen-laszlo: E [Pa]")->capture_default_str();
  command->add_option("--poissons-ratio", o->poissons_ratio, "almen-laszlo: nu [1]")->capture_default_str();
  command->add_flag("--compare", o->compare, "model selection: every poly degree with and without intercept, exp-tanh, "
                    "almen-laszlo; the lowest AIC is reported and plotted");
  command->add_option("--title", o->title, "plot title")->check(kUtf8Text);
  command->add_option("--out", o->out, "output folder (default results/fit_<data file name>)")->check(kNonEmptyPath);
  command->callback([o] {
    RefuseEmptyPath(o->data, "fit DATA");
    FitSpec spec;
    spec.data_file = o->data;
    spec.name = std::filesystem::path(o->data).stem().string();
    spec.title = o->title;
    spec.columns = {o->x, o->y, o->direction, o->weight};
    spec.compare = o->compare;
    try {
      spec.branch = fit::ParseBranchSelection(o->branch);
    } catch (const std::invalid_argument& error) {
      throw InputError("--branch " + std::string(error.what()));
    }
    const auto names = fit::CurveFormNames();
    if (std::find(names.begin(), names.end(), o->model) == names.end())
      throw InputError("--model " + o->model + ": not a curve form; expected poly, exp-tanh or almen-laszlo");
    CheckFitSetting("degree", o->degree, "--degree");
    try {
      spec.options.loss = fit::ParseLoss(o->loss);
    } catch (const std::invalid_argument& error) {
      throw InputError("--loss " + std::string(error.what()));
    }
    // The ranges of the [[fit]] section's keys (one field list, studies/kinds/fit_section.cpp).
    CheckFitSetting("gate_gain_per_m", o->gate_gain, "--gate-gain");
    CheckFitSetting("outer_diameter_m", o->outer_diameter, "--outer-diameter");
    CheckFitSetting("inner_diameter_m", o->inner_diameter, "--inner-diameter");
    CheckFitSetting("youngs_modulus_Pa", o->youngs_modulus, "--youngs-modulus");
    CheckFitSetting("poissons_ratio", o->poissons_ratio, "--poissons-ratio");
    spec.options.form = {o->model,         o->degree,         o->intercept,      o->gate_gain_free,  o->gate_gain,
                         o->outer_diameter, o->inner_diameter, o->youngs_modulus, o->poissons_ratio};
    CheckFitDiameters(spec.options.form, "--inner-diameter " + FormatNumber(o->inner_diameter) + ": must be less than --outer-diameter ");
    CheckInputFile(o->data, kMaxDataFileBytes);  // a pipe or /dev/zero: refused before the output folder exists
    OutputDirectory out(o->out.empty() ? "results/fit_" + spec.name : o->out, "clutchopt fit", {o->data});
    const Json summary = RunFit(spec, out);
    out.Commit();
    std::fprintf(stderr, "clutchopt: %s, RMSE %.4g N, R^2 %.6f, AIC %.6g (%s)\n", MessageText(summary["description"].get<std::string>()).c_str(),
                 summary["rmse_N"].is_number() ? summary["rmse_N"].get<double>() : NAN,
                 summary["r_squared"].is_number() ? summary["r_squared"].get<double>() : NAN,
                 summary["aic"].is_number() ? summary["aic"].get<double>() : NAN, summary["status"].get<std::string>().c_str());
    for (const auto& warning : summary["warnings"]) std::fprintf(stderr, "clutchopt: note: %s\n", MessageText(warning.get<std::string>()).c_str());
    std::fprintf(stderr, "clutchopt: wrote %s/{summary.json,curve.csv,points.csv,fit.gp,fit.png,fit.svg%s}\n", MessageText(out.target().string()).c_str(),
                 spec.compare ? ",compare.csv" : "");
    if (const std::string why = UnsuccessfulSectionReason(summary); !why.empty()) {
      std::fprintf(stderr, "clutchopt: %s; exit code 3 (a study refuses this fit as diaphragm_fit)\n", MessageText(why).c_str());
      throw CLI::RuntimeError(3);
    }
  });
}

}  // namespace clutchopt
