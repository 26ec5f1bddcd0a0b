// studies/io/parameter_json.hpp: ParametersToJson lists every parameter once with its
// value, unit, symbol and where it was set (Table 3's spring preload Fp = 3500 N by default).
#include <catch2/catch.hpp>

#include <algorithm>
#include <string>

#include "model/actuator_params.hpp"
#include "studies/io/parameter_json.hpp"

namespace studies_parameter_json_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;

TEST_CASE("ParametersToJson gives value unit symbol and origin of every parameter", "[parameter_json]") {
  ResolvedParameters resolved;
  resolved.params.lever.piston_arm = 0.03;
  resolved.origin["lever.piston_arm"] = "params.toml:4";
  resolved.diaphragm = "downward";
  const Json j = ParametersToJson(resolved);
  CHECK(j["parameter_set"] == "paper");
  CHECK(j["diaphragm"] == "downward");
  CHECK(j["piston_arm_model"] == "as-printed");
  const Json& fields = j["fields"];
  CHECK(fields.size() == ParameterNames().size());
  CHECK(fields["spring.preload"] == Json{{"value", 3500.0}, {"unit", "N"}, {"symbol", "Fp"}, {"set_by", "default"}});
  CHECK(fields["lever.piston_arm"] == Json{{"value", 0.03}, {"unit", "m"}, {"symbol", "l1"}, {"set_by", "params.toml:4"}});
  CHECK(fields.begin().key() == ParameterNames().front());  // in the model's visiting order
}

TEST_CASE("AddParametersToSignature appends every packed value and the piston arm model", "[parameter_json]") {
  ActuatorParams<double> params;
  Json signature = {{"kind", "doe"}};
  AddParametersToSignature(signature, params);
  REQUIRE(signature.size() == 3);
  auto key = signature.begin();
  CHECK(key.key() == "kind");
  CHECK((++key).key() == "parameters");
  CHECK((++key).key() == "piston_arm_model");
  CHECK(signature["piston_arm_model"] == "as-printed");
  const Json& values = signature["parameters"];
  REQUIRE(values.size() == ParameterNames().size());
  // spring.preload's place in the visiting order holds Table 3's 3500 N as text.
  const auto names = ParameterNames();
  const auto preload = static_cast<std::size_t>(std::find(names.begin(), names.end(), "spring.preload") - names.begin());
  REQUIRE(preload < names.size());
  CHECK(values[preload] == "3500");
  Json other = {{"kind", "doe"}};
  params.spring.preload = 3600.0;
  AddParametersToSignature(other, params);
  CHECK(other["parameters"][preload] == "3600");
  CHECK(other != signature);
}

}  // namespace studies_parameter_json_test
