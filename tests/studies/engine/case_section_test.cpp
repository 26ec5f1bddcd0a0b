// studies/engine/case_section.hpp: the default RunRounds runs one round of every id
// 0 .. CaseCount() - 1 in order, and returns what the round runner returns; a CaseRecord's
// defaults.
#include <catch2/catch.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "studies/engine/case_section.hpp"

namespace studies_case_section_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt::engine;

class FourCases : public CaseSection {
 public:
  std::vector<std::string> InputColumns() const override { return {"x_m"}; }
  std::vector<std::string> OutputColumns() const override { return {"y_m"}; }
  std::int64_t CaseCount() const override { return 4; }
  std::vector<double> CaseInputs(std::int64_t id) const override { return {static_cast<double>(id)}; }
  std::vector<double> Evaluate(std::int64_t, const std::vector<double>& inputs) const override { return {2 * inputs[0]}; }
  std::string Signature() const override { return "four"; }
};

TEST_CASE("the default RunRounds runs one round of every case", "[case_section]") {
  FourCases section;
  int rounds = 0;
  const auto records = section.RunRounds([&](const std::vector<std::int64_t>& ids) {
    ++rounds;
    CHECK(ids == std::vector<std::int64_t>{0, 1, 2, 3});
    std::vector<CaseRecord> out;
    for (const auto id : ids) {
      CaseRecord r;
      r.id = id;
      r.done = true;
      r.inputs = section.CaseInputs(id);
      r.outputs = section.Evaluate(id, r.inputs);
      out.push_back(r);
    }
    return out;
  });
  CHECK(rounds == 1);
  REQUIRE(records.size() == 4);
  CHECK(records[3].outputs == std::vector<double>{6.0});
  const CaseRecord blank;
  CHECK_FALSE(blank.done);
  CHECK(blank.id == 0);
  CHECK(blank.seconds == 0.0);
  CHECK(blank.outputs.empty());
}

}  // namespace studies_case_section_test
