// studies/io/toml_file.hpp: ParseTomlFile on files written into a unique temporary folder
// (values read back, a byte-order mark skipped, a syntax error and a hexadecimal, octal or
// binary integer refused as InputError naming file and line, too deep nesting, a missing
// file), and RefuseNonDecimalIntegers on the command line's tables.
#include <catch2/catch.hpp>

#include <fstream>
#include <string>

#include "studies/io/input_error.hpp"
#include "studies/io/toml_file.hpp"
#include "tests/support/input_error_of.hpp"
#include "tests/support/temporary_directory.hpp"

namespace studies_toml_file_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using clutchopt::InputError;
using clutchopt::ParseTomlFile;
using clutchopt::RefuseNonDecimalIntegers;
using clutchopt::testing::TemporaryDirectory;
using clutchopt::testing::InputErrorOf;

std::string WriteTomlText(const TemporaryDirectory& folder, const std::string& name, const std::string& text) {
  const std::string path = (folder / name).string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

TEST_CASE("ParseTomlFile reads a study file and skips a byte-order mark", "[toml_file]") {
  const TemporaryDirectory folder("toml_file");
  const std::string path = WriteTomlText(folder, "study.toml",
                                         "\xEF\xBB\xBFname = \"fig13\"\n[spring]\nstiffness = 25000.0\npoints = 41\n");
  const toml::table table = ParseTomlFile(path);
  CHECK(table["name"].value<std::string>() == std::optional<std::string>("fig13"));
  CHECK(table["spring"]["stiffness"].value<double>() == std::optional<double>(25000.0));
  CHECK(table["spring"]["points"].value<long long>() == std::optional<long long>(41));
}

TEST_CASE("ParseTomlFile names file and line of a syntax error", "[toml_file]") {
  const TemporaryDirectory folder("toml_file");
  const std::string path = WriteTomlText(folder, "broken.toml", "a = 1\nb = 2\nc = = 3\n");
  const std::string message = InputErrorOf([&] { ParseTomlFile(path); });
  CHECK(message.starts_with(path + ":3: TOML syntax error: "));
}

TEST_CASE("ParseTomlFile refuses integers written in hexadecimal octal or binary", "[toml_file]") {
  const TemporaryDirectory folder("toml_file");
  const std::string hex = WriteTomlText(folder, "hex.toml", "a = 1\n[doe]\nlevels = 0x10\n");
  CHECK(InputErrorOf([&] { ParseTomlFile(hex); }) ==
        hex + ":3: doe.levels: an integer written in hexadecimal; write it in decimal (16)");
  const std::string octal = WriteTomlText(folder, "octal.toml", "samples = 0o10\n");
  CHECK(InputErrorOf([&] { ParseTomlFile(octal); }) == octal + ":1: samples: an integer written in octal; write it in decimal (8)");
  const std::string binary = WriteTomlText(folder, "binary.toml", "\n\nlist = [1, 0b101]\n");
  CHECK(InputErrorOf([&] { ParseTomlFile(binary); }) ==
        binary + ":3: list[2]: an integer written in binary; write it in decimal (5)");
  // Decimal integers, also with underscores, pass.
  const std::string decimal = WriteTomlText(folder, "decimal.toml", "samples = 1_000\n");
  CHECK(ParseTomlFile(decimal)["samples"].value<long long>() == std::optional<long long>(1000));
}

TEST_CASE("RefuseNonDecimalIntegers says command line for a table without a file", "[toml_file]") {
  const toml::table set = toml::parse("population = 0x20\n");
  CHECK(InputErrorOf([&] { RefuseNonDecimalIntegers(set, "", "pareto"); }) ==
        "command line: pareto.population: an integer written in hexadecimal; write it in decimal (32)");
  CHECK(InputErrorOf([&] { RefuseNonDecimalIntegers(toml::parse("population = 32\n"), "", "pareto"); }).empty());
}

TEST_CASE("ParseTomlFile refuses nesting deeper than the limit and a missing file", "[toml_file]") {
  const TemporaryDirectory folder("toml_file");
  std::string deep = "a = ";
  for (int k = 0; k < 70; ++k) deep += "[";
  for (int k = 0; k < 70; ++k) deep += "]";
  const std::string path = WriteTomlText(folder, "deep.toml", "x = 1\n" + deep + "\n");
  const std::string message = InputErrorOf([&] { ParseTomlFile(path); });
  CHECK(message.starts_with(path + ":2: TOML nesting deeper than 64 levels"));
  const std::string missing = (folder / "missing.toml").string();
  CHECK(InputErrorOf([&] { ParseTomlFile(missing); }) == missing + ": cannot open the file (it does not exist)");
}

}  // namespace studies_toml_file_test
