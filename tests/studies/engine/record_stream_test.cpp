// studies/engine/record_stream.hpp: a section's records visited one at a time by case id,
// from memory (RecordsInMemory) and from cases.sqlite (StoredRecords in case_store.hpp):
// the same records in the same order either way, every pass a full pass, and nothing of
// another section.
#include <catch2/catch.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "studies/engine/case_store.hpp"
#include "studies/engine/record_stream.hpp"
#include "tests/support/temporary_directory.hpp"

namespace studies_record_stream_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt::engine;
namespace fs = std::filesystem;

CaseRecord StreamRecord(std::int64_t id, double input, double output) {
  CaseRecord r;
  r.id = id;
  r.done = true;
  r.inputs = {input};
  r.outputs = {output};
  r.worker = "thread 1";
  return r;
}

SectionInfo StreamSection(const std::string& name) {
  SectionInfo section;
  section.section = name;
  section.kind = "montecarlo";
  section.position = name == "a" ? 1 : 2;
  section.case_count = 10;
  section.signature = name + " v1";
  section.input_columns = {"x_m"};
  section.output_columns = {"y_N"};
  return section;
}

std::vector<std::int64_t> IdsOf(const RecordStream& stream) {
  std::vector<std::int64_t> ids;
  stream.ForEach([&](const CaseRecord& r) { ids.push_back(r.id); });
  return ids;
}

TEST_CASE("records in memory are visited by id, equal ids in their given order, on every pass", "[record_stream]") {
  std::vector<CaseRecord> records = {StreamRecord(5, 0.5, 50.0), StreamRecord(1, 0.1, 10.0), StreamRecord(3, 0.3, 30.0),
                                     StreamRecord(1, 0.11, 11.0)};
  const RecordsInMemory stream(records);
  CHECK(IdsOf(stream) == std::vector<std::int64_t>{1, 1, 3, 5});
  CHECK(IdsOf(stream) == std::vector<std::int64_t>{1, 1, 3, 5});  // a second pass is whole again
  std::vector<double> inputs;
  stream.ForEach([&](const CaseRecord& r) { inputs.push_back(r.inputs[0]); });
  CHECK(inputs == std::vector<double>{0.1, 0.11, 0.3, 0.5});  // stable: 0.1 was given before 0.11
  const std::vector<CaseRecord> none;
  CHECK(IdsOf(RecordsInMemory(none)).empty());
}

TEST_CASE("records streamed from cases.sqlite equal those in memory, section by section", "[record_stream]") {
  const clutchopt::testing::TemporaryDirectory folder("record_stream");
  CaseStore store(folder / "cases.sqlite");
  store.AddSection(StreamSection("a"));
  store.AddSection(StreamSection("b"));
  const double third = 1.0 / 3.0;
  std::vector<CaseRecord> a = {StreamRecord(7, third, -2.5), StreamRecord(2, 0.25, 1e-300), StreamRecord(4, 4.0, 4e5)};
  store.Append("a", a);
  store.Append("b", {StreamRecord(0, 9.0, 9.0)});
  store.Commit();
  const StoredRecords stored(store, "a");
  const RecordsInMemory held(a);
  std::vector<CaseRecord> from_file, from_memory;
  stored.ForEach([&](const CaseRecord& r) { from_file.push_back(r); });
  held.ForEach([&](const CaseRecord& r) { from_memory.push_back(r); });
  REQUIRE(from_file.size() == 3);
  REQUIRE(from_memory.size() == 3);
  for (std::size_t k = 0; k < 3; ++k) {
    CHECK(from_file[k].id == from_memory[k].id);
    CHECK(from_file[k].inputs == from_memory[k].inputs);  // bit for bit: 1/3 and 1e-300 survive SQLite's REAL
    CHECK(from_file[k].outputs == from_memory[k].outputs);
  }
  CHECK(IdsOf(stored) == std::vector<std::int64_t>{2, 4, 7});
  CHECK(IdsOf(StoredRecords(store, "b")) == std::vector<std::int64_t>{0});
}

}  // namespace studies_record_stream_test
