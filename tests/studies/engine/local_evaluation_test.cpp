// studies/engine/local_evaluation.hpp: PendingCases hands out each id once, also in chunks
// and after Close() none; LocalEvaluation on 3 threads evaluates every pending case exactly
// once (y = 3 x, checked per id), records failures and non-finite outputs as failed, names
// its workers with the prefix, and Stop() starts no case after it.
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "studies/engine/case_section.hpp"
#include "studies/engine/local_evaluation.hpp"

namespace studies_local_evaluation_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt::engine;

// y = 3 x with x = id / 2; id 5 throws, id 7 returns NaN.
class TripleCases : public CaseSection {
 public:
  std::vector<std::string> InputColumns() const override { return {"x_m"}; }
  std::vector<std::string> OutputColumns() const override { return {"y_m"}; }
  std::int64_t CaseCount() const override { return 40; }
  std::vector<double> CaseInputs(std::int64_t id) const override { return {0.5 * static_cast<double>(id)}; }
  std::vector<double> Evaluate(std::int64_t id, const std::vector<double>& inputs) const override {
    ++evaluations[static_cast<std::size_t>(id)];
    if (id == 5) throw std::runtime_error("case 5 diverged");
    if (id == 7) return {std::numeric_limits<double>::quiet_NaN()};
    return {3.0 * inputs[0]};
  }
  std::string Signature() const override { return "triple"; }
  mutable std::atomic<int> evaluations[40];
};

TEST_CASE("PendingCases hands out each id once", "[local_evaluation]") {
  PendingCases pending({4, 9, 2, 7, 1});
  CHECK(pending.size() == 5);
  CHECK(pending.Remaining() == 5);
  CHECK(pending.Take() == 0);
  CHECK(pending.id(0) == 4);
  CHECK(pending.Take(3) == 1);  // positions 1, 2, 3
  CHECK(pending.Remaining() == 1);
  CHECK(pending.Take(3) == 4);  // position 4 valid, 5 and 6 beyond size()
  CHECK(pending.Remaining() == 0);
  PendingCases closed({1, 2});
  closed.Close();
  CHECK(closed.Remaining() == 0);
  CHECK(closed.Take() >= closed.size());
}

TEST_CASE("LocalEvaluation evaluates every pending case once on its threads", "[local_evaluation]") {
  TripleCases section;
  std::vector<std::int64_t> ids;
  for (std::int64_t id = 39; id >= 0; --id) ids.push_back(id);  // any order
  PendingCases pending(ids);
  std::vector<CaseRecord> records;
  {
    LocalEvaluation local(section, pending, 3, "thread ");
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (records.size() < ids.size() && std::chrono::steady_clock::now() < deadline)
      local.Collect(records, std::chrono::milliseconds(50));
    local.Stop();
    local.Stop();  // idempotent
    local.Collect(records, std::chrono::milliseconds(0));
  }
  REQUIRE(records.size() == 40);
  std::map<std::int64_t, const CaseRecord*> by_id;
  for (const auto& r : records) by_id[r.id] = &r;
  REQUIRE(by_id.size() == 40);  // no id twice
  for (int id = 0; id < 40; ++id) {
    INFO("case " << id);
    CHECK(section.evaluations[id].load() == 1);
    const CaseRecord& r = *by_id.at(id);
    CHECK(r.inputs == std::vector<double>{0.5 * id});
    CHECK((r.worker == "thread 1" || r.worker == "thread 2" || r.worker == "thread 3"));
    if (id == 5) {
      CHECK_FALSE(r.done);
      CHECK(r.error == "case 5 diverged");
    } else if (id == 7) {
      CHECK_FALSE(r.done);
      CHECK(r.error.starts_with("output y_m is not finite"));
    } else {
      CHECK(r.done);
      CHECK(r.outputs == std::vector<double>{1.5 * id});
    }
  }
}

TEST_CASE("LocalEvaluation starts nothing for a closed round", "[local_evaluation]") {
  TripleCases section;
  PendingCases pending({0, 1, 2, 3});
  pending.Close();
  std::vector<CaseRecord> records;
  {
    LocalEvaluation local(section, pending, 2, "thread ");
    local.Stop();
    local.Collect(records, std::chrono::milliseconds(0));
  }
  CHECK(records.empty());
  for (int id = 0; id < 4; ++id) CHECK(section.evaluations[id].load() == 0);
  PendingCases none(std::vector<std::int64_t>{});
  LocalEvaluation idle(section, none, 4, "thread ");  // no workers for no cases
  std::vector<CaseRecord> nothing;
  idle.Collect(nothing, std::chrono::milliseconds(0));
  CHECK(nothing.empty());
}

}  // namespace studies_local_evaluation_test
