// studies/io/output_directory.hpp in a unique temporary folder: files go into the marked
// staging folder `.NAME.partial-PID` and reach the target only at Commit(); a destroyed
// object leaves no staging folder and the previous results as they were; a clutchopt output
// is replaced, a foreign folder, a file and a symbolic link are refused before anything is
// written; an input inside the target is refused; a stale staging folder of an ended process
// is removed; SkipPlots writes the note instead of a plot; CheckPlainFolderName's rules.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "studies/io/input_error.hpp"
#include "studies/io/input_files.hpp"
#include "studies/io/json.hpp"
#include "studies/io/output_directory.hpp"
#include "studies/io/version.hpp"
#include "tests/support/input_error_of.hpp"
#include "tests/support/temporary_directory.hpp"
#include "tests/support/text_file.hpp"

namespace studies_output_directory_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;
using namespace clutchopt::testing;  // TemporaryDirectory, ReadTextFile, WriteTextFile
namespace fs = std::filesystem;

namespace {

// A clutchopt output at `target` holding `file` with `text` alone, written and committed.
void CommitOneFile(const fs::path& target, const std::string& file, const std::string& text) {
  OutputDirectory out(target);
  out.Write(file, text);
  out.Commit();
}

}  // namespace

TEST_CASE("OutputDirectory stages files and commits them with the marker", "[output_directory]") {
  const TemporaryDirectory folder("output_directory");
  const fs::path target = folder / "run";
  const fs::path staging = folder / (".run.partial-" + std::to_string(::getpid()));
  {
    OutputDirectory out(target, "clutchopt test");
    CHECK(out.staging() == staging);
    CHECK(fs::is_directory(staging));
    out.Write("sub/data.csv", "a_m\n1\n");
    CHECK(ReadTextFile(staging / "sub/data.csv") == "a_m\n1\n");
    CHECK_FALSE(fs::exists(target));  // nothing reaches the target before Commit
    CHECK(fs::exists(OutputLockPath(target)));
    out.Commit();
    CHECK_FALSE(fs::exists(staging));
  }
  CHECK(ReadTextFile(target / "sub/data.csv") == "a_m\n1\n");
  CHECK(IsClutchoptOutput(target));
  const Json marker = Json::parse(ReadTextFile(target / kOutputMarkerName));
  CHECK(marker["tool"] == "clutchopt");
  CHECK(marker["version"] == kVersion);
  CHECK(marker["written_by"] == "clutchopt test");
  CHECK_FALSE(fs::exists(OutputLockPath(target)));  // released with the object
}

TEST_CASE("OutputDirectory without Commit leaves the previous results and no staging folder", "[output_directory]") {
  const TemporaryDirectory folder("output_directory");
  const fs::path target = folder / "run";
  CommitOneFile(target, "value.txt", "old\n");
  fs::path staging;
  {
    OutputDirectory second(target);
    staging = second.staging();
    second.Write("value.txt", "new\n");
  }  // an error or a stop before Commit
  CHECK_FALSE(fs::exists(staging));
  CHECK(ReadTextFile(target / "value.txt") == "old\n");
  CommitOneFile(target, "other.txt", "x");  // a clutchopt output is replaced as a whole
  CHECK_FALSE(fs::exists(target / "value.txt"));
  CHECK(ReadTextFile(target / "other.txt") == "x");
  std::size_t entries = 0;  // the parent holds the target alone: no .old- or .partial- folder
  for (const auto& entry : fs::directory_iterator(folder.path())) entries += entry.path().filename() == "run" ? 0 : 1;
  CHECK(entries == 0);
}

TEST_CASE("OutputDirectory refuses targets that are not clutchopt's", "[output_directory]") {
  const TemporaryDirectory folder("output_directory");
  const std::string rule = "; clutchopt replaces only folders it wrote (marked with .clutchopt-output) or empty folders: "
                           "choose another output folder or remove it yourself";
  const fs::path foreign = folder / "foreign";
  fs::create_directory(foreign);
  WriteTextFile(foreign / "thesis.tex", "mine");
  CHECK(InputErrorOf([&] { OutputDirectory out(foreign); }) ==
        "output folder '" + foreign.string() + "': exists, is not empty and was not written by clutchopt (no .clutchopt-output)" + rule);
  CHECK(ReadTextFile(foreign / "thesis.tex") == "mine");
  const fs::path file = folder / "file";
  WriteTextFile(file, "x");
  CHECK(InputErrorOf([&] { OutputDirectory out(file); }) == "output folder '" + file.string() + "': exists and is a file" + rule);
  const fs::path link = folder / "link";
  fs::create_directory_symlink(foreign, link);
  CHECK(InputErrorOf([&] { OutputDirectory out(link); }) ==
        "output folder '" + link.string() + "': exists and is a symbolic link" + rule);
  // An empty folder is accepted.
  fs::create_directory(folder / "empty");
  CHECK(InputErrorOf([&] { OutputDirectory out(folder / "empty"); }).empty());
  // Nothing was staged beside the refused targets.
  for (const auto& entry : fs::directory_iterator(folder.path())) CHECK(entry.path().filename().string().find(".partial-") == std::string::npos);
}

TEST_CASE("OutputDirectory refuses a target that holds an input", "[output_directory]") {
  const TemporaryDirectory folder("output_directory");
  const fs::path target = folder / "fits";
  CommitOneFile(target, "summary.json", "{}\n");
  const fs::path input = target / "summary.json";
  const std::string message = InputErrorOf([&] { OutputDirectory out(target, "clutchopt", {input}); });
  CHECK(message.starts_with("output folder '" + target.string() + "': holds the input '" + input.string() +
                            "', which replacing the folder would delete"));
  // A file recorded as read (input_files.hpp), named in another file, is refused too, and named.
  const InputFileLog log;
  RecordInputFile(input, "params.toml:3: diaphragm_fit");
  const std::string recorded = InputErrorOf([&] { OutputDirectory out(target); });
  CHECK(recorded.find("(named by params.toml:3: diaphragm_fit)") != std::string::npos);
  CHECK(ReadTextFile(input) == "{}\n");
}

TEST_CASE("OutputDirectory removes a marked staging folder of an ended process only", "[output_directory]") {
  const TemporaryDirectory folder("output_directory");
  // PID 4194304 + 1 is above Linux's largest PID: no such process can be alive.
  const fs::path stale = folder / ".run.partial-4194305";
  fs::create_directory(stale);
  WriteTextFile(stale / kOutputMarkerName, "{}");
  const fs::path unmarked = folder / ".run.old-4194306";
  fs::create_directory(unmarked);
  WriteTextFile(unmarked / "data", "keep");
  // Marked, but not a name clutchopt makes (a user's copy of the result): never removed.
  const fs::path copy = folder / ".run.old-backup";
  fs::create_directory(copy);
  WriteTextFile(copy / kOutputMarkerName, "{}");
  const fs::path zero = folder / ".run.partial-0";
  fs::create_directory(zero);
  WriteTextFile(zero / kOutputMarkerName, "{}");
  { OutputDirectory out(folder / "run"); }
  CHECK_FALSE(fs::exists(stale));
  CHECK(ReadTextFile(unmarked / "data") == "keep");  // no marker: never removed
  CHECK(fs::is_regular_file(copy / kOutputMarkerName));
  CHECK(fs::is_regular_file(zero / kOutputMarkerName));
}

TEST_CASE("OutputDirectory refuses a target named like a working entry", "[output_directory]") {
  const TemporaryDirectory folder("output_directory");
  for (const std::string name : {".run.partial-12", ".run.old-12", ".run.cases", ".run.lock", ".a.partial-x"}) {
    INFO(name);
    CHECK(InputErrorOf([&] { OutputDirectory out(folder / name); }) ==
          "output folder '" + (folder / name).string() + "': a name clutchopt uses for its working files "
          "(.NAME.partial-PID, .NAME.old-PID, .NAME.cases, .NAME.lock); choose another");
  }
  CHECK(fs::is_empty(folder.path()));
  for (const std::string name : {".run", "run.partial-12", ".run.lockfile", ".partial-3"}) {
    INFO(name);
    CHECK(InputErrorOf([&] { OutputDirectory out(folder / name); }).empty());
  }
}

TEST_CASE("OutputDirectory SkipPlots writes a note instead of running gnuplot", "[output_directory]") {
  const TemporaryDirectory folder("output_directory");
  OutputDirectory out(folder / "run");
  out.Write("plots/force.gp", "plot x\n");
  out.SkipPlots("no case of the section is done");
  out.RunGnuplot("plots/force.gp");
  CHECK(out.TakePlotNotes() == std::vector<std::string>{"plots/force.no-plot.txt"});
  CHECK(out.TakePlotNotes().empty());
  CHECK(ReadTextFile(out.File("plots/force.no-plot.txt")) ==
        "No plot: no case of the section is done. The script force.gp is kept: `gnuplot force.gp` in this folder draws it "
        "once its data has points.\n");
  CHECK_FALSE(fs::exists(out.File("plots/force.png")));
}

TEST_CASE("CheckPlainFolderName accepts one plain path component", "[output_directory]") {
  CHECK(InputErrorOf([] { CheckPlainFolderName("sizing_fitted", "study.toml:3: name"); }).empty());
  const std::string allowed = "; allowed: a plain folder name (one path component, not starting with '.', no '/' or '\\', "
                              "UTF-8 without control, bidirectional or invisible format characters, 1 to 200 bytes, not "
                              "summary.json, REPORT.md, index.html or cases.sqlite*)";
  CHECK(InputErrorOf([] { CheckPlainFolderName("a/b", "study.toml:3: name"); }) ==
        "study.toml:3: name: 'a/b' contains a path separator" + allowed);
  CHECK(InputErrorOf([] { CheckPlainFolderName(".hidden", "w"); }) == "w: '.hidden' starts with '.'" + allowed);
  CHECK(InputErrorOf([] { CheckPlainFolderName("", "w"); }) == "w: '' is empty" + allowed);
  CHECK(InputErrorOf([] { CheckPlainFolderName(std::string(201, 'a'), "w"); }).find("is longer than 200 bytes") != std::string::npos);
  CHECK(InputErrorOf([] { CheckPlainFolderName("cases.sqlite", "w"); }) ==
        "w: 'cases.sqlite' is the name of a file the study writes at the top of its folder" + allowed);
  CHECK(InputErrorOf([] { CheckPlainFolderName("index.html", "w"); }) ==
        "w: 'index.html' is the name of a file the study writes at the top of its folder" + allowed);
  CHECK(InputErrorOf([] { CheckPlainFolderName("a\tb", "w"); }) == "w: 'a\\x09b' contains a control character" + allowed);
  CHECK(InputErrorOf([] { CheckPlainFolderName("caf\xE9", "w"); }) == "w: 'caf\\xE9' is not valid UTF-8" + allowed);
}

TEST_CASE("CheckPlainFolderName refuses DEL, C1 controls, bidirectional controls and invisible characters", "[output_directory]") {
  const std::string allowed = "; allowed: a plain folder name (one path component, not starting with '.', no '/' or '\\', "
                              "UTF-8 without control, bidirectional or invisible format characters, 1 to 200 bytes, not "
                              "summary.json, REPORT.md, index.html or cases.sqlite*)";
  const std::string reordered = ", which shows the text around it reordered";
  // Each as its UTF-8 bytes (Unicode's tables), the message showing the bytes escaped.
  const std::vector<std::pair<std::string, std::string>> refused = {
      {"a\x7F" "b", "'a\\x7Fb' contains a control character"},                         // DEL
      {"a\xC2\x85" "b", "'a\\xC2\\x85b' contains a control character"},             // NEL U+0085
      {"a\xC2\x9B" "b", "'a\\xC2\\x9Bb' contains a control character"},             // CSI U+009B
      {"a\xC2\x80", "'a\\xC2\\x80' contains a control character"},                  // U+0080
      {"abc\xE2\x80\xAEtxt", "'abc\\xE2\\x80\\xAEtxt' contains the bidirectional control character U+202E" + reordered},
      {"\xE2\x80\xAA" "x", "'\\xE2\\x80\\xAAx' contains the bidirectional control character U+202A" + reordered},
      {"x\xE2\x81\xA6", "'x\\xE2\\x81\\xA6' contains the bidirectional control character U+2066" + reordered},
      {"x\xE2\x81\xA9", "'x\\xE2\\x81\\xA9' contains the bidirectional control character U+2069" + reordered},
      {"x\xE2\x80\x8F", "'x\\xE2\\x80\\x8F' contains the bidirectional control character U+200F" + reordered},
      {"x\xD8\x9C", "'x\\xD8\\x9C' contains the bidirectional control character U+061C" + reordered},
      {"a\xE2\x80\x8B" "b", "'a\\xE2\\x80\\x8Bb' contains the invisible character U+200B"},
      {"a\xEF\xBB\xBF", "'a\\xEF\\xBB\\xBF' contains the invisible character U+FEFF"},
      {"a\xC2\xAD" "b", "'a\\xC2\\xADb' contains the invisible character U+00AD"},
      {"a\xE2\x80\xA8" "b", "'a\\xE2\\x80\\xA8b' contains the invisible character U+2028"},
  };
  for (const auto& [name, why] : refused) {
    INFO(why);
    CHECK(InputErrorOf([&] { CheckPlainFolderName(name, "w"); }) == "w: " + why + allowed);
  }
  // Two more of each kind, by their code points.
  CHECK_THAT(InputErrorOf([] { CheckPlainFolderName("a\xE2\x80\xA9" "b", "w"); }), Catch::Contains("the invisible character U+2029"));
  CHECK_THAT(InputErrorOf([] { CheckPlainFolderName("a\xE2\x81\xA0" "b", "w"); }), Catch::Contains("the invisible character U+2060"));
  // The neighbours of each range, and what other scripts need, are names.
  for (const std::string name : {"\xC2\xB5m" /* µm */, "a\xC2\xA0" "b" /* U+00A0, after the C1 range */,
                                 "a\xE2\x80\x8C" "b" /* ZWNJ U+200C */, "a\xE2\x80\x8D" "b" /* ZWJ U+200D */,
                                 "a\xE2\x80\xAF" "b" /* U+202F, after U+202E */, "a\xE2\x81\xA5" "b" /* U+2065 */,
                                 "\xE6\xB8\xAC\xE5\xAE\x9A" /* CJK */}) {
    INFO(name);
    CHECK(InputErrorOf([&] { CheckPlainFolderName(name, "w"); }).empty());
  }
}

}  // namespace studies_output_directory_test
