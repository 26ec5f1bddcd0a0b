// Replays fuzz/parameter_file_fuzzer.cpp (linked in) under the test preset's ASan+UBSan:
// fuzz/corpus/parameter_file/ and studies/*.toml, plus 300 seeded mutations of each.
// Not coverage-guided fuzzing (that is scripts/fuzz.sh): see tests/support/fuzz_replay.hpp.
#include <catch2/catch.hpp>

#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "tests/support/fuzz_replay.hpp"

namespace fuzz_parameter_file_replay_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

namespace {

std::vector<clutchopt::testing::FuzzSeed> ParameterSeeds() {
  const std::filesystem::path source(CLUTCHOPT_SOURCE_DIR);
  std::vector<clutchopt::testing::FuzzSeed> seeds = clutchopt::testing::ReadSeeds(source / "fuzz/corpus/parameter_file");
  for (auto& seed : clutchopt::testing::ReadSeeds(source / "studies", ".toml")) seeds.push_back(std::move(seed));
  return seeds;
}

}  // namespace

TEST_CASE("the parameter file fuzz target survives its corpus and seeded mutations", "[fuzz]") {
  const auto seeds = ParameterSeeds();
  REQUIRE(seeds.size() >= 3);  // the corpus and the shipped studies were found
  const std::size_t mutations_per_seed = 300;
  CHECK(clutchopt::testing::ReplayThroughFuzzTarget(seeds, mutations_per_seed, 20261215u) ==
        seeds.size() * (1 + mutations_per_seed));
}

TEST_CASE("the replay mutations are the same on every run and change the input", "[fuzz]") {
  const std::string seed = "[spring]\npreload = 3000\n";
  std::mt19937 first(7u), second(7u);
  std::size_t changed = 0;
  for (int mutation = 0; mutation < 100; ++mutation) {
    const std::string a = clutchopt::testing::Mutate(seed, "other = 1\n", first);
    CHECK(a == clutchopt::testing::Mutate(seed, "other = 1\n", second));
    if (a != seed) ++changed;
  }
  CHECK(changed >= 90);  // only an edit at the very end (a flip or deletion past the last byte) is a no-op
}

}  // namespace fuzz_parameter_file_replay_test
