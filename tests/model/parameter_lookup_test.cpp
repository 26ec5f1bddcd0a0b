// Parameters by full name (model/parameter_lookup.hpp): FindField reaches every field of the
// list and nothing else, a misspelt name gets the closest spelling, and column names carry
// the unit with '*', '/', '^' written as '_'.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "model/parameter_lookup.hpp"

namespace model_parameter_lookup_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;

TEST_CASE("FindField reaches each parameter of the field list by its full name", "[parameters]") {
  const std::vector<std::string> names = ParameterNames();
  REQUIRE(names.size() > 30);
  for (std::size_t k = 0; k < names.size(); ++k) {
    INFO(names[k]);
    ActuatorParams<double> p;
    FieldInfo info{};
    double* field = FindField(p, names[k], &info);
    REQUIRE(field != nullptr);
    CHECK(names[k].ends_with(std::string(".") + info.name));
    // Writing through the pointer changes exactly the k-th value of the visiting order.
    std::vector<double> expected = PackValues(p);
    *field += 1.0;
    expected[k] += 1.0;
    CHECK(PackValues(p) == expected);
  }
  ActuatorParams<double> p;
  CHECK(FindField(p, "spring.preload") == &p.spring.preload);
  CHECK(FindField(p, "preload") == nullptr);
  CHECK(FindField(p, "spring.preload_mm") == nullptr);
  CHECK(FindField(p, "") == nullptr);
}

TEST_CASE("an unknown parameter's message offers the closest spelling within four edits", "[parameters]") {
  CHECK(UnknownParameterMessage("spring.preloud") ==
        "unknown parameter 'spring.preloud'; did you mean 'spring.preload'? (`clutchopt params` lists them all)");
  CHECK(UnknownParameterMessage("lever.piston_arm_m") ==
        "unknown parameter 'lever.piston_arm_m'; did you mean 'lever.piston_arm_mm'? (`clutchopt params` lists them all)");
  CHECK(UnknownParameterMessage("spring.stifness") ==
        "unknown parameter 'spring.stifness'; did you mean 'spring.stiffness'? (`clutchopt params` lists them all)");
  CHECK(UnknownParameterMessage("completely_different") ==
        "unknown parameter 'completely_different' (`clutchopt params` lists them all)");
  CHECK(parameter_lookup_detail::EditDistance("kitten", "sitting") == 3);
  CHECK(parameter_lookup_detail::EditDistance("", "abc") == 3);
  CHECK(parameter_lookup_detail::EditDistance("same", "same") == 0);
}

TEST_CASE("column names: the parameter's unit with '*', '/' and '^' as '_'", "[parameters]") {
  // Units written here from model/spring.hpp, model/motor.hpp and model/lever.hpp.
  CHECK(ParameterColumnName("spring.preload") == "spring.preload_N");
  CHECK(ParameterColumnName("spring.stiffness") == "spring.stiffness_N_m");
  CHECK(ParameterColumnName("motor.torque_constant") == "motor.torque_constant_N_m_A");
  CHECK(ParameterColumnName("screw.kinetic_friction") == "screw.kinetic_friction_1");
  CHECK(ParameterColumnName("normal_force_N") == "normal_force_N");  // not a parameter: as it is
  CHECK(ColumnSafeUnit("kg*m^2/s") == "kg_m_2_s");
  CHECK(ColumnSafeUnit("N") == "N");
}

}  // namespace model_parameter_lookup_test
