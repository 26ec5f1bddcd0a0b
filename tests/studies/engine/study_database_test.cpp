// studies/engine/study_database.hpp in a unique temporary folder: a new run creates the work
// folder `.NAME.cases` with its marker and cases.sqlite only at Prepare; a leftover work
// folder is refused without --resume or --restart (nothing deleted), continued with --resume
// (its cases found), discarded with --restart; --resume with nothing recorded is refused;
// --resume from a finished target's cases.sqlite; a foreign folder in the way is refused;
// PlaceInto and RemoveWorkFolder.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "studies/engine/study_database.hpp"
#include "studies/io/input_error.hpp"
#include "tests/support/case_record.hpp"
#include "tests/support/input_error_of.hpp"
#include "tests/support/temporary_directory.hpp"

namespace studies_study_database_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt::engine;
using clutchopt::InputError;
namespace fs = std::filesystem;
using clutchopt::testing::InputErrorOf;

// Section "sweep" of kind doe, first in its study: 3 cases of x_m giving y_m.
SectionInfo SweepSection() { return {"sweep", "doe", 1, 3, "sweep v1", {"x_m"}, {"y_m"}}; }

const StudyInfo kSweepStudy{"study.toml", "name = \"s\"\n", "0.1.0", "{}"};

// Case `id` of the sweep, done: x = id, y = 2 x.
CaseRecord DoneRecord(std::int64_t id) {
  return clutchopt::testing::MakeCaseRecord(id, true, {static_cast<double>(id)}, {2.0 * static_cast<double>(id)});
}

// A run of the study on `target` interrupted after case 1 was committed.
void InterruptedRun(const fs::path& target) {
  StudyDatabase database(target, ResumeMode::kFresh);
  database.Prepare(kSweepStudy, {SweepSection()});
  database.store().Append("sweep", {DoneRecord(1)});
  database.store().Commit();
}

TEST_CASE("StudyDatabase creates the work folder of a new run at Prepare", "[study_database]") {
  const clutchopt::testing::TemporaryDirectory folder("study_database");
  const fs::path target = folder / "out";
  const fs::path work = folder / ".out.cases";
  StudyDatabase database(target, ResumeMode::kFresh);
  CHECK(database.work_folder() == work);
  CHECK_FALSE(fs::exists(work));  // nothing written before Prepare
  CHECK_FALSE(database.resumed());
  CHECK(database.RecordedSignatures().empty());
  CHECK_THROWS_AS(database.store(), std::logic_error);
  database.Prepare(kSweepStudy, {SweepSection()});
  CHECK(fs::is_regular_file(work / "clutchopt-work-folder.txt"));
  CHECK(fs::is_regular_file(work / "cases.sqlite"));
  database.store().Append("sweep", {DoneRecord(0), DoneRecord(2)});
  fs::create_directory(folder / "staging");
  database.PlaceInto(folder / "staging");
  CHECK(fs::is_regular_file(folder / "staging" / "cases.sqlite"));
  database.RemoveWorkFolder();
  CHECK_FALSE(fs::exists(work));
  CaseStore placed(folder / "staging" / "cases.sqlite");  // the placed file alone holds the cases
  CHECK(placed.RecordedIds("sweep") == std::vector<std::int64_t>{0, 2});
}

TEST_CASE("StudyDatabase refuses a leftover run without resume and continues it with resume", "[study_database]") {
  const clutchopt::testing::TemporaryDirectory folder("study_database");
  const fs::path target = folder / "out";
  const fs::path work = folder / ".out.cases";
  InterruptedRun(target);
  CHECK(InputErrorOf([&] { StudyDatabase again(target, ResumeMode::kFresh); }) ==
        work.string() +
            ": an interrupted run on this output folder is recorded here; continue it with --resume or discard it with "
            "--restart");
  REQUIRE(fs::exists(work / "cases.sqlite"));  // nothing deleted
  {
    StudyDatabase resumed(target, ResumeMode::kResume);
    CHECK(resumed.resumed());
    CHECK(resumed.RecordedSignatures() == std::map<std::string, std::string>{{"sweep", "sweep v1"}});
    resumed.Prepare(kSweepStudy, {SweepSection()});
    CHECK(resumed.store().RecordedIds("sweep") == std::vector<std::int64_t>{1});
  }
  {
    StudyDatabase restarted(target, ResumeMode::kRestart);
    CHECK_FALSE(restarted.resumed());
    CHECK_FALSE(fs::exists(work));  // discarded
    restarted.Prepare(kSweepStudy, {SweepSection()});
    CHECK(restarted.store().RecordedIds("sweep").empty());
  }
}

TEST_CASE("StudyDatabase refuses resume with nothing recorded and a foreign work folder", "[study_database]") {
  const clutchopt::testing::TemporaryDirectory folder("study_database");
  const fs::path target = folder / "out";
  const fs::path work = folder / ".out.cases";
  CHECK(InputErrorOf([&] { StudyDatabase nothing(target, ResumeMode::kResume); }) ==
        target.string() + ": --resume: nothing to resume (no " + work.string() + " and no " + (target / "cases.sqlite").string() +
            "); run without --resume");
  CHECK_FALSE(fs::exists(work));
  fs::create_directory(work);
  std::ofstream(work / "notes.txt") << "mine";
  CHECK(InputErrorOf([&] { StudyDatabase foreign(target, ResumeMode::kRestart); }) ==
        work.string() + ": exists but is not a clutchopt work folder (no clutchopt-work-folder.txt); move it away");
  CHECK(fs::exists(work / "notes.txt"));
}

TEST_CASE("StudyDatabase resumes from a finished target's database and removes an untaken copy", "[study_database]") {
  const clutchopt::testing::TemporaryDirectory folder("study_database");
  const fs::path target = folder / "out";
  const fs::path work = folder / ".out.cases";
  InterruptedRun(target);
  fs::create_directory(target);
  fs::copy_file(work / "cases.sqlite", target / "cases.sqlite");
  fs::remove_all(work);  // as after a finished run
  {
    StudyDatabase refused(target, ResumeMode::kResume);
    CHECK(refused.recorded_file() == target / "cases.sqlite");
    CHECK(fs::exists(work / "cases.sqlite"));  // the copy to continue from
  }  // not prepared: the copy goes
  CHECK_FALSE(fs::exists(work));
  StudyDatabase resumed(target, ResumeMode::kResume);
  CHECK(resumed.resumed());
  resumed.Prepare(kSweepStudy, {SweepSection()});
  CHECK(resumed.store().RecordedIds("sweep") == std::vector<std::int64_t>{1});
}

}  // namespace studies_study_database_test
