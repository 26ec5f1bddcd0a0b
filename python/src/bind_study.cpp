// Study files (studies/study_runner.hpp): checked and run as `clutchopt run` runs them, into
// an output folder, on `jobs` threads, resumed or restarted, with progress on stderr. While a
// study runs, SIGINT, SIGTERM and SIGHUP get the CLI's handlers (studies/io/stop_request.hpp):
// the run stops cleanly at its next check point (cases done are kept, partial results are
// removed) and StopRequested(message, signal) is raised, which the package turns into
// clutchopt.StudyStopped, a KeyboardInterrupt. Python's own handlers are restored afterwards.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <signal.h>

#include <array>
#include <string>
#include <vector>

#include "python/src/bindings.hpp"
#include "python/src/errors.hpp"
#include "studies/io/input_error.hpp"
#include "studies/io/stop_request.hpp"
#include "studies/study_runner.hpp"

namespace py = pybind11;

namespace clutchopt::python {
namespace {

constexpr std::array<int, 3> kStopSignals = {SIGINT, SIGTERM, SIGHUP};

/// The CLI's stop handlers while alive; the previous handlers (Python's) again after.
class StopHandlers {
 public:
  StopHandlers() {
    for (std::size_t k = 0; k < kStopSignals.size(); ++k) ::sigaction(kStopSignals[k], nullptr, &previous_[k]);
    ClearStopRequest();
    InstallStopHandlers();
  }
  ~StopHandlers() {
    for (std::size_t k = 0; k < kStopSignals.size(); ++k) ::sigaction(kStopSignals[k], &previous_[k], nullptr);
    ClearStopRequest();
  }
  StopHandlers(const StopHandlers&) = delete;
  StopHandlers& operator=(const StopHandlers&) = delete;

 private:
  std::array<struct sigaction, kStopSignals.size()> previous_{};
};

StudyResume ResumeOf(const std::string& mode) {
  if (mode == "fresh") return StudyResume::kFresh;
  if (mode == "resume") return StudyResume::kResume;
  if (mode == "restart") return StudyResume::kRestart;
  ThrowInputError("run_study: resume mode '" + mode + "'; expected fresh, resume or restart");
}

StudyOptions OptionsOf(const std::string& study_file, const std::string& out, const std::vector<std::string>& assignments) {
  StudyOptions options;
  options.study_file = study_file;
  options.out = out;
  options.assignments = assignments;
  return options;
}

py::dict RunStudyFile(const std::string& study_file, const std::string& out, const std::vector<std::string>& assignments, int jobs,
                      const std::string& resume, bool progress, bool html) {
  StudyOptions options = OptionsOf(study_file, out, assignments);
  options.jobs = jobs;
  options.resume = ResumeOf(resume);
  options.progress = progress;
  options.html = html;
  StudyOutcome outcome;
  {
    py::gil_scoped_release release;
    const StopHandlers handlers;
    outcome = RunStudyWithOutcome(options);
  }
  py::dict result;
  result["folder"] = outcome.folder;
  result["cases"] = outcome.cases;
  result["failed_cases"] = outcome.failed_cases;
  result["evaluated_cases"] = outcome.evaluated_cases;
  result["requirements_not_met"] = outcome.requirements_not_met;
  return result;
}

void CheckStudyFile(const std::string& study_file, const std::vector<std::string>& assignments) {
  const StudyOptions options = OptionsOf(study_file, "", assignments);
  py::gil_scoped_release release;
  CheckStudy(options);
}

}  // namespace

void BindStudy(py::module_& m) {
  static py::exception<StopRequested> stop_requested(m, "StopRequested", PyExc_Exception);
  py::register_exception_translator([](std::exception_ptr error) {
    try {
      if (error) std::rethrow_exception(error);
    } catch (const StopRequested& stop) {
      PyErr_SetObject(stop_requested.ptr(), py::make_tuple(stop.what(), stop.signal()).ptr());
    }
  });
  m.def("run_study", &RunStudyFile, py::arg("study_file"), py::arg("out"), py::arg("assignments"), py::arg("jobs"),
        py::arg("resume"), py::arg("progress"), py::arg("html"), "Runs a study as `clutchopt run`; the outcome as a dict.");
  m.def("check_study", &CheckStudyFile, py::arg("study_file"), py::arg("assignments"),
        "Checks every section of a study without running it.");
}

}  // namespace clutchopt::python
