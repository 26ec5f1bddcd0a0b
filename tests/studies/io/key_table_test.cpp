// studies/io/key_table.hpp: the docs' key table generated from a field list (type with
// unit, range, choices, required or the default, meaning), its markdown, and finding and
// replacing the table between its two markers in a page.
#include <catch2/catch.hpp>

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "studies/io/key_table.hpp"

namespace studies_key_table_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;

struct KeyTableSettings {
  int samples = 0;
  double step_s = 1e-3;
  bool verbose = true;
  std::string method = "sobol";
};

inline constexpr std::array<const char*, 2> kKeyTableMethods = {"latin-hypercube", "sobol"};

constexpr auto kKeyTableFields = [](KeyTableSettings& s, auto&& visit) {
  visit(s.samples, SettingInfo{.key = "samples", .lower = 2, .upper = 1000000, .presence = Presence::required,
                               .description = "the number of samples"});
  visit(s.step_s, SettingInfo{.key = "step_s", .unit = "s", .lower = 0.0, .upper = 1.0, .open_lower = true, .description = "the step"});
  visit(s.verbose, SettingInfo{.key = "verbose", .description = "print more"});
  visit(s.method, SettingInfo{.key = "method", .values = kKeyTableMethods, .description = "the design"});
  ReadBySection factors;
  visit(factors, SettingInfo{.key = "factors", .type = "array of tables", .description = "the inputs"});
};

TEST_CASE("KeyRows describes each key of a field list", "[key_table]") {
  const std::vector<KeyRow> rows = KeyRows<KeyTableSettings>(kKeyTableFields, "x[].");
  REQUIRE(rows.size() == 5);
  CHECK(rows[0].key == "x[].samples");
  CHECK(rows[0].type == "integer");
  CHECK(rows[0].range_default == "[2, 1000000]; required");
  CHECK(rows[0].meaning == "the number of samples");
  CHECK(rows[1].type == "number, s");
  CHECK(rows[1].range_default == "(0, 1]; default `0.001`");
  CHECK(rows[2].type == "bool");
  CHECK(rows[2].range_default == "default `true`");
  CHECK(rows[3].type == "string");
  CHECK(rows[3].range_default == "`latin-hypercube`, `sobol`; default `\"sobol\"`");
  CHECK(rows[4].type == "array of tables");
  CHECK(rows[4].range_default == "optional");
}

TEST_CASE("KeyTableMarkdown and the markers of a page", "[key_table]") {
  const std::string table = KeyTableMarkdown({KeyRow{"a", "integer", "[1, 2]", "what a is"}});
  CHECK(table == "| key | type, unit | range / default | meaning |\n|---|---|---|---|\n| `a` | integer | [1, 2] | what a is |\n");
  const std::string page = "# Doe\n\n" + KeyTableBegin("doe") + "old\n" + KeyTableEnd("doe") + "after\n";
  CHECK(KeyTableBegin("doe") == "<!-- keys of [[doe]]: generated from the code by `clutchopt section-keys`, do not edit -->\n");
  CHECK(KeyTableIn(page, "doe") == std::optional<std::string>("old\n"));
  CHECK_FALSE(KeyTableIn(page, "pareto").has_value());
  CHECK_FALSE(KeyTableIn("# x\n" + KeyTableBegin("doe") + "no end\n", "doe").has_value());
  const std::string rewritten = WithKeyTable(page, "doe", table);
  CHECK(rewritten == "# Doe\n\n" + KeyTableBegin("doe") + table + KeyTableEnd("doe") + "after\n");
  CHECK(KeyTableIn(rewritten, "doe") == std::optional<std::string>(table));
  CHECK(WithKeyTable(page, "pareto", table) == page);
}

}  // namespace studies_key_table_test
