// The study engine in process: the schema of cases.sqlite as documented (docs/engine.md),
// stored values against the closed forms of the test kind, failures recorded with their
// message, rounds (RunCases on subsets) evaluating each case once, threads equal to one thread,
// a section driving its own rounds (RunRounds) resumed after an interruption, one progress
// line for all the rounds of a section, cases finished before a new database is created
// recorded once, the records handed to the products equal to those read back from the file,
// a run interrupted while its database was being created resumed, every case recorded
// without records kept (RecordAllCases) and streamed back from the store by id.
#include <catch2/catch.hpp>

#include <sqlite3.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>

#include "studies/engine/case_engine.hpp"
#include "studies/engine/fnv_hash.hpp"
#include "studies/io/json.hpp"
#include "studies/study_runner.hpp"
#include "tests/support/engine_test_kind.hpp"
#include "tests/support/engine_test_support.hpp"

namespace studies_engine_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;
using engine_test::Query;
namespace fs = std::filesystem;

namespace {

// The store's description of `section` as the first section of a study, named `name`, of
// kind `kind` (its signature "KIND\n"), with `case_count` cases.
engine::SectionInfo InfoOf(const std::string& name, const std::string& kind, std::int64_t case_count,
                           const engine::CaseSection& section) {
  return {name, kind, 1, case_count, kind + "\n", section.InputColumns(), section.OutputColumns()};
}

// Runs a study with one [[engine_test]] section (extra keys in `keys`) into folder/out.
StudyOutcome RunTestStudy(const fs::path& folder, const std::string& keys, int jobs,
                          StudyResume resume = StudyResume::kFresh) {
  testing::RegisterEngineTestKind();
  const fs::path study = folder / "study.toml";
  engine_test::WriteText(study, "name = \"engine_test\"\ndescription = \"engine test\"\n\n[[engine_test]]\nname = \"cases\"\n" + keys);
  StudyOptions options;
  options.study_file = study.string();
  options.out = (folder / "out").string();
  options.jobs = jobs;
  options.progress = false;
  options.resume = resume;
  return RunStudyWithOutcome(options);
}

// A section counting its evaluations (the count is the only shared state; atomic).
class CountingCases : public engine::CaseSection {
 public:
  std::vector<std::string> InputColumns() const override { return {"speed_rad_per_s"}; }
  std::vector<std::string> OutputColumns() const override { return {"power_W"}; }
  std::int64_t CaseCount() const override { return 10; }
  std::vector<double> CaseInputs(std::int64_t id) const override { return {2.0 * static_cast<double>(id)}; }
  std::vector<double> Evaluate(std::int64_t, const std::vector<double>& inputs) const override {
    ++evaluations;
    return {3.0 * inputs[0]};
  }
  std::string Signature() const override { return "counting\n"; }
  mutable std::atomic<int> evaluations{0};
};

// A CountingCases section of 10 cases, named `name`, added to a new store in a new temporary
// folder (prefix `temporary`).
struct CountingStudy {
  CountingStudy(const std::string& temporary, const std::string& name)
      : folder(engine_test::MakeTempFolder(temporary)), info(InfoOf(name, "counting", 10, section)), store(folder / "cases.sqlite") {
    store.AddSection(info);
  }
  fs::path folder;
  CountingCases section;
  engine::SectionInfo info;
  engine::CaseStore store;
};

// A chain driven in rounds of `round_size` consecutive cases, y = x / 2 + 1: case j of a round
// has input x = c + j, c the last output of the previous round (10 before the first), so the
// cases of a round are independent and each round depends on the one before.
class ChainCases : public engine::CaseSection {
 public:
  explicit ChainCases(int round_size) : round_size_(round_size) {}
  std::vector<std::string> InputColumns() const override { return {"start_m"}; }
  std::vector<std::string> OutputColumns() const override { return {"end_m"}; }
  std::int64_t CaseCount() const override { return 12; }
  std::vector<double> CaseInputs(std::int64_t id) const override {
    return {carried_ + static_cast<double>(id - round_start_)};
  }
  std::vector<double> Evaluate(std::int64_t, const std::vector<double>& inputs) const override {
    ++evaluations;
    return {inputs[0] / 2.0 + 1.0};
  }
  std::string Signature() const override { return "chain\n"; }
  std::vector<engine::CaseRecord> RunRounds(const engine::RoundRunner& run_round) override {
    std::vector<engine::CaseRecord> all;
    carried_ = 10.0;
    for (std::int64_t start = 0; start < CaseCount(); start += round_size_) {
      round_start_ = start;
      std::vector<std::int64_t> ids;
      for (std::int64_t id = start; id < std::min<std::int64_t>(start + round_size_, CaseCount()); ++id) ids.push_back(id);
      const auto records = run_round(ids);
      all.insert(all.end(), records.begin(), records.end());
      carried_ = records.back().outputs.at(0);
    }
    return all;
  }
  mutable std::atomic<int> evaluations{0};

 private:
  int round_size_;
  double carried_ = 10.0;
  std::int64_t round_start_ = 0;
};

// Values that SQLite does not store as they are (-0.0, NaN), values it stores as integers
// (integral ones), extremes, and records of the wrong size: ids 0..7 done, 8 fails in its
// inputs, 9 in its evaluation.
class AwkwardCases : public engine::CaseSection {
 public:
  std::vector<std::string> InputColumns() const override { return {"a_m", "b_m"}; }
  std::vector<std::string> OutputColumns() const override { return {"y_N", "z_N"}; }
  std::int64_t CaseCount() const override { return 10; }
  std::vector<double> CaseInputs(std::int64_t id) const override {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    switch (id) {
      case 0: return {-0.0, 0.0};
      case 1: return {-nan, std::numeric_limits<double>::infinity()};
      case 2: return {std::ldexp(1.0, 60), -3.0};
      case 3: return {5e-324, -1e300};
      case 4: return {0.1};                  // one input short: the second column stays NULL
      case 5: return {1.0, 2.0, 3.0};        // one too many: the third is not stored
      case 6: return {-std::ldexp(1.0, 51), 123456789.0};
      case 7: return {0.5, -0.25};
      case 8: throw std::runtime_error("no inputs for case 8");
      default: return {2.0, 4.0};
    }
  }
  std::vector<double> Evaluate(std::int64_t id, const std::vector<double>& inputs) const override {
    if (id == 9) throw std::runtime_error("case 9 fails");
    return {-0.0 * inputs[0], static_cast<double>(id)};  // -0.0 for positive inputs; integral
  }
  std::string Signature() const override { return "awkward\n"; }
};

// The bits of a double, so that -0.0 differs from 0.0 and NaN equals NaN.
std::uint64_t Bits(double value) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  return bits;
}

bool SameRecord(const engine::CaseRecord& a, const engine::CaseRecord& b) {
  const auto same = [](const std::vector<double>& x, const std::vector<double>& y) {
    if (x.size() != y.size()) return false;
    for (std::size_t k = 0; k < x.size(); ++k)
      if (Bits(x[k]) != Bits(y[k])) return false;
    return true;
  };
  return a.id == b.id && a.done == b.done && a.error == b.error && Bits(a.seconds) == Bits(b.seconds) &&
         a.worker == b.worker && same(a.inputs, b.inputs) && same(a.outputs, b.outputs);
}

}  // namespace

TEST_CASE("FNV-1a 64 matches the published test vectors", "[engine]") {
  CHECK(engine::Fnv1a64Hex("") == "cbf29ce484222325");
  CHECK(engine::Fnv1a64Hex("a") == "af63dc4c8601ec8c");
  CHECK(engine::Fnv1a64Hex("foobar") == "85944171f73967e8");
}

TEST_CASE("cases.sqlite has the documented schema and the closed-form values", "[engine]") {
  const fs::path folder = engine_test::MakeTempFolder("engine_schema");
  const StudyOutcome outcome = RunTestStudy(folder, "cases = 12\nscale = 2.0\n", 2);
  CHECK(outcome.cases == 12);
  CHECK(outcome.failed_cases == 0);
  CHECK(outcome.evaluated_cases == 12);
  const fs::path database = folder / "out" / "cases.sqlite";
  REQUIRE(fs::exists(database));
  CHECK_FALSE(fs::exists(folder / ".out.cases"));  // the work folder is gone after the commit

  CHECK(Query(database, "SELECT name || ':' || type FROM pragma_table_info('cases') ORDER BY cid") ==
        std::vector<std::string>{"section:TEXT", "case_id:INTEGER", "status:TEXT", "error:TEXT", "seconds:REAL",
                                 "worker:TEXT", "x_m:REAL", "angle_rad:REAL", "force_N:REAL", "energy_J:REAL"});
  CHECK(Query(database, "SELECT name FROM pragma_table_info('study') ORDER BY cid") ==
        std::vector<std::string>{"study_file", "study_text", "study_hash_fnv1a64", "clutchopt_version",
                                 "parameters_json", "written_utc"});
  CHECK(Query(database, "SELECT section, column_name, role, position FROM columns ORDER BY position") ==
        std::vector<std::string>{"cases|x_m|input|1", "cases|angle_rad|input|2", "cases|force_N|output|3",
                                 "cases|energy_J|output|4"});
  CHECK(Query(database, "SELECT section, kind, position, case_count FROM sections") ==
        std::vector<std::string>{"cases|engine_test|1|12"});
  // A finished database is left in rollback-journal mode (CaseStore::Close; docs/engine.md).
  CHECK(Query(database, "PRAGMA journal_mode") == std::vector<std::string>{"delete"});
  const std::string text = engine_test::ReadText(folder / "study.toml");
  CHECK(Query(database, "SELECT study_text FROM study") == std::vector<std::string>{text});
  CHECK(Query(database, "SELECT study_hash_fnv1a64 FROM study") == std::vector<std::string>{engine::Fnv1a64Hex(text)});
  const auto parameters = Query(database, "SELECT parameters_json FROM study");
  REQUIRE(parameters.size() == 1);
  CHECK(Json::parse(parameters[0]).contains("fields"));

  // Values: force_N = scale 1000 x + sin(angle), energy_J = scale x cos(angle), x = 0.001 k, angle = 0.1 k.
  const auto rows = Query(database, "SELECT case_id, status, x_m, angle_rad, force_N, energy_J FROM cases ORDER BY case_id");
  REQUIRE(rows.size() == 12);
  const auto summary = Json::parse(engine_test::ReadText(folder / "out" / "summary.json"));
  CHECK(summary["cases"] == 12);
  CHECK(summary["failed_cases"] == 0);
  for (int k = 0; k < 12; ++k) {
    const auto value = Query(database, "SELECT x_m, angle_rad, force_N, energy_J FROM cases WHERE case_id = " +
                                           std::to_string(k));
    REQUIRE(value.size() == 1);
    double x = 0, angle = 0, force = 0, energy = 0;
    REQUIRE(std::sscanf(value[0].c_str(), "%la|%la|%la|%la", &x, &angle, &force, &energy) == 4);
    CHECK(x == Approx(0.001 * k).margin(1e-15));
    CHECK(angle == Approx(0.1 * k).margin(1e-15));
    CHECK(force == Approx(2.0 * k + std::sin(0.1 * k)).epsilon(1e-13));
    CHECK(energy == Approx(2.0 * 0.001 * k * std::cos(0.1 * k)).margin(1e-15));
  }
  fs::remove_all(folder);
}

TEST_CASE("a throwing case and a NaN case are recorded failed with their messages and the study finishes", "[engine]") {
  const fs::path folder = engine_test::MakeTempFolder("engine_failures");
  const StudyOutcome outcome = RunTestStudy(folder, "cases = 8\nfail_ids = [2]\nnan_ids = [5]\n", 2);
  CHECK(outcome.cases == 8);
  CHECK(outcome.failed_cases == 2);
  const fs::path database = folder / "out" / "cases.sqlite";
  CHECK(Query(database, "SELECT case_id, status, error, force_N, energy_J FROM cases WHERE status = 'failed' ORDER BY case_id") ==
        std::vector<std::string>{"2|failed|case 2: deliberately failed|NULL|NULL",
                                 "5|failed|output energy_J is not finite (nan)|NULL|NULL"});
  CHECK(Query(database, "SELECT count(*) FROM cases WHERE status = 'done' AND error IS NULL") ==
        std::vector<std::string>{"6"});
  const auto summary = Json::parse(engine_test::ReadText(folder / "out" / "summary.json"));
  CHECK(summary["failed_cases"] == 2);
  CHECK(summary["sections"][0]["failed_cases"] == 2);
  fs::remove_all(folder);
}

TEST_CASE("rounds on subsets evaluate each case once and return the records asked for", "[engine]") {
  CountingStudy study("engine_rounds", "rounds");
  auto& [folder, section, info, store] = study;
  engine::CaseEngine engine(&store, nullptr, {2, 1.0, false});
  const auto first = engine.RunCases(info, 0, section, {0, 1, 2, 3, 4});
  CHECK(first.size() == 5);
  CHECK(section.evaluations == 5);
  const auto second = engine.RunCases(info, 0, section, {9, 3, 4, 5, 6, 7, 8});
  CHECK(section.evaluations == 10);  // 3 and 4 were recorded by the first round
  CHECK(engine.evaluated() == 10);
  REQUIRE(second.size() == 7);
  for (std::size_t k = 0; k < second.size(); ++k) {
    CHECK(second[k].id == static_cast<std::int64_t>(k + 3));
    CHECK(second[k].done);
    CHECK(second[k].outputs == std::vector<double>{6.0 * static_cast<double>(k + 3)});
  }
  CHECK(Query(folder / "cases.sqlite", "SELECT count(*), count(DISTINCT case_id) FROM cases") ==
        std::vector<std::string>{"10|10"});
  // Without a store (in memory) the same records.
  CountingCases again;
  engine::CaseEngine in_memory(nullptr, nullptr, {1, 1.0, false});
  const auto all = in_memory.RunAllCases(info, 0, again);
  REQUIRE(all.size() == 10);
  for (std::size_t k = 3; k < 10; ++k) CHECK(all[k].outputs == second[k - 3].outputs);
  fs::remove_all(folder);
}

TEST_CASE("RecordAllCases records every case once, keeps none and streams them back by id", "[engine]") {
  CountingStudy study("engine_record_all", "streamed");
  auto& [folder, section, info, store] = study;
  // An earlier run recorded cases 2 and 7 (7 failed): only the other 8 are evaluated.
  {
    engine::CaseRecord two{2, true, "", 0.0, "earlier", {4.0}, {12.0}};
    engine::CaseRecord seven{7, false, "earlier failure", 0.0, "earlier", {14.0}, {}};
    store.Append(info.section, {two, seven});
    store.Commit();
  }
  engine::CaseEngine engine(&store, nullptr, {2, 1.0, false});
  const engine::SectionCounts counts = engine.RecordAllCases(info, 0, section);
  CHECK(counts.cases == 10);
  CHECK(counts.failed == 1);  // the earlier failure
  CHECK(section.evaluations == 8);
  CHECK(engine.evaluated() == 8);
  CHECK(store.FailedCount(info.section) == 1);
  // Streamed back by id: power = 3 x speed = 6 id, as RunAllCases returns them in memory.
  std::vector<std::int64_t> ids;
  engine::StoredRecords(store, info.section).ForEach([&](const engine::CaseRecord& r) {
    ids.push_back(r.id);
    if (r.id == 7) {
      CHECK_FALSE(r.done);
      CHECK(r.error == "earlier failure");
      CHECK(r.outputs.empty());
    } else {
      CHECK(r.done);
      CHECK(r.inputs == std::vector<double>{2.0 * static_cast<double>(r.id)});
      CHECK(r.outputs == std::vector<double>{6.0 * static_cast<double>(r.id)});
    }
  });
  CHECK(ids == std::vector<std::int64_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9});
  // A second call finds everything recorded and evaluates nothing.
  CHECK(engine.RecordAllCases(info, 0, section).cases == 10);
  CHECK(section.evaluations == 8);
  // Without a store there is nowhere to record: refused.
  engine::CaseEngine in_memory(nullptr, nullptr, {1, 1.0, false});
  CHECK_THROWS_AS(in_memory.RecordAllCases(info, 0, section), std::logic_error);
  // The records in memory stream in id order whatever their order in the vector.
  const std::vector<engine::CaseRecord> shuffled = {{5, true, "", 0.0, "", {10.0}, {30.0}}, {1, true, "", 0.0, "", {2.0}, {6.0}}};
  std::vector<std::int64_t> memory_ids;
  engine::RecordsInMemory(shuffled).ForEach([&](const engine::CaseRecord& r) { memory_ids.push_back(r.id); });
  CHECK(memory_ids == std::vector<std::int64_t>{1, 5});
  fs::remove_all(folder);
}

TEST_CASE("two threads give the cases table of one thread bit for bit", "[engine]") {
  const fs::path one = engine_test::MakeTempFolder("engine_jobs1");
  const fs::path two = engine_test::MakeTempFolder("engine_jobs2");
  RunTestStudy(one, "cases = 300\nscale = 0.7\nfail_ids = [17]\n", 1);
  RunTestStudy(two, "cases = 300\nscale = 0.7\nfail_ids = [17]\nsleep_s = 0.001\n", 2);  // both threads busy
  const auto a = engine_test::DumpCases(one / "out" / "cases.sqlite");
  const auto b = engine_test::DumpCases(two / "out" / "cases.sqlite");
  CHECK(a.size() == 300);
  CHECK(a == b);
  CHECK(Query(two / "out" / "cases.sqlite", "SELECT count(DISTINCT worker) FROM cases") ==
        std::vector<std::string>{"2"});
  CHECK(engine_test::ReadText(one / "out" / "cases" / "cases.csv") ==
        engine_test::ReadText(two / "out" / "cases" / "cases.csv"));
  fs::remove_all(one);
  fs::remove_all(two);
}

TEST_CASE("a section driving its own rounds resumes after an interruption with the records of a whole run", "[engine]") {
  // The expected chain by hand: rounds of 3; a round's case j starts at c + j, c the last
  // output of the previous round (10 for the first).
  std::vector<double> expected_inputs;
  std::vector<double> expected_outputs;
  double carried = 10.0;
  for (int round = 0; round < 4; ++round) {
    for (int j = 0; j < 3; ++j) {
      expected_inputs.push_back(carried + j);
      expected_outputs.push_back((carried + j) / 2.0 + 1.0);
    }
    carried = expected_outputs.back();
  }
  const fs::path folder = engine_test::MakeTempFolder("engine_own_rounds");
  ChainCases section(3);
  const engine::SectionInfo info = InfoOf("chain", "chain", 12, section);
  {
    // Interrupted: the round runner gives up in the third round, after two were recorded.
    engine::CaseStore store(folder / "cases.sqlite");
    store.AddSection(info);
    engine::CaseEngine engine(&store, nullptr, {2, 1.0, false});
    int rounds = 0;
    CHECK_THROWS_AS(section.RunRounds([&](const std::vector<std::int64_t>& ids) {
      if (++rounds == 3) throw std::runtime_error("killed");
      return engine.RunCases(info, 0, section, ids);
    }),
                    std::runtime_error);
    CHECK(section.evaluations == 6);
  }
  engine::CaseStore store(folder / "cases.sqlite");
  store.AddSection(info);
  engine::CaseEngine engine(&store, nullptr, {2, 1.0, false});
  ChainCases resumed(3);
  const auto records =
      resumed.RunRounds([&](const std::vector<std::int64_t>& ids) { return engine.RunCases(info, 0, resumed, ids); });
  CHECK(resumed.evaluations == 6);  // only the last two rounds
  REQUIRE(records.size() == 12);
  for (std::size_t k = 0; k < records.size(); ++k) {
    CHECK(records[k].id == static_cast<std::int64_t>(k));
    CHECK(records[k].inputs == std::vector<double>{expected_inputs[k]});
    CHECK(records[k].outputs == std::vector<double>{expected_outputs[k]});
  }
  // An id beyond CaseCount() is a programming error, refused.
  CHECK_THROWS_AS(engine.RunCases(info, 0, resumed, {12}), std::logic_error);
  fs::remove_all(folder);
}

TEST_CASE("the rounds of a section show one progress line counting against all its cases", "[engine]") {
  const fs::path folder = engine_test::MakeTempFolder("engine_rounds_progress");
  std::FILE* stream = std::tmpfile();
  REQUIRE(stream != nullptr);
  ChainCases section(3);  // 4 rounds of 3 cases
  const engine::SectionInfo info = InfoOf("chain", "chain", 12, section);
  engine::EngineOptions options;
  options.jobs = 1;
  options.progress_stream = stream;
  engine::CaseEngine engine(nullptr, nullptr, options);
  section.RunRounds([&](const std::vector<std::int64_t>& ids) { return engine.RunCases(info, 0, section, ids); });
  engine.FinishSection(info);
  std::rewind(stream);
  std::string text;
  for (int c = std::fgetc(stream); c != EOF; c = std::fgetc(stream)) text += static_cast<char>(c);
  std::fclose(stream);
  INFO(text);
  // Not a terminal: a line at most every 5 s and the last one; the rounds take milliseconds,
  // so only the last line, with all 12 cases (one line per round before).
  CHECK(std::count(text.begin(), text.end(), '\n') == 1);
  CHECK(text.rfind("  chain: 12/12 cases, 0 failed, ", 0) == 0);
  CHECK(text.find("elapsed") != std::string::npos);
  fs::remove_all(folder);
}

TEST_CASE("cases finished before a new database is created are recorded once each", "[engine]") {
  const fs::path folder = engine_test::MakeTempFolder("engine_not_ready");
  CountingCases section;
  const engine::SectionInfo info = InfoOf("early", "counting", 10, section);
  // The creation waits until every case has been evaluated (at most 20 s), so all ten finish
  // while the database does not exist yet; it records when it went on.
  std::atomic<int> evaluated_when_created{-1};
  auto store = engine::CaseStore::CreateNew(folder / "cases.sqlite", [&](engine::CaseStore& created) {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (section.evaluations < 10 && std::chrono::steady_clock::now() < give_up)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    evaluated_when_created = section.evaluations.load();
    created.AddSection(info);
  });
  CHECK_FALSE(store->Ready());  // it cannot be: no case has run
  engine::CaseEngine engine(store.get(), nullptr, {2, 1.0, false});
  const auto first = engine.RunCases(info, 0, section, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9});
  CHECK(store->Ready());
  CHECK(evaluated_when_created == 10);
  CHECK(section.evaluations == 10);
  REQUIRE(first.size() == 10);
  for (std::size_t k = 0; k < first.size(); ++k) {
    CHECK(first[k].id == static_cast<std::int64_t>(k));
    CHECK(first[k].outputs == std::vector<double>{6.0 * static_cast<double>(k)});
  }
  // A second round of the same ids evaluates nothing; then the file holds each case once.
  const auto second = engine.RunCases(info, 0, section, {3, 9});
  CHECK(section.evaluations == 10);
  REQUIRE(second.size() == 2);
  CHECK(second[1].outputs == std::vector<double>{54.0});
  store->Close();
  CHECK(Query(folder / "cases.sqlite", "SELECT count(*), count(DISTINCT case_id), sum(power_W) FROM cases") ==
        std::vector<std::string>{"10|10|0x1.0ep+8"});  // 6 (0 + 1 + ... + 9) = 270
  fs::remove_all(folder);
}

TEST_CASE("a creation that fails is reported by the first use of the store", "[engine]") {
  const fs::path folder = engine_test::MakeTempFolder("engine_create_fails");
  CountingCases section;
  const engine::SectionInfo info = InfoOf("early", "counting", 10, section);
  // No such folder: SQLite cannot create the file.
  auto store = engine::CaseStore::CreateNew(folder / "missing" / "cases.sqlite",
                                            [&](engine::CaseStore& created) { created.AddSection(info); });
  engine::CaseEngine engine(store.get(), nullptr, {1, 1.0, false});
  CHECK_THROWS_WITH(engine.RunAllCases(info, 0, section), Catch::Contains("cannot open"));
  CHECK_THROWS_WITH(store->Close(), Catch::Contains("cannot open"));
  fs::remove_all(folder);
}

TEST_CASE("the records handed to the products are those read back from the file, bit for bit", "[engine]") {
  const fs::path folder = engine_test::MakeTempFolder("engine_as_stored");
  AwkwardCases section;
  const engine::SectionInfo info = InfoOf("awkward", "awkward", 10, section);
  std::vector<engine::CaseRecord> handed;
  {
    auto store = engine::CaseStore::CreateNew(folder / "cases.sqlite",
                                              [&](engine::CaseStore& created) { created.AddSection(info); });
    engine::CaseEngine engine(store.get(), nullptr, {2, 1.0, false});
    handed = engine.RunAllCases(info, 0, section);
    store->Close();
  }
  REQUIRE(handed.size() == 10);
  // What a resumed run reads: the same file opened again.
  engine::CaseStore reopened(folder / "cases.sqlite");
  reopened.AddSection(info);
  const auto read = reopened.Read(info.section);
  REQUIRE(read.size() == 10);
  for (std::size_t k = 0; k < read.size(); ++k) {
    INFO("case " << k);
    CHECK(SameRecord(handed[k], read[k]));
  }
  // The awkward values as stored: -0.0 as 0.0, NaN as NaN, a short record padded with NaN,
  // a long one cut, a failure in the inputs with NaN inputs and no outputs.
  CHECK(Bits(handed[0].inputs[0]) == Bits(0.0));
  CHECK(Bits(handed[0].outputs[0]) == Bits(0.0));
  CHECK(std::isnan(handed[1].inputs[0]));
  CHECK(std::isinf(handed[1].inputs[1]));
  CHECK(handed[2].inputs[0] == std::ldexp(1.0, 60));
  CHECK(handed[3].inputs[0] == 5e-324);
  CHECK(handed[4].inputs.size() == 2);
  CHECK(std::isnan(handed[4].inputs[1]));
  CHECK(handed[5].inputs == std::vector<double>{1.0, 2.0});
  CHECK(Bits(handed[7].outputs[0]) == Bits(0.0));  // -0.0 * 0.5
  CHECK(handed[7].outputs[1] == 7.0);
  CHECK_FALSE(handed[8].done);
  CHECK(handed[8].error == "inputs: no inputs for case 8");
  CHECK(handed[8].inputs.size() == 2);
  CHECK(handed[8].outputs.empty());
  CHECK(handed[9].error == "case 9 fails");
  fs::remove_all(folder);
}

TEST_CASE("a run interrupted while its database was created resumes to the whole run's products", "[engine]") {
  const fs::path reference = engine_test::MakeTempFolder("engine_creation_reference");
  RunTestStudy(reference, "cases = 40\nscale = 1.3\nfail_ids = [7]\n", 1);
  const auto expected = engine_test::DumpCases(reference / "out" / "cases.sqlite");
  REQUIRE(expected.size() == 40);
  // The states a kill -9 can leave while the database is created: the work folder with its
  // marker and no file, an empty cases.sqlite.new with its journal (CreateDatabaseFile makes
  // the file under that name, so cases.sqlite itself is never empty: a 0-byte one is refused
  // as damage, tests/studies/resume_refusals_test.cpp), with the tables but no section. Each
  // resumes and gives the uninterrupted run's cases and products. A file switched to WAL
  // without tables (state 2) is no longer one of them: CreateDatabaseFile renames the file
  // only with its tables, so such a file is damage and refused (a valid SQLite file without
  // tables was taken for an empty run).
  for (int state = 0; state < 4; ++state) {
    INFO("state " << state);
    const fs::path folder = engine_test::MakeTempFolder("engine_creation_killed");
    const fs::path work = folder / ".out.cases";
    fs::create_directories(work);
    engine_test::WriteText(work / "clutchopt-work-folder.txt", "clutchopt's work folder\n");
    const fs::path database = work / "cases.sqlite";
    if (state == 1) {
      engine_test::WriteText(work / "cases.sqlite.new", "");
      engine_test::WriteText(work / "cases.sqlite.new-journal", "");
    }
    if (state >= 2) {
      sqlite3* db = nullptr;
      REQUIRE(sqlite3_open(database.c_str(), &db) == SQLITE_OK);
      REQUIRE(sqlite3_exec(db, "PRAGMA journal_mode=WAL", nullptr, nullptr, nullptr) == SQLITE_OK);
      if (state == 3) {
        sqlite3_close(db);
        engine::CaseStore tables(database);  // the tables, no study row, no section
        tables.Close();
      } else {
        sqlite3_close(db);
      }
    }
    // Without --resume the leftover is refused; with it the run is completed.
    CHECK_THROWS(RunTestStudy(folder, "cases = 40\nscale = 1.3\nfail_ids = [7]\n", 2));
    if (state == 2) {
      CHECK_THROWS_WITH(RunTestStudy(folder, "cases = 40\nscale = 1.3\nfail_ids = [7]\n", 2, StudyResume::kResume),
                        Catch::Contains(": --resume: a database without clutchopt's tables (missing: study, sections, "
                                        "columns, cases)"));
      CHECK(fs::is_regular_file(database));  // left as it was
      fs::remove_all(folder);
      continue;
    }
    const StudyOutcome outcome = RunTestStudy(folder, "cases = 40\nscale = 1.3\nfail_ids = [7]\n", 2, StudyResume::kResume);
    CHECK(outcome.evaluated_cases == 40);
    CHECK(engine_test::DumpCases(folder / "out" / "cases.sqlite") == expected);
    CHECK(engine_test::ReadText(folder / "out" / "cases" / "cases.csv") ==
          engine_test::ReadText(reference / "out" / "cases" / "cases.csv"));
    CHECK_FALSE(fs::exists(work));
    fs::remove_all(folder);
  }
  fs::remove_all(reference);
}

}  // namespace studies_engine_test
