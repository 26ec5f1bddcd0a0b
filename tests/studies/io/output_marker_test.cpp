// studies/io/output_marker.hpp in a unique temporary folder: the list of entries Commit()
// records (sorted, folders with '/', the marker left out, the same on a re-run), the
// refusal of an entry it does not list (a file, a folder counted once, a file at depth, a
// file put there while the run worked: Commit refuses and keeps the target), a marker
// without a list (an older clutchopt's: replaced as a whole), a damaged list refused, and
// the entry `clutchopt page` adds.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "studies/io/input_error.hpp"
#include "studies/io/json.hpp"
#include "studies/io/output_directory.hpp"
#include "studies/io/output_marker.hpp"
#include "tests/support/input_error_of.hpp"
#include "tests/support/temporary_directory.hpp"
#include "tests/support/text_file.hpp"

namespace studies_output_marker_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;
using namespace clutchopt::testing;  // TemporaryDirectory, ReadTextFile, WriteTextFile
namespace fs = std::filesystem;

namespace {

// A clutchopt output at `target` holding a.csv, plots/b.svg and plots/deep/c.txt, committed.
void CommitThreeFiles(const fs::path& target) {
  OutputDirectory out(target, "clutchopt test");
  out.Write("plots/deep/c.txt", "c\n");
  out.Write("a.csv", "x_m\n1\n");
  out.Write("plots/b.svg", "<svg/>\n");
  out.Commit();
}

const std::vector<std::string> kThreeFilesEntries = {"a.csv", "plots/", "plots/b.svg", "plots/deep/", "plots/deep/c.txt"};

// The refusal for `first` (as the message shows it) and `more` further entries in `target`.
std::string Refusal(const fs::path& target, const std::string& first, std::size_t more, bool folder = false) {
  const std::string shown = "'" + (target / first).string() + "'";
  const std::string them = more > 0 ? "them" : "it";
  return "output folder '" + target.string() + "': holds " + (folder ? "the folder " : "") + shown +
         ", which clutchopt did not write (its .clutchopt-output does not list it)" +
         (more > 0 ? ", and " + std::to_string(more) + (more == 1 ? " more entry" : " more entries") + " clutchopt did not write" : "") +
         "; replacing the folder would delete " + them + "; nothing was changed; allowed: a folder that holds only what "
         "clutchopt wrote into it: move " + shown + (more > 0 ? " and the others" : "") + " out of the folder or delete " +
         them + ", then run again";
}

}  // namespace

TEST_CASE("Commit records every entry it wrote in the marker, the same on a re-run", "[output_marker][data-loss]") {
  const TemporaryDirectory folder("output_marker");
  const fs::path target = folder / "run";
  CommitThreeFiles(target);
  const Json marker = Json::parse(ReadTextFile(target / kOutputMarkerName));
  CHECK(marker["entries"] == Json(kThreeFilesEntries));
  CHECK(RecordedOutputEntries(target) == kThreeFilesEntries);
  CHECK(OutputEntries(target) == kThreeFilesEntries);  // the marker itself is not listed
  const std::string first = ReadTextFile(target / kOutputMarkerName);
  CommitThreeFiles(target);  // replaced: it holds only what it wrote
  CHECK(ReadTextFile(target / kOutputMarkerName) == first);
  CHECK(first.find("entries") != std::string::npos);
  CHECK(OutputMarkerText("clutchopt test", kThreeFilesEntries) == first);
}

TEST_CASE("an entry the marker does not list is refused before any work and nothing changes", "[output_marker][data-loss]") {
  const TemporaryDirectory folder("output_marker");
  const fs::path target = folder / "run";
  CommitThreeFiles(target);
  const std::string marker = ReadTextFile(target / kOutputMarkerName);
  // A file at the top, a file at depth in a folder clutchopt wrote, a folder of the user's.
  WriteTextFile(target / "plots/deep/notes.sqlite", "SQLite format 3");
  CHECK(InputErrorOf([&] { OutputDirectory out(target); }) == Refusal(target, "plots/deep/notes.sqlite", 0));
  WriteTextFile(target / "mine/a.txt", "a\n");
  WriteTextFile(target / "mine/b/c.txt", "c\n");  // inside an unlisted folder: the folder counts once
  CHECK(InputErrorOf([&] { OutputDirectory out(target); }) == Refusal(target, "mine", 1, true));
  WriteTextFile(target / "00.txt", "first in sorted order\n");
  CHECK(InputErrorOf([&] { OutputDirectory out(target); }) == Refusal(target, "00.txt", 2));
  CHECK(ReadTextFile(target / "plots/deep/notes.sqlite") == "SQLite format 3");
  CHECK(ReadTextFile(target / kOutputMarkerName) == marker);
  // A file where clutchopt wrote a folder: "plots" is listed as a folder only.
  fs::remove_all(target / "mine");
  fs::remove(target / "00.txt");
  fs::remove(target / "plots/deep/notes.sqlite");
  fs::remove_all(target / "plots");
  WriteTextFile(target / "plots", "a file now\n");
  CHECK(InputErrorOf([&] { OutputDirectory out(target); }) == Refusal(target, "plots", 0));
  // What clutchopt wrote and the user deleted is nothing lost: replaced.
  fs::remove(target / "plots");
  CommitThreeFiles(target);
  CHECK(ReadTextFile(target / "plots/deep/c.txt") == "c\n");
}

TEST_CASE("Commit refuses an entry put into the target while the run worked, and keeps it", "[output_marker][data-loss]") {
  const TemporaryDirectory folder("output_marker");
  const fs::path target = folder / "run";
  CommitThreeFiles(target);
  OutputDirectory out(target, "clutchopt test");
  out.Write("a.csv", "x_m\n2\n");
  WriteTextFile(target / "plots/late.txt", "put there meanwhile\n");
  CHECK(InputErrorOf([&] { out.Commit(); }) == Refusal(target, "plots/late.txt", 0));
  CHECK(ReadTextFile(target / "a.csv") == "x_m\n1\n");
  CHECK(ReadTextFile(target / "plots/late.txt") == "put there meanwhile\n");
}

TEST_CASE("a marker without a list is an older clutchopt's: the folder is replaced as a whole", "[output_marker][data-loss]") {
  const TemporaryDirectory folder("output_marker");
  const fs::path target = folder / "run";
  WriteTextFile(target / kOutputMarkerName, "{\"tool\": \"clutchopt\", \"version\": \"0.1.0\", \"written_by\": \"clutchopt test\"}\n");
  WriteTextFile(target / "added.txt", "added by hand\n");
  CHECK_FALSE(RecordedOutputEntries(target).has_value());
  CHECK_FALSE(OutputMarkerWithEntry(target, "index.html").has_value());
  CommitThreeFiles(target);
  CHECK_FALSE(fs::exists(target / "added.txt"));
  CHECK(RecordedOutputEntries(target) == kThreeFilesEntries);
}

TEST_CASE("a damaged marker or list is refused: nothing can be told about the folder", "[output_marker][data-loss]") {
  const TemporaryDirectory folder("output_marker");
  const fs::path target = folder / "run";
  const std::string rest = "; clutchopt cannot tell what it wrote into the folder and replaces nothing; allowed: the marker "
                           "clutchopt wrote: remove the folder yourself or choose another output folder";
  const std::string marker = (target / kOutputMarkerName).string();
  const std::vector<std::pair<std::string, std::string>> damaged = {
      {"not json", "not a JSON object"},
      {"[1]", "not a JSON object"},
      {"{\"entries\": \"a.csv\"}", "entries: not a list"},
      {"{\"entries\": [1]}", "entries: holds 1, not a path"},
      {"{\"entries\": [\"../x\"]}", "entries: holds '../x', not a path inside the folder"},
      {"{\"entries\": [\"/etc/passwd\"]}", "entries: holds '/etc/passwd', not a path inside the folder"},
  };
  for (const auto& [text, problem] : damaged) {
    INFO(text);
    WriteTextFile(target / kOutputMarkerName, text);
    CHECK(InputErrorOf([&] { OutputDirectory out(target); }) == marker + ": " + problem + rest);
  }
}

TEST_CASE("OutputMarkerWithEntry adds an entry to the list in sorted order, once", "[output_marker]") {
  const TemporaryDirectory folder("output_marker");
  const fs::path target = folder / "run";
  CommitThreeFiles(target);
  const auto added = OutputMarkerWithEntry(target, "b.html");
  REQUIRE(added.has_value());
  const Json marker = Json::parse(*added);
  CHECK(marker["entries"] == Json(std::vector<std::string>{"a.csv", "b.html", "plots/", "plots/b.svg", "plots/deep/", "plots/deep/c.txt"}));
  CHECK(marker["written_by"] == "clutchopt test");
  CHECK_FALSE(OutputMarkerWithEntry(target, "a.csv").has_value());  // already listed
}

}  // namespace studies_output_marker_test
