// studies/engine/case_checksum.hpp: CaseChecksum is FNV-1a 64 of the documented bytes (checked
// against a byte string built here and an FNV-1a written out here), changes with every
// covered field, and is blind to what the database cannot tell apart (NaN bits, -0.0) and to
// the uncovered seconds and worker.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>

#include "studies/engine/case_checksum.hpp"

namespace studies_engine_case_checksum_test {  // each test file in its own namespace: unity batches

using clutchopt::engine::CaseChecksum;
using clutchopt::engine::CaseRecord;

std::string Fnv(const std::string& bytes) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (const unsigned char c : bytes) hash = (hash ^ c) * 0x100000001b3ULL;
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

template <typename T>
std::string Bits(T value) {
  std::string bytes(sizeof value, '\0');
  std::memcpy(bytes.data(), &value, sizeof value);
  return bytes;
}

CaseRecord Done() {
  CaseRecord record;
  record.id = 7;
  record.done = true;
  record.seconds = 0.5;
  record.worker = "thread 1";
  record.inputs = {2500.0, 3e4};
  record.outputs = {1.25, -3.0};
  return record;
}

TEST_CASE("CaseChecksum is FNV-1a of the section, id, status, error, inputs and outputs", "[case_checksum]") {
  const std::string expected_bytes = std::string("qs") + '\0' + Bits<std::int64_t>(7) + "done" + '\0' + '\0' +
                                     Bits<std::uint64_t>(2) + Bits(2500.0) + Bits(3e4) + Bits<std::uint64_t>(2) + Bits(1.25) +
                                     Bits(-3.0);
  CHECK(CaseChecksum("qs", Done()) == Fnv(expected_bytes));
}

TEST_CASE("CaseChecksum changes with each covered field and not with seconds or worker", "[case_checksum]") {
  const std::string base = CaseChecksum("qs", Done());
  auto changed = [&](auto edit) {
    CaseRecord record = Done();
    edit(record);
    return CaseChecksum("qs", record) != base;
  };
  CHECK(changed([](CaseRecord& r) { r.id = 8; }));
  CHECK(changed([](CaseRecord& r) { r.outputs[0] = std::nextafter(1.25, 2.0); }));
  CHECK(changed([](CaseRecord& r) { r.inputs[1] = 3.0001e4; }));
  CHECK(changed([](CaseRecord& r) { r.outputs[1] = std::numeric_limits<double>::quiet_NaN(); }));
  CHECK(changed([](CaseRecord& r) { r.done = false, r.error = "x"; }));
  CHECK(CaseChecksum("qt", Done()) != base);
  CHECK_FALSE(changed([](CaseRecord& r) { r.seconds = 9.0, r.worker = "rank 3"; }));
  // What SQLite gives back the same: -0.0 as 0.0, any NaN as NULL; a failed case's error up
  // to a NUL, and no outputs.
  CaseRecord zero = Done(), negative_zero = Done();
  zero.inputs[0] = 0.0;
  negative_zero.inputs[0] = -0.0;
  CHECK(CaseChecksum("qs", zero) == CaseChecksum("qs", negative_zero));
  CaseRecord quiet = Done(), signalling = Done();
  quiet.inputs[0] = std::numeric_limits<double>::quiet_NaN();
  signalling.inputs[0] = -std::numeric_limits<double>::quiet_NaN();
  CHECK(CaseChecksum("qs", quiet) == CaseChecksum("qs", signalling));
  CaseRecord failed = Done(), cut = Done();
  failed.done = cut.done = false;
  failed.error = "bad";
  cut.error = std::string("bad") + '\0' + "tail";
  cut.outputs.clear();
  CHECK(CaseChecksum("qs", failed) == CaseChecksum("qs", cut));
}

}  // namespace studies_engine_case_checksum_test
