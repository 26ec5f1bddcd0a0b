// studies/io/diaphragm_fit.hpp: ApplyDiaphragmFit with fit summaries written into a unique
// temporary folder: the fitted fields set and their origin recorded, valid_travel_max the
// smallest of several fits, and each refusal's message naming the place, the file and the
// field.
#include <catch2/catch.hpp>

#include <fstream>
#include <map>
#include <string>

#include "model/diaphragm.hpp"
#include "studies/io/diaphragm_fit.hpp"
#include "studies/io/input_error.hpp"
#include "tests/support/input_error_of.hpp"
#include "tests/support/temporary_directory.hpp"

namespace studies_diaphragm_fit_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;

std::string WriteFitSummary(const testing::TemporaryDirectory& folder, const std::string& name, const std::string& json) {
  const std::string path = (folder / name).string();
  std::ofstream(path) << json;
  return path;
}

std::string FitErrorOf(const std::string& path) {
  DiaphragmParams<double> diaphragm;
  std::map<std::string, std::string> origin;
  return clutchopt::testing::InputErrorOf([&] { ApplyDiaphragmFit(path, "params.toml:3", diaphragm, origin); });
}

TEST_CASE("ApplyDiaphragmFit sets the fitted fields and keeps the smallest valid travel", "[diaphragm_fit]") {
  const testing::TemporaryDirectory folder("diaphragm_fit");
  const std::string first = WriteFitSummary(folder, "first.json",
      R"({"kind":"fit","status":"converged","r_squared":0.99,"model_diaphragm":{"kiss_point":0.002,"valid_travel_max":0.008}})");
  const std::string second = WriteFitSummary(folder, "second.json",
      R"({"kind":"fit","status":"converged","r_squared":0.99,"model_diaphragm":{"kiss_point":0.003,"valid_travel_max":0.01}})");
  DiaphragmParams<double> diaphragm;
  const double gate_gain = diaphragm.gate_gain;
  std::map<std::string, std::string> origin;
  ApplyDiaphragmFit(first, "params.toml:3", diaphragm, origin);
  CHECK(diaphragm.kiss_point == 0.002);
  CHECK(diaphragm.valid_travel_max == 0.008);
  CHECK(diaphragm.gate_gain == gate_gain);  // not in the summary: unchanged
  CHECK(origin.at("diaphragm.kiss_point") == "params.toml:3 (diaphragm_fit " + first + ")");
  ApplyDiaphragmFit(second, "params.toml:4", diaphragm, origin);
  CHECK(diaphragm.kiss_point == 0.003);          // the later fit's value
  CHECK(diaphragm.valid_travel_max == 0.008);    // where both fits' data reach
  CHECK(origin.at("diaphragm.valid_travel_max") == "params.toml:4 (diaphragm_fit " + second + ")");
}

TEST_CASE("ApplyDiaphragmFit refuses what is not a converged fit of diaphragm fields", "[diaphragm_fit]") {
  const testing::TemporaryDirectory folder("diaphragm_fit");
  const auto prefix = [](const std::string& path) { return "params.toml:3: diaphragm_fit: " + path + ": "; };
  const std::string study = WriteFitSummary(folder, "study.json", R"({"kind":"study"})");
  CHECK(FitErrorOf(study) == prefix(study) + "not a fit summary (expected \"kind\": \"fit\" and a \"model_diaphragm\" object)");
  const std::string failed = WriteFitSummary(folder, "failed.json", R"({"kind":"fit","status":"failed","model_diaphragm":{}})");
  CHECK(FitErrorOf(failed) == prefix(failed) + "the fit did not converge (status \"failed\"); allowed: status \"converged\"; refit "
                                               "before using it in the model");
  const std::string unknown = WriteFitSummary(folder, "unknown.json",
      R"({"kind":"fit","status":"converged","r_squared":0.99,"model_diaphragm":{"colour":1}})");
  CHECK(FitErrorOf(unknown) == prefix(unknown) + "model_diaphragm.colour: not a diaphragm parameter");
  const std::string text = WriteFitSummary(folder, "text.json",
      R"({"kind":"fit","status":"converged","r_squared":0.99,"model_diaphragm":{"kiss_point":"x"}})");
  CHECK(FitErrorOf(text) == prefix(text) + "model_diaphragm.kiss_point: \"x\" is not a finite number; expected the finite value a fit writes");
  const std::string far = WriteFitSummary(folder, "far.json",
      R"({"kind":"fit","status":"converged","r_squared":0.99,"model_diaphragm":{"valid_travel_max":2.0}})");
  CHECK(FitErrorOf(far) == prefix(far) + "model_diaphragm.valid_travel_max: 2.0 m is outside the allowed range (0, 1] m");
}

}  // namespace studies_diaphragm_fit_test
