// Replay of a libFuzzer target inside a Catch2 test (g++, the test preset's ASan+UBSan):
// the seed inputs (fuzz/corpus/NAME/ plus the shipped files) and a fixed number of
// deterministic mutations of each are passed to the target's LLVMFuzzerTestOneInput.
// This is a replay, not coverage-guided fuzzing: the mutations are blind (seeded
// std::mt19937, the same every run) and nothing learns from coverage. The coverage-guided
// runs are scripts/fuzz.sh. A crash, sanitizer report or Violation() aborts the test
// executable (ctest reports the test failed); an exception the target lets escape fails
// the REQUIRE_NOTHROW below and names the input.
// Hand-written mutator: libFuzzer's own mutator is only available linked with
// -fsanitize=fuzzer (clang), which the g++ test build cannot use.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size);

namespace clutchopt::testing {

struct FuzzSeed {
  std::string name;
  std::string bytes;
};

/// Every regular file in `folder` whose name ends in `extension` (all files if empty), by name.
inline std::vector<FuzzSeed> ReadSeeds(const std::filesystem::path& folder, const std::string& extension = "") {
  std::vector<FuzzSeed> seeds;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (!entry.is_regular_file()) continue;
    if (!extension.empty() && entry.path().extension() != extension) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    seeds.push_back({entry.path().filename().string(), std::string(std::istreambuf_iterator<char>(in), {})});
  }
  std::sort(seeds.begin(), seeds.end(), [](const FuzzSeed& a, const FuzzSeed& b) { return a.name < b.name; });
  return seeds;
}

/// One blind mutation of `input`: 1 to 4 edits, each a byte flip, an inserted token, a
/// deleted or duplicated span, or a span spliced in from `other`.
inline std::string Mutate(std::string input, const std::string& other, std::mt19937& random) {
  static const std::vector<std::string> tokens = {
      "[", "]", "[[", "]]", "=", "\"", "'", ",", ".", "\n", "#", "{", "}", std::string(1, '\0'), "-", "+", "_mm",
      "0", "-1", "1e308", "-1e308", "1e-320", "nan", "inf", "-inf", "0x7fffffffffffffff",
      "9223372036854775808", "1979-05-27T07:32:00Z", "true", "\"\"\"", "\\u0000", "\xff\xfe"};
  const auto pick = [&random](std::size_t count) {
    return count == 0 ? std::size_t{0} : std::uniform_int_distribution<std::size_t>(0, count - 1)(random);
  };
  const std::size_t edits = 1 + pick(4);
  for (std::size_t edit = 0; edit < edits; ++edit) {
    const std::size_t at = pick(input.size() + 1);
    const std::size_t span = 1 + pick(std::min<std::size_t>(16, input.size() + 1));
    switch (pick(5)) {
      case 0:
        if (at < input.size()) input[at] = static_cast<char>(input[at] ^ static_cast<char>(1u << pick(8)));
        break;
      case 1: {
        input.insert(at, tokens[pick(tokens.size())]);
        break;
      }
      case 2:
        if (at < input.size()) input.erase(at, span);
        break;
      case 3:
        if (at < input.size()) input.insert(at, input.substr(at, span));
        break;
      default:
        if (!other.empty()) {
          const std::size_t from = pick(other.size());
          input.insert(at, other.substr(from, 1 + pick(std::min<std::size_t>(64, other.size() - from))));
        }
    }
  }
  return input;
}

/// Runs every seed, then `mutations_per_seed` mutations of each; returns the number of inputs run.
inline std::size_t ReplayThroughFuzzTarget(const std::vector<FuzzSeed>& seeds, std::size_t mutations_per_seed,
                                           std::uint32_t random_seed) {
  const auto run = [](const std::string& what, const std::string& bytes) {
    INFO("input: " << what << " (" << bytes.size() << " bytes)");
    REQUIRE_NOTHROW(LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
  };
  std::size_t executed = 0;
  for (const FuzzSeed& seed : seeds) run(seed.name, seed.bytes), ++executed;
  std::mt19937 random(random_seed);
  for (std::size_t index = 0; index < seeds.size(); ++index) {
    const std::string& other = seeds[(index + 1) % seeds.size()].bytes;
    for (std::size_t mutation = 0; mutation < mutations_per_seed; ++mutation) {
      const std::string mutated = Mutate(seeds[index].bytes, other, random);
      std::ostringstream name;
      name << seeds[index].name << " mutation " << mutation;
      run(name.str(), mutated);
      ++executed;
    }
  }
  return executed;
}

}  // namespace clutchopt::testing
