// The files a command reads, directly or through another file, so that OutputDirectory can
// refuse an output folder that holds one of them (studies/io/output_directory.hpp).
//
// A command names some inputs itself (the study file, `--params`, the data of `clutchopt
// fit`), but others are named inside those files: `diaphragm_fit` in a parameter file or a
// `[[montecarlo]]`/`[[robust]]` section, `design_from` in `[[montecarlo]]`/`[[sensitivity]]`,
// a study's `parameters_file`, a `[[fit]]` section's `data`. Listing them by hand at every
// OutputDirectory missed exactly those (issue 25: `--out results/fit_diaphragms` deleted the
// fits its `--params` file read). So every reader of a user's file records it here —
// ReadInputFile does for all files read through it, and the code that resolves a path named
// in a file records where it was named — and OutputDirectory checks every file recorded.
//
// Recording is scoped: an InputFileLog alive (main() holds one for the whole command,
// RunStudy one per study) collects every file recorded while it lives; without one nothing
// is kept (a library user constructing OutputDirectory directly passes its inputs itself).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace clutchopt {

struct InputFile {
  std::filesystem::path path;  ///< as given (for messages)
  std::string named_by;        ///< "FILE:LINE: FIELD" of the reference; empty: the command line
};

/// Records that the command reads `path`; `named_by` is the place that names it ("FILE:LINE:
/// FIELD", e.g. "params.toml:3: diaphragm_fit"), empty for a file named on the command line.
/// A path recorded twice is kept once, with the first non-empty `named_by`. No effect while
/// no InputFileLog is alive. Thread-safe.
void RecordInputFile(const std::filesystem::path& path, const std::string& named_by = "");

/// Every file recorded since the outermost InputFileLog alive was created, in the order
/// first recorded; empty when none is alive.
std::vector<InputFile> RecordedInputFiles();

/// While alive, RecordInputFile keeps what it records. Logs nest: the files recorded belong
/// to the outermost one and are forgotten when it ends.
class InputFileLog {
 public:
  InputFileLog();
  ~InputFileLog();
  InputFileLog(const InputFileLog&) = delete;
  InputFileLog& operator=(const InputFileLog&) = delete;
};

}  // namespace clutchopt
