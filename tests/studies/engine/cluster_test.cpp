// The study engine under MPI: `mpiexec -np 2 clutchopt run` gives the cases table of
// `--jobs 1` byte for byte, with cases evaluated on both ranks; --resume under MPI; a bad
// study refused by every rank with exit code 2; SIGTERM to mpiexec while the ranks evaluate
// cases keeps the committed cases, says how to continue, and --resume continues.
// Run with LSAN_OPTIONS naming tests/lsan_openmpi.supp (OpenMPI's own allocations).
#include <catch2/catch.hpp>

#include <signal.h>

#include <chrono>
#include <string>
#include <thread>

#include "tests/support/engine_test_support.hpp"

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
  // Only rank 0 prints: one line for the failed case (--no-progress: nothing else).
  const std::string text = engine_test::ReadText(log);
  const auto first = text.find("clutchopt: 1 of 150 cases failed");
  CHECK(first != std::string::npos);
  CHECK(text.find("clutchopt: 1 of 150 cases failed", first + 1) == std::string::npos);

  // --resume under MPI from the finished folder's database: nothing to evaluate, same table.
  CHECK(engine_test::Run(MpiRun({"run", "study.toml", "--out", "mpi", "--resume", "--no-progress"}), folder, log) == 3);
  CHECK(serial == engine_test::DumpCases(folder / "mpi" / "cases.sqlite"));

  // A bad study is refused by every rank with exit code 2, nothing written.
  engine_test::WriteText(folder / "bad.toml", "name = \"bad\"\n\n[[engine_test]]\nname = \"a\"\ncases = 0\n");
  CHECK(engine_test::Run(MpiRun({"run", "bad.toml", "--out", "bad", "--no-progress"}), folder, log) == 2);
  CHECK_FALSE(fs::exists(folder / "bad"));
  fs::remove_all(folder);
}

// Issue 25, item 5 under MPI: mpiexec forwards SIGTERM to the ranks; rank 0 commits the
// cases done, prints how to continue, and ends the job (MPI_Abort, as worker ranks hold cases:
// mpiexec's own exit code is OpenMPI's). Its staging folder and lock are gone; --resume
// evaluates the rest and gives the uninterrupted run.
TEST_CASE("SIGTERM to mpiexec between engine cases keeps the committed cases and --resume continues", "[engine_mpi][signals]") {
  const fs::path folder = engine_test::MakeTempFolder("engine_mpi_sigterm");
  const fs::path log = folder / "log.txt";
  const std::string study = "name = \"engine_mpi\"\n\n[[engine_test]]\nname = \"slow\"\ncases = 200\nscale = 0.7\n";
  engine_test::WriteText(folder / "reference.toml", study);
  REQUIRE(engine_test::Run({kExecutable, "run", "reference.toml", "--out", "reference", "--jobs", "1", "--no-progress"},
                           folder, log) == 0);
  // 200 cases of 50 ms on rank 0's thread and rank 1 (5 s); the first batch is committed after about 1 s.
  engine_test::WriteText(folder / "study.toml", study + "sleep_s = 0.05\n");
  const pid_t mpiexec = engine_test::Spawn(MpiRun({"run", "study.toml", "--out", "out", "--no-progress"}), folder, log);
  const fs::path work_database = folder / ".out.cases" / "cases.sqlite";
  const auto committed = [&] {
    try {
      const auto rows = Query(work_database, "SELECT count(*) FROM cases");
      return rows.empty() ? 0L : std::stol(rows[0]);
    } catch (const std::exception&) {
      return 0L;  // not created yet
    }
  };
  for (int k = 0; k < 12000 && committed() == 0; ++k) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  REQUIRE(::kill(mpiexec, SIGTERM) == 0);
  const int status = engine_test::Wait(mpiexec);
  const std::string text = engine_test::ReadText(log);
  INFO(text);
  CHECK(status != 0);
  const long kept = committed();
  REQUIRE(kept > 0);
  REQUIRE(kept < 200);
  CHECK(text.find("clutchopt: stopped by SIGTERM in section 'slow': " + std::to_string(kept) +
                  " case(s) evaluated by this run are kept in the case database; nothing was replaced: continue with the "
                  "same command and --resume\n") != std::string::npos);
  std::vector<std::string> left;
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.path().filename().string().starts_with(".out.")) left.push_back(entry.path().filename().string());
  CHECK(left == std::vector<std::string>{".out.cases"});  // rank 0 removed its staging folder and lock first
  CHECK_FALSE(fs::exists(folder / "out"));

  REQUIRE(engine_test::Run(MpiRun({"run", "study.toml", "--out", "out", "--resume", "--no-progress"}), folder, log) == 0);
  CHECK(engine_test::DumpCases(folder / "out" / "cases.sqlite") == engine_test::DumpCases(folder / "reference" / "cases.sqlite"));
  CHECK(engine_test::ReadText(folder / "out" / "summary.json").find("\"evaluated_cases\": " + std::to_string(200 - kept)) !=
        std::string::npos);
  fs::remove_all(folder);
}
