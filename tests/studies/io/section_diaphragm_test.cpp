// A named diaphragm below the study keeps the user's explicit diaphragm values
// (studies/io/section_diaphragm.hpp): which values count as the user's, the diaphragm they
// give, the refusals and what summary.json records. Expected values are the named
// diaphragms' own (model/diaphragm.hpp) and the values set here.
#include <catch2/catch.hpp>

#include <string>

#include "model/diaphragm.hpp"
#include "studies/io/section_diaphragm.hpp"
#include "tests/support/input_error_of.hpp"

namespace studies_section_diaphragm_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;

namespace {

// The study's parameters with diaphragm.valid_travel_max set by --set and the kiss point
// by a fit, as ParameterBuilder records them.
ResolvedParameters WithSetAndFitted() {
  ResolvedParameters p;
  p.params.diaphragm.valid_travel_max = 5e-3;
  p.origin["diaphragm.valid_travel_max"] = "--set";
  p.params.diaphragm.kiss_point = 1.2e-3;
  p.origin["diaphragm.kiss_point"] = "p.toml:1 (diaphragm_fit fit.json)";
  p.params.spring.preload = 2000.0;
  p.origin["spring.preload"] = "--set";
  return p;
}

}  // namespace

TEST_CASE("UserDiaphragm holds the diaphragm values the user set, not a fit's or another group's", "[section_diaphragm]") {
  const UserDiaphragmValues user = UserDiaphragm(WithSetAndFitted());
  REQUIRE(user.fields.size() == 1);
  CHECK(user.fields[0].first == "valid_travel_max");
  CHECK(user.fields[0].second == 5e-3);
}

TEST_CASE("SectionDiaphragm is the named laws with the user's values on top", "[section_diaphragm]") {
  ResolvedParameters p;
  p.params.diaphragm.valid_travel_max = 9e-3;
  p.origin["diaphragm.valid_travel_max"] = "study.toml:3";
  const DiaphragmParams<double> downward = DownwardDiaphragm<double>();
  const DiaphragmParams<double> named = SectionDiaphragm(p, "downward");
  CHECK(named.valid_travel_max == 9e-3);  // the user's, not downward's 8.5 mm
  CHECK(named.piston_force_coefficients == downward.piston_force_coefficients);
  CHECK(named.kiss_point == downward.kiss_point);
  // Nothing set: the named diaphragm as it is.
  CHECK(SectionDiaphragm(ResolvedParameters{}, "downward").valid_travel_max == downward.valid_travel_max);
  const Json json = SectionDiaphragmJson(p, "downward");
  CHECK(json["name"] == "downward");
  CHECK(json["fields"]["diaphragm.valid_travel_max"]["value"].get<double>() == 9e-3);
  CHECK(json["fields"]["diaphragm.valid_travel_max"]["set_by"] == "study.toml:3");
  CHECK(json["fields"]["diaphragm.kiss_point"]["set_by"] == "diaphragm = \"downward\"");
}

TEST_CASE("CheckSectionDiaphragm refuses a name with a fitted diaphragm and a value the laws cannot take", "[section_diaphragm]") {
  CHECK(testing::InputErrorOf([] { CheckSectionDiaphragm(WithSetAndFitted(), "upward", "s.toml:7: simulation[1].variants[1].diaphragm"); }) ==
        "s.toml:7: simulation[1].variants[1].diaphragm = \"upward\": conflicts with the study's diaphragm_fit at p.toml:1 "
        "(diaphragm_fit fit.json), which sets diaphragm.kiss_point; a named diaphragm would replace the fitted laws; "
        "allowed: a named diaphragm or a diaphragm_fit, not both (remove one of the two)");
  ResolvedParameters past;  // the user's kiss point 9 mm, past downward's valid travel 8.5 mm
  past.params.diaphragm.kiss_point = 9e-3;
  past.origin["diaphragm.kiss_point"] = "--set";
  CHECK(testing::InputErrorOf([&] { CheckSectionDiaphragm(past, "downward", "o.toml:9: optimize[1].scenario[1].diaphragm", false); }) ==
        "o.toml:9: optimize[1].scenario[1].diaphragm = \"downward\" (the default): the downward diaphragm with "
        "diaphragm.kiss_point set at --set: diaphragm.kiss_point: kiss point 0.009 m must be below diaphragm.valid_travel_max = "
        "0.0085 m");
  CHECK(testing::InputErrorOf([&] { CheckSectionDiaphragm(past, "upward", "x"); }, "accepted") == "accepted");  // 9 mm < 10 mm
}

}  // namespace studies_section_diaphragm_test
