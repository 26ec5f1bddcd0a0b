// studies/io/report_page_assets.hpp: the script and style sheet compiled into clutchopt are
// byte for byte the files of studies/io/report_page_assets/ (embed_report_page_assets.cmake).
#include <catch2/catch.hpp>

#include <string>

#include "studies/io/report_page_assets.hpp"
#include "tests/support/text_file.hpp"

namespace studies_report_page_assets_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

std::string AssetFileText(const std::string& name) {
  return clutchopt::testing::ReadTextFile(std::string(CLUTCHOPT_SOURCE_DIR) + "/studies/io/report_page_assets/" + name);
}

TEST_CASE("the embedded report page assets are the asset files", "[report_page_assets]") {
  const std::string script = AssetFileText("report.js"), style = AssetFileText("report.css");
  REQUIRE(!script.empty());
  REQUIRE(!style.empty());
  CHECK(std::string(clutchopt::ReportPageScript()) == script);
  CHECK(std::string(clutchopt::ReportPageStyle()) == style);
  CHECK(script.find("</script") == std::string::npos);  // the embedding refuses it
}

}  // namespace studies_report_page_assets_test
