// The key tables of docs/*.md are the ones generated from the kinds' field lists
// (studies/io/key_table.hpp, studies/section_key_docs.hpp), and a field list's entry reads,
// checks and documents its key as declared (studies/io/setting_fields.hpp).
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "studies/io/key_table.hpp"
#include "studies/io/setting_fields.hpp"
#include "studies/io/toml_fields.hpp"
#include "studies/section_key_docs.hpp"
#include "tests/support/clutchopt_cli.hpp"
#include "tests/support/temporary_directory.hpp"

namespace docs_key_tables_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;
using namespace clutchopt::testing;  // ReadTextFile, RunClutchopt, TemporaryDirectory

namespace fs = std::filesystem;

void WriteTextFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// A small settings struct and its field list, with every kind of member.
enum class Colour { red, green, blue };
constexpr const char* kColourNames[] = {"red", "green", "blue"};
struct Settings {
  std::string name;
  Colour colour = Colour::green;
  std::int64_t count = 0;
  double width = 0.25;
  std::optional<double> limit;
  std::optional<std::string> label;
  bool verbose = false;
};
constexpr auto kSettingsFields = [](Settings& s, auto&& visit) {
  visit(s.name, SettingInfo{.key = "name", .presence = Presence::required, .description = "the name"});
  visit(s.colour, SettingInfo{.key = "colour", .values = kColourNames, .description = "a colour"});
  visit(s.count, SettingInfo{.key = "count", .lower = 2, .upper = 50, .presence = Presence::required, .description = "the count"});
  visit(s.width, SettingInfo{.key = "width", .unit = "m", .lower = 0, .upper = 1, .open_lower = true, .description = "a width"});
  visit(s.limit, SettingInfo{.key = "limit", .description = "a bound"});
  visit(s.label, SettingInfo{.key = "label", .description = "a label"});
  visit(s.verbose, SettingInfo{.key = "verbose", .description = "talk"});
  ReadBySection by_section;
  visit(by_section, SettingInfo{.key = "items", .type = "array of tables", .presence = Presence::by_rule, .description = "items"});
};

// Reads `text` as the table [[test]] of "t.toml" (its keys from line 2 on); the message of the
// InputError, or "".
std::string ReadMessage(const std::string& text, Settings* settings = nullptr) {
  const toml::table root = toml::parse("[[test]]\n" + text);
  const TomlContext context{*root["test"][0].as_table(), "t.toml", "test[1]"};
  Settings read;
  try {
    ReadSettings(context, read, kSettingsFields);
  } catch (const InputError& error) {
    return error.what();
  }
  if (settings) *settings = read;
  return "";
}

TEST_CASE("a field list reads every kind of key with its declared type, range, values and presence", "[docs]") {
  Settings s;
  REQUIRE(ReadMessage("name = \"a\"\ncolour = \"blue\"\ncount = 50\nwidth = 1.0\nlimit = -3.5\nlabel = \"\"\nverbose = true\n", &s).empty());
  CHECK(s.name == "a");
  CHECK(s.colour == Colour::blue);
  CHECK(s.count == 50);
  CHECK(s.width == 1.0);
  CHECK(s.limit == std::optional<double>(-3.5));
  CHECK(s.label == std::optional<std::string>(""));
  CHECK(s.verbose);
  // Absent optional keys keep the member's default.
  REQUIRE(ReadMessage("name = \"b\"\ncount = 2\n", &s).empty());
  CHECK(s.colour == Colour::green);
  CHECK(s.width == 0.25);
  CHECK_FALSE(s.limit.has_value());
  CHECK_FALSE(s.label.has_value());
  // The messages, file:line: field: what.
  CHECK(ReadMessage("count = 3\n") == "t.toml:1: test[1].name: missing; a string is required");
  CHECK(ReadMessage("name = \"a\"\n") == "t.toml:1: test[1].count: missing; the count is required, allowed [2, 50]");
  CHECK(ReadMessage("name = \"a\"\ncount = 3\ncolour = \"pink\"\n") == "t.toml:4: test[1].colour: 'pink'; expected red, green or blue");
  CHECK(ReadMessage("name = \"a\"\ncount = 51\n") == "t.toml:3: test[1].count: 51 is out of range; allowed [2, 50]");
  CHECK(ReadMessage("name = \"a\"\ncount = 3\nwidth = 0.0\n") == "t.toml:4: test[1].width: 0 is out of range; allowed (0, 1] m");
  CHECK(ReadMessage("name = 1\ncount = 3\n") == "t.toml:2: test[1].name: expected a string");
  CHECK(ReadMessage("name = \"a\"\ncount = 3\nlabel = 2\n") == "t.toml:4: test[1].label: expected a string");
  CHECK(ReadMessage("name = \"a\"\ncount = 3\ncolor = 2\n") ==
        "t.toml:4: test[1].color: unknown key; expected one of: name, colour, count, width, limit, label, verbose, items");
  // A key the section reads itself is allowed and left alone.
  CHECK(ReadMessage("name = \"a\"\ncount = 3\nitems = [1, 2]\n").empty());
  CHECK(FieldInfoOf<Settings>(kSettingsFields, "count").upper == 50.0);
  CHECK_THROWS_AS(FieldInfoOf<Settings>(kSettingsFields, "nothing"), std::logic_error);
}

TEST_CASE("a range bounded on one side reads as an inequality in messages and key tables", "[docs]") {
  constexpr double infinity = std::numeric_limits<double>::infinity();
  CHECK(setting_fields::AllowedRange(SettingInfo{.key = "t", .unit = "s", .lower = 0, .upper = infinity, .open_lower = true}, false) ==
        "> 0 s");
  CHECK(setting_fields::RangeText(SettingInfo{.key = "k", .lower = 2, .upper = infinity}, true) == ">= 2");
  CHECK(setting_fields::RangeText(SettingInfo{.key = "x", .lower = -infinity, .upper = 1.5, .open_upper = true}, false) == "< 1.5");
  CHECK(setting_fields::RangeText(SettingInfo{.key = "x", .lower = -infinity, .upper = 1.5}, false) == "<= 1.5");
  CHECK(setting_fields::RangeText(SettingInfo{.key = "x", .lower = 0, .upper = 1.5, .open_upper = true}, false) == "[0, 1.5)");
  const toml::table root = toml::parse("[[test]]\nt = 0.0\n");
  const TomlContext context{*root["test"][0].as_table(), "t.toml", "test[1]"};
  double t = 1.0;
  CHECK_THROWS_WITH(setting_fields::Read(context, t, SettingInfo{.key = "t", .unit = "s", .lower = 0, .upper = infinity, .open_lower = true}),
                    "t.toml:2: test[1].t: 0 is out of range; allowed > 0 s");
}

TEST_CASE("a '|' in a key table's cell is escaped so that the row keeps its four cells", "[docs]") {
  const std::string table = KeyTableMarkdown({KeyRow{"scale", "number", ">= 0", "0: max(|lower|, |upper|)"}});
  CHECK(table == "| key | type, unit | range / default | meaning |\n|---|---|---|---|\n"
                 "| `scale` | number | >= 0 | 0: max(\\|lower\\|, \\|upper\\|) |\n");
}

TEST_CASE("a field list's key table shows each key's type, unit, range, values, default and meaning", "[docs]") {
  const std::string expected =
      "| key | type, unit | range / default | meaning |\n"
      "|---|---|---|---|\n"
      "| `x.name` | string | required | the name |\n"
      "| `x.colour` | string | `red`, `green`, `blue`; default `\"green\"` | a colour |\n"
      "| `x.count` | integer | [2, 50]; required | the count |\n"
      "| `x.width` | number, m | (0, 1]; default `0.25` | a width |\n"
      "| `x.limit` | number | optional | a bound |\n"
      "| `x.label` | string | optional | a label |\n"
      "| `x.verbose` | bool | default `false` | talk |\n"
      "| `x.items` | array of tables |  | items |\n";
  CHECK(KeyTableMarkdown(KeyRows<Settings>(kSettingsFields, "x.")) == expected);
}

TEST_CASE("the key tables of docs/*.md equal the ones generated from the kinds' field lists", "[docs]") {
  const auto tables = GeneratedKeyTables();
  for (const char* kind : {"doe", "montecarlo", "sensitivity", "optimize", "robust", "pareto", "simulation", "upshift", "fit", "report",
                           "optimum_surface", "surface", "quasi_static"}) {
    CAPTURE(kind);
    CHECK(tables.count(kind) == 1);
  }
  const KeyTablesInDocs found = CompareKeyTables((fs::path(CLUTCHOPT_SOURCE_DIR) / "docs").string(), false);
  std::string listed;
  for (const auto& table : found.differing) listed += table + "\n";
  for (const auto& kind : found.missing) listed += "[[" + kind + "]]: no page holds its markers\n";
  INFO(listed << "(run `clutchopt section-keys --write docs` after changing a field list)");
  CHECK(found.differing.empty());
  CHECK(found.missing.empty());
}

TEST_CASE("a key table that differs from the code is found, and section-keys --write rewrites only it", "[docs]") {
  const TemporaryDirectory folder("key_tables");
  const fs::path docs = folder / "docs";
  fs::create_directory(docs);
  const std::string page = ReadTextFile(fs::path(CLUTCHOPT_SOURCE_DIR) / "docs" / "doe.md");
  const auto table = KeyTableIn(page, "doe");
  REQUIRE(table.has_value());
  const std::string row = "| `name` | string | required |";
  REQUIRE(table->find(row) != std::string::npos);
  std::string changed = page;
  changed.replace(changed.find(row), row.size(), "| `name` | string | optional |");
  WriteTextFile(docs / "doe.md", changed);

  KeyTablesInDocs found = CompareKeyTables(docs.string(), false);
  CHECK(found.differing == std::vector<std::string>{(docs / "doe.md").string() + ": [[doe]]"});
  CHECK(std::find(found.missing.begin(), found.missing.end(), "montecarlo") != found.missing.end());
  CHECK(ReadTextFile(docs / "doe.md") == changed);  // only checked
  CHECK(RunClutchopt("section-keys docs", folder.path()).exit_code == 1);
  CHECK(RunClutchopt("section-keys --write docs", folder.path()).exit_code == 1);  // montecarlo's page is missing
  CHECK(ReadTextFile(docs / "doe.md") == page);  // rewritten: the text around the table as it was
  found = CompareKeyTables(docs.string(), false);
  CHECK(found.differing.empty());
  CHECK(RunClutchopt("section-keys " + (fs::path(CLUTCHOPT_SOURCE_DIR) / "docs").string(), folder.path()).exit_code == 0);
}

}  // namespace docs_key_tables_test
