// The study engine under MPI: `mpiexec -np 2 clutchopt run` gives the cases table of
// `--jobs 1` byte for byte, with cases evaluated on both ranks; --resume under MPI; a bad
// study refused by every rank with exit code 2.
// Run with LSAN_OPTIONS naming tests/lsan_openmpi.supp (OpenMPI's own allocations).
#include <catch2/catch.hpp>

#include <string>

#include "tests/engine_test_support.hpp"

namespace fs = std::filesystem;
using engine_test::Query;

namespace {

const std::string kExecutable = CLUTCHOPT_TEST_KIND_EXECUTABLE;
const std::string kMpiexec = CLUTCHOPT_MPIEXEC;

std::vector<std::string> MpiRun(const std::vector<std::string>& args) {
  std::vector<std::string> all = {kMpiexec, "--allow-run-as-root", "--oversubscribe", "-np", "2", kExecutable};
  all.insert(all.end(), args.begin(), args.end());
  return all;
}

}  // namespace

TEST_CASE("mpiexec -np 2 gives the cases table of --jobs 1 byte for byte", "[engine_mpi]") {
  const fs::path folder = engine_test::MakeTempFolder("engine_mpi");
  const fs::path log = folder / "log.txt";
  engine_test::WriteText(folder / "study.toml",
                         "name = \"engine_mpi\"\n\n[[engine_test]]\nname = \"a\"\ncases = 120\nscale = 0.9\n"
                         "fail_ids = [4]\nsleep_s = 0.002\n\n[[engine_test]]\nname = \"b\"\ncases = 30\nscale = 3.0\n");
  REQUIRE(engine_test::Run({kExecutable, "run", "study.toml", "--out", "serial", "--jobs", "1", "--no-progress"},
                           folder, log) == 3);
  const int status = engine_test::Run(MpiRun({"run", "study.toml", "--out", "mpi", "--no-progress"}), folder, log);
  INFO(engine_test::ReadText(log));
  REQUIRE(status == 3);
  const auto serial = engine_test::DumpCases(folder / "serial" / "cases.sqlite");
  CHECK(serial.size() == 150);
  CHECK(serial == engine_test::DumpCases(folder / "mpi" / "cases.sqlite"));
  // Both ranks evaluated cases (dynamic chunks: rank 0's thread and rank 1).
  CHECK(Query(folder / "mpi" / "cases.sqlite", "SELECT DISTINCT worker FROM cases ORDER BY worker") ==
        std::vector<std::string>{"rank 0 thread 1", "rank 1"});
  // Only rank 0 prints: one "wrote" line.
  const std::string text = engine_test::ReadText(log);
  const auto first = text.find("clutchopt: wrote");
  CHECK(first != std::string::npos);
  CHECK(text.find("clutchopt: wrote", first + 1) == std::string::npos);

  // --resume under MPI from the finished folder's database: nothing to evaluate, same table.
  CHECK(engine_test::Run(MpiRun({"run", "study.toml", "--out", "mpi", "--resume", "--no-progress"}), folder, log) == 3);
  CHECK(serial == engine_test::DumpCases(folder / "mpi" / "cases.sqlite"));

  // A bad study is refused by every rank with exit code 2, nothing written.
  engine_test::WriteText(folder / "bad.toml", "name = \"bad\"\n\n[[engine_test]]\nname = \"a\"\ncases = 0\n");
  CHECK(engine_test::Run(MpiRun({"run", "bad.toml", "--out", "bad", "--no-progress"}), folder, log) == 2);
  CHECK_FALSE(fs::exists(folder / "bad"));
  fs::remove_all(folder);
}
