// Uncertain inputs: samples drawn from a fit's covariance reproduce it (within sampling
// error), the covariance factor of a semi-definite matrix, truncated-normal and uniform
// tolerances against their closed-form moments, the Jet path against the double path,
// seeded determinism, Latin hypercube strata, and bad specs with file:line: field messages.
#include <catch2/catch.hpp>

#include <ceres/jet.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include <nlohmann/json.hpp>

#include "studies/io/input_error.hpp"
#include "studies/io/toml_fields.hpp"
#include "studies/uncertain_inputs.hpp"
#include "tests/temporary_directory.hpp"

namespace studies_uncertain_inputs_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;

namespace {

const std::string kPolyFit = std::string(CLUTCHOPT_SOURCE_DIR) + "/results/fit_diaphragms/downward_poly5/summary.json";
const std::string kExpTanhFit = std::string(CLUTCHOPT_SOURCE_DIR) + "/results/fit_diaphragms/clamp_exp_tanh/summary.json";
const std::string kAlmenFit = std::string(CLUTCHOPT_SOURCE_DIR) + "/results/fit_diaphragms/downward_almen_laszlo/summary.json";

struct Section {
  toml::table root;
  explicit Section(const std::string& text) : root(toml::parse(std::string_view(text), std::string_view("/study/x.toml"))) {}
  TomlContext Context() const { return TomlContext{*root["montecarlo"][0].as_table(), "/study/x.toml", "montecarlo[1]"}; }
};

UncertainInputs Read(const std::string& text) {
  const Section section("[[montecarlo]]\n" + text);
  return ReadUncertainInputs(section.Context());
}

std::string Message(const std::string& text) {
  try {
    Read(text);
  } catch (const InputError& error) {
    return error.what();
  }
  return "(no error)";
}

double NormalPdf(double z) { return std::exp(-0.5 * z * z) / std::sqrt(2.0 * std::numbers::pi); }
double NormalCdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

}  // namespace

TEST_CASE("samples drawn from a fit's covariance reproduce its mean and covariance", "[uncertain]") {
  const UncertainInputs inputs = Read("diaphragm_fit = \"" + kPolyFit + "\"\nseed = 7\n");
  REQUIRE(inputs.fits.size() == 1);
  const FitUncertainty& fit = inputs.fits[0];
  REQUIRE(fit.form == "poly");
  REQUIRE(fit.mean.size() == 5);
  CHECK(inputs.Columns()[0] == "downward_poly5.c1_N");
  // The mean is the file's value of c1, read here apart from the code under test.
  std::ifstream file(kPolyFit);
  const double c1_in_file = nlohmann::json::parse(file)["parameters"][0]["value"].get<double>();
  CHECK(fit.mean(0) == c1_in_file);
  const std::int64_t n = 20000;
  const UncertainSampler sampler(inputs, n);
  const ActuatorParams<double> nominal;
  Eigen::MatrixXd x(n, 5);
  for (std::int64_t id = 0; id < n; ++id) {
    const auto values = SampleValues(inputs, sampler.Point(id), nominal);
    for (int j = 0; j < 5; ++j) x(id, j) = values[static_cast<std::size_t>(j)];
  }
  const Eigen::RowVectorXd mean = x.colwise().mean();
  const Eigen::MatrixXd centred = x.rowwise() - mean;
  const Eigen::MatrixXd covariance = centred.transpose() * centred / double(n - 1);
  for (int i = 0; i < 5; ++i) {
    const double sd = std::sqrt(fit.covariance(i, i));
    CHECK(std::abs(mean(i) - fit.mean(i)) < 4.0 * sd / std::sqrt(double(n)));
    for (int j = 0; j < 5; ++j) {
      // Standard error of a sample covariance of normals: sqrt((Σii Σjj + Σij²) / n).
      const double se = std::sqrt((fit.covariance(i, i) * fit.covariance(j, j) + fit.covariance(i, j) * fit.covariance(i, j)) / double(n));
      CHECK(std::abs(covariance(i, j) - fit.covariance(i, j)) < 4.0 * se);
    }
  }
}

TEST_CASE("the covariance factor handles semi-definite matrices and refuses indefinite ones", "[uncertain]") {
  Eigen::MatrixXd rank_one(3, 3);
  rank_one << 4, 2, -2, 2, 1, -1, -2, -1, 1;
  int rank = -1;
  const Eigen::MatrixXd a = CovarianceFactor(rank_one, &rank);
  CHECK(rank == 1);
  CHECK((a * a.transpose() - rank_one).cwiseAbs().maxCoeff() < 1e-12);
  Eigen::MatrixXd zero_variance(2, 2);
  zero_variance << 0, 0, 0, 2;
  const Eigen::MatrixXd b = CovarianceFactor(zero_variance, &rank);
  CHECK(rank == 1);
  CHECK((b * b.transpose() - zero_variance).cwiseAbs().maxCoeff() < 1e-12);
  Eigen::MatrixXd indefinite(2, 2);
  indefinite << 1, 2, 2, 1;
  CHECK_THROWS_AS(CovarianceFactor(indefinite), std::invalid_argument);
  Eigen::MatrixXd asymmetric(2, 2);
  asymmetric << 1, 0.5, 0.4, 1;
  CHECK_THROWS_AS(CovarianceFactor(asymmetric), std::invalid_argument);
  // The shipped fit's strongly correlated covariance (correlations near −0.99).
  const FitUncertainty fit = ReadFitUncertainty(kPolyFit, "test");
  CHECK(fit.rank == 5);
  const Eigen::MatrixXd c = fit.factor * fit.factor.transpose();
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      CHECK(std::abs(c(i, j) - fit.covariance(i, j)) < 1e-9 * std::sqrt(fit.covariance(i, i) * fit.covariance(j, j)));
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

TEST_CASE("tolerances: truncated normal and uniform draws have their closed-form moments", "[uncertain]") {
  // Nominal screw.kinetic_friction = 0.09, sd = 0.1, truncated to [0, 1]: mean
  // μ + σ (φ(α) − φ(β)) / (Φ(β) − Φ(α)), α = −0.9, β = 9.1.
  const UncertainInputs inputs = Read(
      "tolerances = [ { parameter = \"screw.kinetic_friction\", sd = 0.1, truncate = true },\n"
      "               { parameter = \"lever.piston_arm_mm\", plus_minus = 2.0 },\n"
      "               { parameter = \"spring.stiffness\", sd_percent = 5.0 } ]\nsampling = \"latin-hypercube\"\n");
  REQUIRE(inputs.tolerances.size() == 3);
  CHECK(inputs.tolerances[1].width == Approx(2e-3));
  const std::int64_t n = 8000;
  const UncertainSampler sampler(inputs, n);
  ActuatorParams<double> nominal;
  nominal.screw.static_friction = 1.0;  // so that every drawn mu_Bk is valid
  double sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0}, lowest = 1.0, highest_arm = 0.0, lowest_arm = 1.0;
  for (std::int64_t id = 0; id < n; ++id) {
    const auto v = SampleValues(inputs, sampler.Point(id), nominal);
    for (int k = 0; k < 3; ++k) sum[k] += v[static_cast<std::size_t>(k)], sum2[k] += v[static_cast<std::size_t>(k)] * v[static_cast<std::size_t>(k)];
    lowest = std::min(lowest, v[0]);
    highest_arm = std::max(highest_arm, v[1]);
    lowest_arm = std::min(lowest_arm, v[1]);
  }
  const double alpha = (0.0 - 0.09) / 0.1, beta = (1.0 - 0.09) / 0.1;
  const double truncated_mean = 0.09 + 0.1 * (NormalPdf(alpha) - NormalPdf(beta)) / (NormalCdf(beta) - NormalCdf(alpha));
  CHECK(lowest >= 0.0);
  CHECK(sum[0] / n == Approx(truncated_mean).margin(4.0 * 0.1 / std::sqrt(double(n))));
  CHECK(truncated_mean > 0.09 + 0.02);  // the truncation matters: the test can fail
  const double arm = nominal.lever.piston_arm;
  CHECK(lowest_arm >= arm - 2e-3);
  CHECK(highest_arm <= arm + 2e-3);
  CHECK(sum[1] / n == Approx(arm).margin(4.0 * 2e-3 / std::sqrt(3.0 * n)));
  const double variance_arm = sum2[1] / n - (sum[1] / n) * (sum[1] / n);
  CHECK(variance_arm == Approx(4e-6 / 3.0).epsilon(0.03));  // (2w)²/12
  const double ks = nominal.spring.stiffness;
  const double sd_ks = std::sqrt(sum2[2] / n - (sum[2] / n) * (sum[2] / n));
  CHECK(sd_ks == Approx(0.05 * ks).epsilon(0.03));
}

TEST_CASE("the unit point applied with Jets equals the double path and carries the nominal's derivative", "[uncertain]") {
  const UncertainInputs inputs = Read("diaphragm_fit = \"" + kPolyFit + "\"\n"
                                      "tolerances = [ { parameter = \"spring.preload\", sd_percent = 2.0 },\n"
                                      "               { parameter = \"lever.slider_arm\", plus_minus = 0.001 },\n"
                                      "               { parameter = \"diaphragm.piston_force_scale\", sd = 0.03 } ]\n");
  const UncertainSampler sampler(inputs, 4);
  const ActuatorParams<double> nominal;
  for (std::int64_t id = 0; id < 4; ++id) {
    const auto u = sampler.Point(id);
    const auto values = SampleValues(inputs, u, nominal);
    const ActuatorParams<double> a = ApplySampleValues(inputs, nominal, values);
    const ActuatorParams<double> b = ApplyUnitPoint(inputs, nominal, std::span<const double>(u));
    const auto pa = PackValues(a), pb = PackValues(b);
    for (std::size_t k = 0; k < pa.size(); ++k) CHECK(pa[k] == Approx(pb[k]).epsilon(1e-13).margin(1e-300));
    // The scale multiplies the drawn c1: c1 = drawn c1 × (1 + 0.03 s).
    CHECK(a.diaphragm.piston_force_coefficients[1] == Approx(values[0] * values[7]).epsilon(1e-14));
    using Jet = ceres::Jet<double, 2>;
    ActuatorParams<Jet> jets = CastParams<Jet>(nominal);
    jets.spring.preload.v[0] = 1.0;
    jets.lever.slider_arm.v[1] = 1.0;
    const ActuatorParams<Jet> drawn = ApplyUnitPoint(inputs, jets, std::span<const double>(u));
    CHECK(drawn.spring.preload.v[0] == Approx(values[5] / nominal.spring.preload).epsilon(1e-13));  // d(x0 (1 + f s))/dx0
    CHECK(drawn.lever.slider_arm.v[1] == 1.0);
  }
}

TEST_CASE("uncertain samples are seeded: same seed same points in any order, and LHS and Sobol strata", "[uncertain]") {
  for (const char* sampling : {"plain", "latin-hypercube", "sobol"}) {
    INFO(sampling);
    const std::string text = "tolerances = [ { parameter = \"spring.preload\", sd = 10.0 }, { parameter = \"spring.stiffness\", sd = 100.0 } ]\nsampling = \"" +
                             std::string(sampling) + "\"\n";
    const UncertainInputs one = Read(text + "seed = 3\n"), other = Read(text + "seed = 4\n");
    const auto forward = UnitPoints(one, 64);
    const UncertainSampler sampler(one, 64);
    for (std::int64_t id = 63; id >= 0; --id) CHECK(sampler.Point(id) == forward[static_cast<std::size_t>(id)]);
    CHECK(UnitPoints(other, 64) != forward);
    // A Latin hypercube of 64 points, and 64 = 2^6 Sobol points from x_0 (docs/doe.md): one
    // point in each of the 64 strata of every dimension.
    if (std::string(sampling) != "plain")
      for (std::size_t f = 0; f < 2; ++f) {
        std::vector<int> strata(64, 0);
        for (const auto& p : forward) ++strata[static_cast<std::size_t>(p[f] * 64)];
        for (int count : strata) CHECK(count == 1);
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

}  // namespace studies_uncertain_inputs_test
