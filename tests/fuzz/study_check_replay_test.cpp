// Replays fuzz/study_check_fuzzer.cpp (linked in) under the test preset's ASan+UBSan:
// fuzz/corpus/study_check/ and studies/*.toml, plus 40 seeded mutations of each.
// Not coverage-guided fuzzing (that is scripts/fuzz.sh): see tests/support/fuzz_replay.hpp.
#include <catch2/catch.hpp>

#include <filesystem>
#include <vector>

#include "tests/support/fuzz_replay.hpp"

namespace fuzz_study_check_replay_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

namespace {

std::vector<clutchopt::testing::FuzzSeed> StudySeeds() {
  const std::filesystem::path source(CLUTCHOPT_SOURCE_DIR);
  std::vector<clutchopt::testing::FuzzSeed> seeds = clutchopt::testing::ReadSeeds(source / "studies", ".toml");
  if (std::filesystem::is_directory(source / "fuzz/corpus/study_check"))
    for (auto& seed : clutchopt::testing::ReadSeeds(source / "fuzz/corpus/study_check")) seeds.push_back(std::move(seed));
  return seeds;
}

}  // namespace

TEST_CASE("the study check fuzz target survives its corpus and seeded mutations", "[fuzz]") {
  const auto seeds = StudySeeds();
  REQUIRE(seeds.size() >= 10);  // the shipped studies were found
  const std::size_t mutations_per_seed = 40;
  CHECK(clutchopt::testing::ReplayThroughFuzzTarget(seeds, mutations_per_seed, 20261215u) ==
        seeds.size() * (1 + mutations_per_seed));
}

}  // namespace fuzz_study_check_replay_test
