// The fit as a user meets it: RunFit writes summary.json, CSVs and plots atomically; a
// parameter file's `diaphragm_fit` loads the result into the model; [[fit]] study
// sections run; bad options give one InputError with file, line and field, nothing written.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "model/diaphragm.hpp"
#include "studies/kinds/fit_section.hpp"
#include "studies/io/input_error.hpp"
#include "studies/io/json.hpp"
#include "studies/io/parameter_file.hpp"
#include "studies/study_runner.hpp"
#include "studies/io/text.hpp"
#include "studies/io/toml_fields.hpp"
#include "tests/support/exact_number_text.hpp"
#include "tests/support/temporary_directory.hpp"

namespace fit_study_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;
namespace fs = std::filesystem;

namespace {

fs::path TempFolder(const std::string& name) {
  return testing::MakeTemporaryDirectory("fit_study_test_" + name);  // unique (mkdtemp)
}

void WriteFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

std::string DataFile(const std::string& name) { return std::string(CLUTCHOPT_SOURCE_DIR) + "/data/" + name; }

}  // namespace

TEST_CASE("fit study: RunFit writes every file and the fit plugs into the model through diaphragm_fit") {
  const fs::path folder = TempFolder("plugin");
  FitSpec spec;
  spec.name = "downward";
  spec.data_file = DataFile("diaphragm_downward.csv");
  spec.columns.direction = "direction";
  spec.options.form.degree = 5;
  spec.options.loss = fit::ParseLoss("huber:20");
  {
    OutputDirectory out(folder / "downward_fit");
    const Json summary = RunFit(spec, out);
    out.Commit();
    CHECK(summary["status"] == "converged");
    CHECK(summary["downward_regions"].size() == 1);
  }
  for (const char* file : {"summary.json", "curve.csv", "points.csv", "fit.gp", "fit.png", "fit.svg"})
    CHECK(fs::exists(folder / "downward_fit" / file));
  std::ifstream curve(folder / "downward_fit" / "curve.csv");
  std::string header;
  std::getline(curve, header);
  CHECK(header == "travel_m,travel_mm,force_N,standard_error_N,band95_lower_N,band95_upper_N,slope_N_per_m");

  // A parameter file next to the results references the summary by a relative path. With a
  // diaphragm named beside it the two laws conflict: refused (studies/io/parameter_file.cpp).
  WriteFile(folder / "named.toml", "diaphragm = \"upward\"\ndiaphragm_fit = \"downward_fit/summary.json\"\n");
  ParameterBuilder named;
  named.AddFile((folder / "named.toml").string());
  CHECK_THROWS_WITH(named.Resolve(), Catch::Contains("named.toml:1: diaphragm = \"upward\": conflicts with the diaphragm_fit at "));
  WriteFile(folder / "params.toml", "# over the default (upward) diaphragm\ndiaphragm_fit = \"downward_fit/summary.json\"\n");
  ParameterBuilder builder;
  builder.AddFile((folder / "params.toml").string());
  const ResolvedParameters resolved = builder.Resolve();
  std::ifstream in(folder / "downward_fit" / "summary.json");
  const Json summary = Json::parse(in);
  const auto& model = summary["model_diaphragm"];
  for (int k = 0; k <= 10; ++k)
    CHECK(resolved.params.diaphragm.piston_force_coefficients[static_cast<std::size_t>(k)] ==
          model["piston_force_c" + std::to_string(k)].get<double>());
  CHECK(resolved.params.diaphragm.valid_travel_max == Approx(8.5e-3));
  // The model's eq. (15) with the loaded coefficients reproduces the fitted curve.
  std::ifstream points(folder / "downward_fit" / "curve.csv");
  std::getline(points, header);
  std::string line;
  int rows = 0;
  while (std::getline(points, line)) {
    double travel_m, travel_mm, force;
    std::sscanf(line.c_str(), "%lf,%lf,%lf", &travel_m, &travel_mm, &force);
    CHECK(PistonForce(resolved.params.diaphragm, travel_m) == Approx(force).margin(1e-6));
    ++rows;
  }
  CHECK(rows == 401);
  CHECK_THAT(resolved.origin.at("diaphragm.piston_force_c3"), Catch::Contains("params.toml:2") && Catch::Contains("diaphragm_fit"));
  // The normal force was not part of this fit and keeps its default.
  CHECK(resolved.params.diaphragm.kiss_point == Approx(1.6e-3));

  // Several fits at once: the piston force from one, the normal force from another.
  {
    FitSpec clamp;
    clamp.name = "clamp";
    clamp.data_file = DataFile("clamp_force.csv");
    clamp.columns.force = "normal_force_kN";
    clamp.options.form.form = "exp-tanh";
    OutputDirectory out(folder / "clamp_fit");
    RunFit(clamp, out);
    out.Commit();
  }
  WriteFile(folder / "both.toml", "diaphragm_fit = [\"downward_fit/summary.json\", \"clamp_fit/summary.json\"]\n");
  ParameterBuilder both;
  both.AddFile((folder / "both.toml").string());
  const ResolvedParameters combined = both.Resolve();
  CHECK(combined.params.diaphragm.piston_force_coefficients[1] == resolved.params.diaphragm.piston_force_coefficients[1]);
  CHECK(combined.params.diaphragm.kiss_point != Approx(1.6e-3).epsilon(1e-6));
  CHECK(combined.params.diaphragm.kiss_point == Approx(1.6e-3).epsilon(0.1));
  CHECK(combined.params.diaphragm.valid_travel_max == Approx(8e-3));  // min(8.5 mm, 8 mm) of the two data ranges

  // A bad reference names the file and line.
  WriteFile(folder / "bad.toml", "\ndiaphragm_fit = \"missing/summary.json\"\n");
  ParameterBuilder bad;
  bad.AddFile((folder / "bad.toml").string());
  CHECK_THROWS_WITH(bad.Resolve(), Catch::Contains("bad.toml:2") && Catch::Contains("diaphragm_fit") && Catch::Contains("cannot open"));
  fs::remove_all(folder);
}

TEST_CASE("fit study: [[fit]] sections run in a study - and bad fields are refused before anything is written") {
  const fs::path folder = TempFolder("section");
  const std::string data = DataFile("clamp_force.csv");
  WriteFile(folder / "study.toml", "name = \"fit_test\"\n[[fit]]\nname = \"clamp\"\ndata = \"" + data +
                                       "\"\nforce_column = \"normal_force_kN\"\nmodel = \"exp-tanh\"\nloss = \"huber:30\"\n"
                                       "[[fit]]\nname = \"clamp_compare\"\ndata = \"" + data +
                                       "\"\nforce_column = \"normal_force_kN\"\ncompare = true\n");
  StudyOptions options;
  options.study_file = (folder / "study.toml").string();
  options.out = (folder / "out").string();
  RunStudy(options);
  CHECK(fs::exists(folder / "out" / "clamp" / "fit.png"));
  CHECK(fs::exists(folder / "out" / "clamp_compare" / "compare.csv"));
  std::ifstream in(folder / "out" / "clamp_compare" / "summary.json");
  const Json summary = Json::parse(in);
  CHECK(summary["form"] == "exp-tanh");
  CHECK(summary["comparison"]["rows"].size() >= 20);

  auto refused = [&](const std::string& body, const std::string& expected) {
    WriteFile(folder / "bad.toml", "name = \"bad\"\n[[fit]]\nname = \"x\"\ndata = \"" + data + "\"\n" + body);
    StudyOptions bad;
    bad.study_file = (folder / "bad.toml").string();
    bad.out = (folder / "bad_out").string();
    CHECK_THROWS_WITH(RunStudy(bad), Catch::Contains(expected));
    CHECK_FALSE(fs::exists(folder / "bad_out"));
  };
  refused("degree = 12\n", "bad.toml:5: fit[1].degree: 12 is out of range; allowed [1, 10]");
  refused("poissons_ratio = 0.5\n", "bad.toml:5: fit[1].poissons_ratio: 0.5 is out of range; allowed (0, 0.5)");
  refused("gate_gain_per_m = 0\n", "bad.toml:5: fit[1].gate_gain_per_m: 0 is out of range; allowed (0, 100000000) 1/m");
  refused("inner_diameter_m = 0.25\n", "bad.toml:5: fit[1].inner_diameter_m: 0.25 m must be less than outer_diameter_m = 0.2 m");
  refused("model = \"spline\"\n", "bad.toml:5: fit[1].model: 'spline'; expected poly, exp-tanh or almen-laszlo");
  refused("loss = \"huber:-3\"\n", "bad.toml:5: fit[1].loss");
  refused("branch = \"sideways\"\n", "bad.toml:5: fit[1].branch: 'sideways'; expected loading, unloading or all");
  refused("compare = 1\n", "bad.toml:5: fit[1].compare: expected true or false");
  refused("colour = 3\n", "bad.toml:5: fit[1].colour: unknown key");
  refused("force_column = \"force_lbf\"\n", "clamp_force.csv:5: force column 'force_lbf'");
  refused("", "clamp_force.csv:5: force column 'force_N': no such column");
  fs::remove_all(folder);
}

TEST_CASE("fit study: each setting's range from the field list, ends and just inside, and the same ranges for the flags") {
  // ReadFitSpec reads the data path only (the file is opened by RunFit), so none is needed here.
  auto message = [](const std::string& body) {
    const toml::table root = toml::parse("[[fit]]\nname = \"x\"\ndata = \"d.csv\"\n" + body, std::string_view("study.toml"));
    try {
      ReadFitSpec(TomlContext{*root["fit"][0].as_table(), "study.toml", "fit[1]"});
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string();
  };
  // Ranges written out here: key, lower, upper, whether the ends are open, the shown range.
  struct Range {
    const char* key;
    double lower, upper;
    bool open;
    const char* allowed;
  };
  const Range ranges[] = {
      {"degree", 1, 10, false, "[1, 10]"},
      {"gate_gain_per_m", 0, 1e8, true, "(0, 100000000) 1/m"},
      {"outer_diameter_m", 0, 2, true, "(0, 2) m"},
      {"youngs_modulus_Pa", 0, 1e13, true, "(0, 10000000000000) Pa"},
      {"poissons_ratio", 0, 0.5, true, "(0, 0.5)"},
  };
  const auto text = clutchopt::testing::ExactNumberText;
  for (const Range& range : ranges) {
    CAPTURE(range.key);
    const std::string key = range.key;
    // The outer diameter's lower end needs a smaller inner diameter (the cross-field rule).
    const std::string rest = key == "outer_diameter_m" ? "inner_diameter_m = 1e-12\n" : "";
    const auto line = [&](double v) { return key + " = " + (key == "degree" ? std::to_string(static_cast<int>(v)) : text(v)) + "\n" + rest; };
    const double step = key == "degree" ? 1.0 : 0.0;
    const double below = range.open ? range.lower : range.lower - step;
    const double above = range.open ? range.upper : range.upper + step;
    const double low_inside = range.open ? range.upper * 1e-9 : range.lower;
    const double high_inside = range.open ? range.upper * (1 - 1e-9) : range.upper;
    CHECK(message(line(low_inside)).empty());
    CHECK(message(line(high_inside)).empty());
    for (const double outside : {below, above}) {
      const std::string shown = key == "degree" ? std::to_string(static_cast<int>(outside)) : FormatNumber(outside);
      CHECK(message(line(outside)) == "study.toml:4: fit[1]." + key + ": " + shown + " is out of range; allowed " + range.allowed);
    }
  }
  // The inner diameter: (0, 2) m, and below the outer diameter (0.2 m by default).
  CHECK(message("inner_diameter_m = 0.199\n").empty());
  CHECK(message("inner_diameter_m = 0\n") == "study.toml:4: fit[1].inner_diameter_m: 0 is out of range; allowed (0, 2) m");
  CHECK(message("inner_diameter_m = 0.2\n") == "study.toml:4: fit[1].inner_diameter_m: 0.2 m must be less than outer_diameter_m = 0.2 m");
  CHECK(message("outer_diameter_m = 0.1\n") == "study.toml:1: fit[1].inner_diameter_m: 0.15 m must be less than outer_diameter_m = 0.1 m");
  CHECK(message("degree = 2.0\n").find("study.toml:4: fit[1].degree: expected an integer") == 0);
  // `clutchopt fit`'s flags: the same entries.
  CHECK_THROWS_WITH(CheckFitSetting("degree", 11, "--degree"), "--degree 11: allowed [1, 10]");
  CHECK_THROWS_WITH(CheckFitSetting("degree", 0, "--degree"), "--degree 0: allowed [1, 10]");
  CHECK_NOTHROW(CheckFitSetting("degree", 10, "--degree"));
  CHECK_NOTHROW(CheckFitSetting("degree", 1, "--degree"));
  CHECK_THROWS_WITH(CheckFitSetting("poissons_ratio", 0.5, "--poissons-ratio"), "--poissons-ratio 0.5: allowed (0, 0.5)");
  CHECK_NOTHROW(CheckFitSetting("poissons_ratio", 0.4999, "--poissons-ratio"));
  CHECK_THROWS_WITH(CheckFitSetting("gate_gain_per_m", 0, "--gate-gain"), "--gate-gain 0: allowed (0, 100000000) 1/m");
  CHECK_THROWS_AS(CheckFitSetting("no_such_setting", 1, "--x"), std::logic_error);
}

}  // namespace fit_study_test
