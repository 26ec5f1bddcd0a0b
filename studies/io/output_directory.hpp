// Atomic output: every file of a result goes into a hidden staging folder beside the
// target; Commit() swaps it into place. A failure or an interrupt before Commit() leaves
// the previous results untouched and no partial folder behind (the destructor removes it).
//
// clutchopt only deletes or replaces what it created. Every folder it writes carries the
// marker file `.clutchopt-output` (JSON: tool, version, what wrote it and, written by
// Commit(), the list of every entry it wrote: studies/io/output_marker.hpp). The constructor
// refuses, with InputError and before any work, a target that exists and is not
// clutchopt's: a file, a symbolic link, or a folder that has content but no marker (an
// empty folder is accepted). It also refuses a target that holds one of the inputs: those
// the caller names and every file the command has read so far, directly or named in another
// file (studies/io/input_files.hpp), also when the input lies in one of the target's working
// entries beside it (`.NAME.partial-PID`, `.NAME.old-PID`, `.NAME.cases`, `.NAME.lock`);
// Commit() checks again with the files read since. From the constructor to the destructor
// the object holds the target's lock (studies/io/output_lock.hpp): a second run on the same
// target is refused while this one lives. Stale staging folders of killed runs
// (`.NAME.partial-PID`, `.NAME.old-PID` beside the target, PID a positive decimal without
// sign or leading zero: no other name is clutchopt's) are removed when their process is gone
// and they carry the marker; nothing else is ever removed. A target named like such a working
// entry is refused; so is replacing a folder in whose tree another live run holds a `.*.lock`,
// or that holds an entry its marker does not list (put there by someone else; a marker
// without a list, an older clutchopt's, lists nothing and the folder is replaced as a whole),
// both before any work and again in Commit. See docs/reliability.md.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "studies/io/emergency_cleanup.hpp"
#include "studies/io/output_lock.hpp"
#include "studies/io/output_marker.hpp"
#include "studies/io/stop_request.hpp"

namespace clutchopt {

/// The environment variable that sets the plot timeout, read where the CLI starts (main()).
inline constexpr const char* kPlotTimeoutVariable = "CLUTCHOPT_PLOT_TIMEOUT_S";
/// Seconds one gnuplot call may take unless set otherwise (the largest shipped plot, a
/// 250 000-cell surface, takes well under a minute).
inline constexpr double kDefaultPlotTimeout_s = 600.0;
/// Bounds every later RunGnuplot call to `seconds` of wall time (the process default is
/// kDefaultPlotTimeout_s); a call that takes longer is ended and reported as such.
void SetPlotTimeout(double seconds);
double PlotTimeout();

/// Throws InputError "`where`: '`name`' is not a plain folder name; ..." unless `name` is
/// one path component: not empty, no '/' or '\\', not starting with '.', UTF-8 without
/// control, bidirectional or invisible format characters (UnfitNameCharacter,
/// studies/io/text.hpp), at most 200 bytes. `where` is e.g. "study.toml:3: name".
void CheckPlainFolderName(const std::string& name, const std::string& where);

/// Throws InputError "`where`: 'NAME' ...; allowed: ..." unless `name`, which becomes part of
/// the file name `file_name` (e.g. trajectory_LABEL.csv for a variant label) inside a
/// section folder, fits what an output can hold: 1 to kMaxNameInFileBytes bytes of UTF-8
/// without control, bidirectional or invisible format characters (UnfitNameCharacter; the
/// file name then stays well below the 255-byte NAME_MAX
/// and the path below PATH_MAX with a 200-byte folder name). Before any work: a 250-byte
/// label was found only when its file was written, after every case had run.
inline constexpr std::size_t kMaxNameInFileBytes = 200;
void CheckNameInFileName(const std::string& name, const std::string& where, const std::string& file_name);

/// True when `folder` is a folder that carries clutchopt's marker file.
bool IsClutchoptOutput(const std::filesystem::path& folder);

class OutputDirectory {
 public:
  /// Checks the target (see above), takes its lock and creates the marked staging folder;
  /// `written_by` goes into the marker and the lock file ("clutchopt fit", ...); `inputs`
  /// are files named on the command line that the command reads (those read through
  /// ReadInputFile are checked without being listed). Throws InputError for a refused
  /// target, an input in the way, a target locked by another run or an unwritable parent.
  explicit OutputDirectory(std::filesystem::path target, std::string written_by = "clutchopt",
                           const std::vector<std::filesystem::path>& inputs = {});
  ~OutputDirectory();
  OutputDirectory(const OutputDirectory&) = delete;
  OutputDirectory& operator=(const OutputDirectory&) = delete;

  /// Path of a file inside the staging folder.
  std::filesystem::path File(const std::string& name) const { return staging_ / name; }
  /// Writes a whole text file into the staging folder.
  void Write(const std::string& name, const std::string& content) const;
  /// Writes a text file into the staging folder through a stream: `write` puts its content
  /// (a 10^5-row table row by row, without the whole text in memory).
  void WriteWith(const std::string& name, const std::function<void(std::ostream&)>& write) const;
  /// Runs gnuplot on a script already written into the staging folder, from the script's
  /// folder, in a process group of its own with /dev/null as input and its output into
  /// SCRIPT.gnuplot.log there (removed when it succeeds), for at most PlotTimeout() seconds:
  /// then it is killed and std::runtime_error says so. A stop signal ends it too
  /// (StopRequested). "is gnuplot installed?" only when gnuplot is not found on PATH.
  /// With SetPlotParallelism(1) (the default) it returns when gnuplot has ended; with n > 1 it
  /// starts gnuplot and returns at once, after waiting until fewer than n are running, and a
  /// failure is thrown by a later RunGnuplot or by FinishPlots.
  void RunGnuplot(const std::string& script_name) const;
  /// How many gnuplot processes may run at once (>= 1; `--jobs` for a study): n > 1 lets
  /// RunGnuplot return while its plot is drawn, so that plots run beside each other and beside
  /// the work that follows them.
  void SetPlotParallelism(int plots);
  /// Waits for every plot still running; throws the failure of the first one (in the order
  /// they were started) that failed, after ending the others. Commit() calls it first; the
  /// destructor ends the plots still running (their process groups) and reaps them.
  void FinishPlots() const;
  /// From now on RunGnuplot draws nothing: beside each script SCRIPT.gp it writes the note
  /// SCRIPT.no-plot.txt, "No plot: `reason`. ...", and records it (the study runner sets this
  /// for a section none of whose cases is done: gnuplot refuses empty data). "" draws again.
  void SkipPlots(std::string reason);
  /// Whether SkipPlots has a reason set (RunGnuplot writes notes instead of plots).
  bool PlotsSkipped() const { return !skip_plots_reason_.empty(); }
  /// The notes written instead of plots since the last call (paths inside the folder).
  std::vector<std::string> TakePlotNotes();
  /// Records every entry of the staging folder in its marker, then moves the staged folder
  /// onto the target (replacing an older clutchopt output); refuses (InputError, nothing
  /// replaced) when an input read since the constructor lies inside or the target holds an
  /// entry its marker does not list.
  void Commit();

  const std::filesystem::path& target() const { return target_; }
  const std::filesystem::path& staging() const { return staging_; }

 private:
  std::filesystem::path target_;
  std::filesystem::path staging_;
  std::string written_by_;  ///< the marker's written_by
  std::vector<std::filesystem::path> inputs_;
  std::unique_ptr<StopContext> stop_context_;  ///< a stop's message says what this run keeps (WhatIsKept)
  std::unique_ptr<OutputLock> lock_;  ///< held from before the staging folder is made until destruction
  std::unique_ptr<EmergencyFolderRemoval> emergency_removal_;  ///< a second stop signal removes the staging folder too
  std::vector<std::filesystem::path> created_parents_;  ///< parent folders the constructor made, outermost first
  /// The constructor's part after the parent folders exist: lock, checks, staging folder.
  void Prepare(const std::filesystem::path& parent, const std::string& name, const std::string& written_by);
  /// Removes the parent folders this object created (empty ones only), deepest first.
  void RemoveCreatedParents() noexcept;
  bool committed_ = false;
  bool target_existed_ = false;                     ///< the target existed when the lock was taken (Commit's message)
  std::string skip_plots_reason_;                   ///< SkipPlots: empty while plots are drawn
  mutable std::vector<std::string> plot_notes_;     ///< written by RunGnuplot (const) instead of plots
  int plot_parallelism_ = 1;                        ///< SetPlotParallelism
  struct RunningPlot {                              ///< a gnuplot process started by RunGnuplot
    pid_t child = 0;                                ///< also its process group
    std::chrono::steady_clock::time_point start;
    std::string script_name;                        ///< as given to RunGnuplot
    std::filesystem::path log;                      ///< SCRIPT.gnuplot.log
  };
  mutable std::vector<RunningPlot> running_plots_;  ///< started, not yet waited for, in start order
  /// Waits until at most `running` plots are still running (see FinishPlots for failures).
  void WaitForPlots(std::size_t running) const;
  /// Ends every running plot's process group and reaps it.
  void EndPlots() const noexcept;
};

}  // namespace clutchopt
