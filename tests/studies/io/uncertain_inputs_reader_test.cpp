// Reading uncertain inputs (studies/io/uncertain_inputs_reader.hpp): a shipped fit summary
// with its columns, mean and covariance factor, every form's mean mapped to the diaphragm
// fields the fit itself wrote, the description in summary.json, and bad specs with
// file:line: field messages. The sampling mathematics: tests/uq/uncertain_inputs_test.cpp.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "studies/io/input_error.hpp"
#include "studies/io/json.hpp"
#include "studies/io/toml_fields.hpp"
#include "studies/io/uncertain_inputs_reader.hpp"
#include "tests/support/input_error_of.hpp"
#include "tests/support/study_section.hpp"
#include "tests/support/temporary_directory.hpp"

namespace studies_uncertain_inputs_reader_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;

namespace {

const std::string kPolyFit = std::string(CLUTCHOPT_SOURCE_DIR) + "/results/fit_diaphragms/downward_poly5/summary.json";
const std::string kExpTanhFit = std::string(CLUTCHOPT_SOURCE_DIR) + "/results/fit_diaphragms/clamp_exp_tanh/summary.json";
const std::string kAlmenFit = std::string(CLUTCHOPT_SOURCE_DIR) + "/results/fit_diaphragms/downward_almen_laszlo/summary.json";

UncertainInputs Read(const std::string& text) {
  const clutchopt::testing::StudySection section("[[montecarlo]]\n" + text, "/study/x.toml");
  return ReadUncertainInputs(section.Context("montecarlo"));
}

std::string Message(const std::string& text) { return clutchopt::testing::InputErrorOf([&] { Read(text); }, "(no error)"); }

}  // namespace

TEST_CASE("a shipped fit summary is read with its columns, mean and a full-rank covariance factor", "[uncertain]") {
  const UncertainInputs inputs = Read("diaphragm_fit = \"" + kPolyFit + "\"\nseed = 7\nsampling = \"sobol\"\n");
  REQUIRE(inputs.fits.size() == 1);
  const FitUncertainty& fit = inputs.fits[0];
  REQUIRE(fit.form == "poly");
  REQUIRE(fit.mean.size() == 5);
  CHECK(fit.label == "downward_poly5");
  CHECK(inputs.Columns()[0] == "downward_poly5.c1_N");
  CHECK(inputs.seed == 7);
  CHECK(inputs.sampling == UncertainSampling::sobol);
  // The mean is the file's value of c1, read here apart from the code under test.
  std::ifstream file(kPolyFit);
  const Json summary = nlohmann::json::parse(file);
  CHECK(fit.mean(0) == summary["parameters"][0]["value"].get<double>());
  CHECK(fit.covariance(0, 1) == summary["covariance"]["matrix"][0][1].get<double>());
  // Its strongly correlated covariance (correlations near −0.99) factors at full rank.
  CHECK(fit.rank == 5);
  const Eigen::MatrixXd c = fit.factor * fit.factor.transpose();
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      CHECK(std::abs(c(i, j) - fit.covariance(i, j)) < 1e-9 * std::sqrt(fit.covariance(i, i) * fit.covariance(j, j)));
  // What summary.json records of it.
  const Json described = UncertainInputsJson(inputs);
  CHECK(described["sampling"] == "sobol");
  CHECK(described["dimension"] == 5);
  CHECK(described["diaphragm_fits"][0]["parameters"][0]["column"] == "downward_poly5.c1_N");
}

TEST_CASE("a fit's mean maps to the diaphragm fields the fit itself wrote", "[uncertain]") {
  for (const std::string& path : {kPolyFit, kExpTanhFit, kAlmenFit}) {
    const FitUncertainty fit = ReadFitUncertainty(path, "test");
    std::ifstream in(path);
    const Json summary = Json::parse(in);
    for (const auto& [name, value] : fit.DiaphragmFields(fit.mean)) {
      INFO(path << " " << name);
      REQUIRE(summary["model_diaphragm"].contains(name));
      CHECK(value == Approx(summary["model_diaphragm"][name].get<double>()).epsilon(1e-12).margin(1e-12));
    }
  }
}

TEST_CASE("bad uncertain inputs give one message with file, line and field", "[uncertain]") {
  CHECK(Message("tolerances = [ { parameter = \"spring.preloud\", sd = 1.0 } ]\n")
            .starts_with("/study/x.toml:2: montecarlo[1].tolerances[1].parameter: unknown parameter"));
  CHECK(Message("tolerances = [ { parameter = \"spring.preload\", sd = 1.0, plus_minus = 2.0 } ]\n")
            .starts_with("/study/x.toml:2: montecarlo[1].tolerances[1]: expected exactly one of sd"));
  CHECK(Message("tolerances = [ { parameter = \"spring.preload\", sd = -1.0 } ]\n")
            .starts_with("/study/x.toml:2: montecarlo[1].tolerances[1].sd: -1 is out of range; allowed (0, "));
  CHECK(Message("tolerances = [ { parameter = \"spring.preload\", sd = 1.0 },\n { parameter = \"spring.preload\", sd = 2.0 } ]\n")
            .starts_with("/study/x.toml:3: montecarlo[1].tolerances[2].parameter: 'spring.preload' has a tolerance twice"));
  CHECK(Message("tolerances = [ { parameter = \"motor.torque_constant_mm\", sd = 1.0 } ]\n")
            .find("only lengths (unit m) take a _mm name") != std::string::npos);
  CHECK(Message("sampling = \"random\"\n").starts_with("/study/x.toml:2: montecarlo[1].sampling: unknown sampling 'random'"));
  CHECK(Message("diaphragm_fit = \"missing/summary.json\"\n")
            .starts_with("/study/x.toml:2: montecarlo[1].diaphragm_fit: /study/missing/summary.json: cannot open the file"));
  CHECK(Message("diaphragm_fit = [\"" + kPolyFit + "\", \"" + kAlmenFit + "\"]\n").find("which an earlier fit sets too") != std::string::npos);
  // A fit summary without covariance is refused.
  const clutchopt::testing::TemporaryDirectory folder("uncertain");
  std::ifstream in(kPolyFit);
  Json summary = Json::parse(in);
  summary["covariance"]["available"] = false;
  std::ofstream(folder / "summary.json") << summary.dump();
  CHECK(Message("diaphragm_fit = \"" + (folder / "summary.json").string() + "\"\n").find("has no parameter covariance") != std::string::npos);
  summary["covariance"]["available"] = true;
  summary["covariance"]["matrix"][0][0] = -30.0;
  std::ofstream(folder / "summary.json") << summary.dump();
  CHECK(Message("diaphragm_fit = \"" + (folder / "summary.json").string() + "\"\n").find("covariance.matrix: covariance is") != std::string::npos);
}

TEST_CASE("a tolerance's width and the seed from field lists: each end accepted, just outside refused", "[uncertain]") {
  // Written here independently (docs/montecarlo.md): sd and plus_minus (0, 1e12] in the
  // parameter's unit (mm for a _mm name, none for a dimensionless one), sd_percent and
  // plus_minus_percent (0, 100] %, seed [0, 2^63 - 1].
  const auto tolerance = [](const std::string& parameter, const std::string& width) {
    return "tolerances = [ { parameter = \"" + parameter + "\", " + width + " } ]\n";
  };
  const std::string at = "/study/x.toml:2: montecarlo[1].tolerances[1].";
  CHECK(Message(tolerance("spring.preload", "sd = 0.0")) == at + "sd: 0 is out of range; allowed (0, 1000000000000] N");
  CHECK(Message(tolerance("spring.preload", "sd = 1000000000001.0")) ==
        at + "sd: 1000000000001 is out of range; allowed (0, 1000000000000] N");
  CHECK(Read(tolerance("spring.preload", "sd = 1e12")).tolerances.at(0).width == 1e12);
  CHECK(Message(tolerance("lever.piston_arm_mm", "plus_minus = -2.0")) == at + "plus_minus: -2 is out of range; allowed (0, 1000000000000] mm");
  CHECK(Read(tolerance("lever.piston_arm_mm", "plus_minus = 2.0")).tolerances.at(0).width == Approx(2e-3));
  CHECK(Message(tolerance("screw.kinetic_friction", "sd = 0.0")) == at + "sd: 0 is out of range; allowed (0, 1000000000000]");
  CHECK(Message(tolerance("spring.preload", "sd_percent = 100.5")) == at + "sd_percent: 100.5 is out of range; allowed (0, 100] %");
  CHECK(Message(tolerance("spring.preload", "plus_minus_percent = 0.0")) == at + "plus_minus_percent: 0 is out of range; allowed (0, 100] %");
  const UncertainInputs full = Read(tolerance("spring.preload", "plus_minus_percent = 100.0"));
  CHECK(full.tolerances.at(0).width == 1.0);
  CHECK(full.tolerances.at(0).relative);
  CHECK(full.tolerances.at(0).distribution == ToleranceDistribution::uniform);
  const UncertainInputs tiny = Read(tolerance("spring.preload", "sd_percent = 1e-9"));
  CHECK(tiny.tolerances.at(0).width == Approx(1e-11));
  CHECK(tiny.tolerances.at(0).distribution == ToleranceDistribution::normal);
  CHECK(Message(tolerance("spring.preload", "sd = 1.0, truncat = true")) ==
        at + "truncat: unknown key; expected one of: parameter, sd, plus_minus, sd_percent, plus_minus_percent, truncate");
  // The seed.
  CHECK(Message("seed = -1\n") == "/study/x.toml:2: montecarlo[1].seed: -1 is out of range; allowed [0, 9223372036854775807]");
  CHECK(Read("seed = 0\n").seed == 0);
  CHECK(Read("seed = 9223372036854775807\n").seed == 9223372036854775807ULL);
}

}  // namespace studies_uncertain_inputs_reader_test
