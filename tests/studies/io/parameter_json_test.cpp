// studies/io/parameter_json.hpp: ParametersToJson lists every parameter once with its
// value, unit, symbol and where it was set (Table 3's spring preload Fp = 3500 N by default).
#include <catch2/catch.hpp>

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

}  // namespace studies_parameter_json_test
