// Every relative link and image of the documentation resolves: README.md, docs/*.md,
// results/README.md and the reproduction report, each relative to its own folder.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>
#include <vector>
#include "tests/support/text_file.hpp"

namespace docs_links_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

namespace fs = std::filesystem;
using clutchopt::testing::ReadTextFile;

namespace {

// The targets of the Markdown links "[text](target)" and images "![alt](target)" of `text`
// that point into the repository (no scheme, no pure #anchor), without their #anchor.
std::vector<std::string> RelativeTargets(const std::string& text) {
  std::vector<std::string> targets;
  for (auto at = text.find("]("); at != std::string::npos; at = text.find("](", at + 2)) {
    const auto end = text.find(')', at + 2);
    if (end == std::string::npos) break;
    std::string target = text.substr(at + 2, end - at - 2);
    if (target.empty() || target.find("://") != std::string::npos || target.rfind("mailto:", 0) == 0 || target[0] == '#' ||
        target.find(' ') != std::string::npos)
      continue;
    if (const auto hash = target.find('#'); hash != std::string::npos) target.erase(hash);
    targets.push_back(target);
  }
  return targets;
}

}  // namespace

TEST_CASE("the link scanner finds links and images and skips web addresses and anchors", "[docs]") {
  CHECK(RelativeTargets("see [a](docs/a.md#part), ![b](b.png), [c](https://x.org/y), [d](#top)") ==
        std::vector<std::string>{"docs/a.md", "b.png"});
}

TEST_CASE("every relative link and image of the documentation resolves", "[docs]") {
  const fs::path source(CLUTCHOPT_SOURCE_DIR);
  std::vector<fs::path> pages = {source / "README.md", source / "results" / "README.md",
                                 source / "results" / "paper" / "REPORT.md"};
  for (const auto& entry : fs::directory_iterator(source / "docs"))
    if (entry.path().extension() == ".md") pages.push_back(entry.path());
  int links = 0;
  for (const auto& page : pages) {
    INFO(page.string());
    REQUIRE(fs::is_regular_file(page));
    for (const auto& target : RelativeTargets(ReadTextFile(page))) {
      INFO(target);
      CHECK(fs::exists(page.parent_path() / target));
      ++links;
    }
  }
  CHECK(links > 50);
}

}  // namespace docs_links_test
