// studies/io/stop_request.hpp: a stop signal only sets the flag (the process goes on), the
// flag names the signal in ThrowIfStopRequested's StopRequested, ClearStopRequest forgets it;
// SignalName's texts.
#include <catch2/catch.hpp>

#include <signal.h>

#include <string>

#include "studies/io/stop_request.hpp"

namespace studies_stop_request_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;

TEST_CASE("SignalName names the stop signals", "[stop_request]") {
  CHECK(SignalName(SIGTERM) == "SIGTERM");
  CHECK(SignalName(SIGINT) == "SIGINT");
  CHECK(SignalName(SIGHUP) == "SIGHUP");
  CHECK(SignalName(SIGUSR1) == "signal " + std::to_string(SIGUSR1));
}

TEST_CASE("a stop signal sets the flag that ThrowIfStopRequested reports", "[stop_request]") {
  ClearStopRequest();
  CHECK(StopSignal() == 0);
  CHECK_NOTHROW(ThrowIfStopRequested("between cases"));
  InstallStopHandlers();
  REQUIRE(::raise(SIGTERM) == 0);  // handled: the process goes on
  CHECK(StopSignal() == SIGTERM);
  try {
    ThrowIfStopRequested("between cases of doe[1]");
    FAIL("no StopRequested thrown");
  } catch (const StopRequested& stop) {
    CHECK(stop.signal() == SIGTERM);
    CHECK(std::string(stop.what()) == "stopped by SIGTERM between cases of doe[1]");
  }
  ClearStopRequest();
  CHECK(StopSignal() == 0);
  CHECK_NOTHROW(ThrowIfStopRequested("between cases"));
  // Handlers back to the default, so the rest of this process is as it was.
  for (int signal : {SIGTERM, SIGINT, SIGHUP}) ::signal(signal, SIG_DFL);
}

}  // namespace studies_stop_request_test
