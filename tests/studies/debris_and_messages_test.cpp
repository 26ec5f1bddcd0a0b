// Issue 25, items 15 and 17, through the `clutchopt` executable: an output folder whose
// previous results clutchopt could move aside but not delete (a non-root user over a
// root-owned result) left a `.NAME.old-PID` folder behind after every run, silently; the
// messages echoed ESC sequences raw, a NUL cut them short, and an over-long name was blamed
// on the folder ".".
//
// "Not deletable by this user": run as root, the test runs clutchopt as the user nobody
// (setpriv) over a root-owned folder, as in the issue; run as another user, it takes the
// write permission away from the folder.
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cerrno>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "tests/support/cli_scratch.hpp"
#include "tests/support/held_cli_run.hpp"
#include "tests/support/small_studies.hpp"

namespace studies_debris_and_messages_test {  // each test file in its own namespace: unity batches

namespace fs = std::filesystem;
using namespace clutchopt::testing;  // CliRun, CliScratch, SlurpFile, WriteTextFile

namespace {

const std::string kSurface = "surface --x lever_angle_rad=0:0.2:3 --y spring.preload=1000:3000:3";
constexpr uid_t kNobody = 65534;

// Makes `folder` (and what is in it) a folder this user's clutchopt cannot delete from: as
// root, the folder stays root's and CliUnprivileged runs clutchopt as nobody, who owns the rest
// of the scratch folder; otherwise its write permission is taken away (Restore gives it back).
class Undeletable {
 public:
  Undeletable(const CliScratch& s, fs::path folder) : s_(s), folder_(std::move(folder)) {
    if (::geteuid() == 0) {
      for (const fs::path& path : {s.root, s.work}) REQUIRE(::chown(path.c_str(), kNobody, kNobody) == 0);
      for (const auto& entry : fs::recursive_directory_iterator(s.work)) {
        const std::string relative = entry.path().lexically_relative(folder_).string();
        if (!relative.empty() && !relative.starts_with("..")) continue;  // `folder` and what is in it stay root's
        REQUIRE(::lchown(entry.path().c_str(), kNobody, kNobody) == 0);
      }
    } else {
      fs::permissions(folder_, fs::perms::owner_write | fs::perms::group_write | fs::perms::others_write,
                      fs::perm_options::remove);
    }
  }
  ~Undeletable() {
    std::error_code ignored;
    fs::permissions(folder_, fs::perms::owner_all, fs::perm_options::add, ignored);
  }
  /// clutchopt ARGUMENTS in work/ as the user who cannot delete the folder.
  CliRun CliUnprivileged(const std::string& arguments) const {
    const std::string as = ::geteuid() == 0 ? "setpriv --reuid=65534 --regid=65534 --clear-groups " : "";
    const std::string command = "cd '" + s_.work.string() + "' && exec " + as + "'" CLUTCHOPT_EXECUTABLE "' " + arguments +
                                " > '" + (s_.root / "cli.out").string() + "' 2> '" + (s_.root / "cli.err").string() + "'";
    const int status = std::system(command.c_str());
    const CliRun run{WIFEXITED(status) ? WEXITSTATUS(status) : -1, SlurpFile(s_.root / "cli.out"),
                     SlurpFile(s_.root / "cli.err")};
    UNSCOPED_INFO(command << "\nexit code " << run.exit_code << "\nstderr: " << run.err);
    return run;
  }

 private:
  const CliScratch& s_;
  fs::path folder_;
};

}  // namespace

TEST_CASE("issue 25: previous results that cannot be deleted are refused before any work, leaving no .old folder", "[reliability][debris]") {
  CliScratch s("debris");
  REQUIRE(s.Cli(kSurface + " --out maps").exit_code == 0);
  const Undeletable stuck(s, s.work / "maps");
  const auto before = s.Snapshot();
  const CliRun run = stuck.CliUnprivileged(kSurface + " --out maps");
  CHECK(run.exit_code == 2);
  CHECK(run.err == "clutchopt: error: output folder 'maps': clutchopt could not delete the previous results in it: 'maps' "
                   "is not writable by this user (Permission denied); nothing was changed; allowed: a folder clutchopt may "
                   "replace as a whole: make it writable, remove it yourself, or choose another output folder\n");
  CHECK(s.Snapshot() == before);  // no .maps.old-PID, no staging folder, no lock file
  // Another folder beside it is written as usual by the same user.
  CHECK(stuck.CliUnprivileged(kSurface + " --out other").exit_code == 0);
}

TEST_CASE("a stale .old folder that cannot be deleted is reported on every run, not left silently", "[reliability][debris]") {
  CliScratch s("debris");
  // Left by an ended run: a dead process id, clutchopt's marker, old results inside.
  pid_t dead = 4194000;
  while (::kill(dead, 0) == 0 || errno != ESRCH) --dead;
  const std::string old = ".maps.old-" + std::to_string(dead);
  WriteTextFile(s.work / old / ".clutchopt-output", "{}\n");
  WriteTextFile(s.work / old / "surface.csv", "x\n");
  const Undeletable stuck(s, s.work / old);
  const std::string warning = "clutchopt: warning: cannot remove './" + old + "', left by an ended run (process " +
                              std::to_string(dead) + "): './" + old + "' is not writable by this user (Permission denied); "
                              "remove it yourself\n";
  for (int run_number = 1; run_number <= 2; ++run_number) {
    INFO("run " << run_number);
    const CliRun run = stuck.CliUnprivileged(kSurface + " --out maps");
    CHECK(run.exit_code == 0);
    CHECK_THAT(run.err, Catch::StartsWith(warning));
    // Left whole, its marker too, so that a later run with the right to delete it removes it.
    CHECK(fs::is_regular_file(s.work / old / ".clutchopt-output"));
    CHECK(fs::is_regular_file(s.work / old / "surface.csv"));
  }
}

TEST_CASE("stale staging folders that are not removed are named on stderr, never left silently", "[reliability][debris]") {
  // A non-root user over root's leftovers: a `.partial` folder it may not read (root's umask
  // 077: its marker cannot be seen), a `.old` folder without the marker (a run killed before it
  // wrote it) and a `.partial` one it may not delete; all were left without a word, exit 0.
  CliScratch s("debris");
  pid_t dead = 4194000;
  std::vector<pid_t> pids;
  while (pids.size() < 4) {
    if (::kill(dead, 0) != 0 && errno == ESRCH) pids.push_back(dead);
    --dead;
  }
  const std::string unreadable = ".maps.partial-" + std::to_string(pids[0]);
  const std::string unmarked = ".maps.old-" + std::to_string(pids[1]);
  const std::string undeletable = ".maps.partial-" + std::to_string(pids[2]);
  const std::string empty = ".maps.partial-" + std::to_string(pids[3]);
  WriteTextFile(s.work / unreadable / ".clutchopt-output", "{}\n");
  WriteTextFile(s.work / unmarked / "surface.csv", "x\n");
  WriteTextFile(s.work / undeletable / ".clutchopt-output", "{}\n");
  WriteTextFile(s.work / undeletable / "surface.csv", "x\n");
  fs::create_directory(s.work / empty);  // killed before its marker: nothing in it, removed
  const Undeletable stuck(s, s.work / undeletable);
  if (::geteuid() == 0) {
    for (const std::string& folder : {unreadable, unmarked, empty}) {  // root's, as `undeletable`
      for (const auto& entry : fs::recursive_directory_iterator(s.work / folder)) REQUIRE(::lchown(entry.path().c_str(), 0, 0) == 0);
      REQUIRE(::chown((s.work / folder).c_str(), 0, 0) == 0);
    }
    fs::permissions(s.work / empty, fs::perms::all);  // an empty folder anyone may remove from its parent
  }
  fs::permissions(s.work / unreadable, fs::perms::owner_all, fs::perm_options::replace);  // 700: not readable by nobody
  const CliRun run = stuck.CliUnprivileged(kSurface + " --out maps");
  fs::permissions(s.work / unreadable, fs::perms::owner_all | fs::perms::group_read | fs::perms::others_read |
                                           fs::perms::group_exec | fs::perms::others_exec, fs::perm_options::replace);
  CHECK(run.exit_code == 0);
  if (::geteuid() == 0) {  // as another user the folders are this user's: only `undeletable` is stuck
    CHECK_THAT(run.err, Catch::Contains("clutchopt: warning: './" + unreadable + "', left by an ended run (process " +
                                        std::to_string(pids[0]) + "), is not removed: this user may not read it, so "
                                        "clutchopt cannot see its marker (Permission denied); remove it yourself if it "
                                        "holds nothing you need\n"));
  }
  CHECK_THAT(run.err, Catch::Contains("clutchopt: warning: './" + unmarked + "', left by an ended run (process " +
                                      std::to_string(pids[1]) + "), is not removed: it does not carry clutchopt's marker "
                                      ".clutchopt-output; remove it yourself if it holds nothing you need\n"));
  CHECK_THAT(run.err, Catch::Contains("clutchopt: warning: cannot remove './" + undeletable + "', left by an ended run "
                                      "(process " + std::to_string(pids[2]) + "): './" + undeletable + "' is not writable "
                                      "by this user (Permission denied); remove it yourself\n"));
  CHECK_THAT(run.err, Catch::EndsWith("clutchopt: wrote maps/{surface.csv,summary.json,surface.gp,surface.png,surface.svg}\n"));
  // Named, left whole; the empty one is gone.
  CHECK(fs::is_regular_file(s.work / unmarked / "surface.csv"));
  CHECK(fs::is_regular_file(s.work / undeletable / "surface.csv"));
  CHECK(fs::is_directory(s.work / unreadable) == (::geteuid() == 0));  // another user's own one is removed
  CHECK(!fs::exists(s.work / empty));
  CHECK(fs::is_regular_file(s.work / "maps/surface.csv"));
}

TEST_CASE("stale folders: only .NAME.partial-PID and .NAME.old-PID with a plain PID are clutchopt's: other names are left untouched and silent", "[reliability][debris][data-loss]") {
  // The review of 2026-12-25: a user's copy `.maps.old-backup` (cp -a of the result, so it
  // carries the marker) and `.maps.partial-mycopy` were deleted silently, exit 0: an id that is
  // no process id went through the stale-folder logic, and the marker is no proof. Only the
  // names clutchopt makes (PID a positive decimal, no sign, no leading zero) are its own.
  CliScratch s("debris");
  REQUIRE(s.Cli(kSurface + " --out maps").exit_code == 0);
  const auto copy = [&](const std::string& to) {
    fs::copy(s.work / "maps", s.work / to, fs::copy_options::recursive);
    REQUIRE(fs::is_regular_file(s.work / to / ".clutchopt-output"));
  };
  copy(".maps.old-backup");
  WriteTextFile(s.work / ".maps.old-backup/notes.txt", "precious\n");
  for (const std::string name : {".maps.partial-mycopy", ".maps.old-1x", ".maps.partial-+5", ".maps.partial-1 ",
                                 ".maps.partial-0", ".maps.old-0123", ".maps.partial-99999999999999999999"})
    copy(name);
  fs::create_directory(s.work / ".maps.partial--5");  // empty: still not clutchopt's name
  WriteTextFile(s.work / ".maps.partial-", "a file\n");
  // The working files of a live-looking run on another output, "maps.partial-1", whose name
  // starts with this one's: not maps's leftovers.
  WriteTextFile(s.work / ".maps.partial-1.lock", "123 clutchopt study sizing\n");
  WriteTextFile(s.work / ".maps.partial-1.cases/cases.sqlite", "db\n");
  WriteTextFile(s.work / ".maps.partial-1.partial-123/.clutchopt-output", "{}\n");
  WriteTextFile(s.work / ".other.partial-4194305/.clutchopt-output", "{}\n");  // another name's: not looked at
  // Without them the result and the check below could not fail: a real stale folder of this
  // name (an ended process, the marker) is still removed.
  pid_t dead = 4194000;
  while (::kill(dead, 0) == 0 || errno != ESRCH) --dead;
  const std::string stale = ".maps.partial-" + std::to_string(dead);
  copy(stale);
  auto before = s.Snapshot();
  const CliRun run = s.Cli(kSurface + " --out maps");
  CHECK(run.exit_code == 0);
  CHECK(run.err == "clutchopt: wrote maps/{surface.csv,summary.json,surface.gp,surface.png,surface.svg}\n");
  CHECK(!fs::exists(s.work / stale));
  // Everything else as it was (maps itself was rewritten: its summary differs).
  auto after = s.Snapshot();
  for (auto* entries : {&before, &after})
    std::erase_if(*entries, [&](const auto& entry) {
      return entry.first.starts_with(stale) || entry.first == "maps" || entry.first.starts_with("maps/");
    });
  CHECK(before.size() > 20);  // the copies and the other name's files are in the comparison
  CHECK(after == before);
  CHECK(SlurpFile(s.work / ".maps.old-backup/notes.txt") == "precious\n");
}

TEST_CASE("issue 25: control characters and NUL in messages are shown escaped, whole", "[reliability][messages]") {
  CliScratch s("messages");
  // A NUL and an ESC sequence in a study's string: the message goes on after the NUL, the
  // ESC is shown as \x1B, not sent to the terminal.
  WriteTextFile(s.work / "study.toml",
                "name = \"sizing\"\n[[doe]]\nname = \"d\"\nmethod = \"sob\\u0000ol\\u001b[31m\"\nsamples = 4\n"
                "factors = [ { parameter = \"spring.preload\", from = 2000.0, to = 5000.0 } ]\n"
                "outputs = [\"min_fail_safe_margin_N\"]\n");
  const auto before = s.Snapshot();
  const CliRun run = s.Cli("run study.toml");
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.err, Catch::StartsWith("clutchopt: error: study.toml:4: doe[1].method: 'sob\\x00ol\\x1B[31m'; expected full-factorial, latin-hypercube or sobol"));
  CHECK(run.err.find('\x1b') == std::string::npos);
  CHECK(std::count(run.err.begin(), run.err.end(), '\n') == 1);
  // ESC on the command line: in a --set value, and in an output folder's name (refused: a
  // control character in a folder name is never meant).
  const CliRun set = s.Cli("params --set 'spring.preload=1\x1b[2J'");
  CHECK(set.exit_code == 2);
  CHECK_THAT(set.err, Catch::Contains("1\\x1B[2J"));
  CHECK(set.err.find('\x1b') == std::string::npos);
  const CliRun out = s.Cli(kSurface + " --out 'maps\x1b[31m'");
  CHECK(out.exit_code == 2);
  CHECK(out.err == "clutchopt: error: output folder 'maps\\x1B[31m': the name holds a control character (byte 5); choose "
                   "another name\n");
  CHECK(s.Snapshot() == before);
}

TEST_CASE("issue 25: an over-long output name is blamed on the component at fault with its limit", "[reliability][messages]") {
  CliScratch s("messages");
  const auto before = s.Snapshot();
  const std::string long_name(250, 'a');
  const CliRun name = s.Cli(kSurface + " --out " + long_name);
  CHECK(name.exit_code == 2);
  CHECK(name.err == "clutchopt: error: output folder '" + std::string(40, 'a') + "...' (250 bytes): the folder name '" +
                        std::string(40, 'a') + "...' (250 bytes) is too long; allowed at most 238 bytes (its staging folder "
                        "beside it, .NAME.partial-PID, must fit the file system's 255-byte name limit)\n");
  const std::string long_component(300, 'b');
  const CliRun component = s.Cli(kSurface + " --out results/" + long_component + "/maps");
  CHECK(component.exit_code == 2);
  CHECK(component.err == "clutchopt: error: output folder 'results/" + std::string(32, 'b') + "...' (313 bytes): the path "
                             "component '" + std::string(40, 'b') + "...' (300 bytes) is longer than the file system's name "
                             "limit; allowed at most 255 bytes per component\n");
  // 238 bytes is still a name clutchopt can write.
  CHECK(s.Cli(kSurface + " --out " + std::string(238, 'c')).exit_code == 0);
  CHECK(fs::is_regular_file(s.work / std::string(238, 'c') / "surface.csv"));
  fs::remove_all(s.work / std::string(238, 'c'));
  CHECK(s.Snapshot() == before);
}

TEST_CASE("issue 25: run --no-progress prints nothing on stderr for a study that succeeds", "[reliability][messages][progress]") {
  // A many-case section, a single-run one and an optimisation (which named each solver as it
  // started): with --no-progress none of their status lines, and not the "wrote" line either.
  CliScratch s("progress");
  WriteTextFile(s.work / "study.toml",
                std::string(clutchopt::testing::kSixteenCaseDoeStudy) +
                    "[[surface]]\nname = \"aid\"\noutput = \"aiding_force_N\"\n"
                    "x = { variable = \"lever_angle_rad\", from = 0.0, to = 0.2, points = 3 }\n"
                    "y = { variable = \"spring.preload\", from = 1000.0, to = 3000.0, points = 3 }\n"
                    "[[optimize]]\nname = \"preload\"\ndiaphragm = \"upward\"\ntarget_normal_force_N = 3000.0\n"
                    "travel_points = 11\nsolvers = [\"slsqp\"]\n"
                    "[optimize.objective]\nmeasure = \"peak_abs\"\nquantity = \"motor_torque_engaging_Nm\"\n"
                    "[[optimize.variable]]\nparameter = \"spring.preload\"\nlower = 500.0\nupper = 8000.0\n"
                    "[[optimize.constraint]]\nname = \"spring_compressed\"\nquantity = \"spring_force_N\"\n"
                    "over = \"travel\"\nat_least = 100\n");
  const CliRun quiet = s.Cli("run study.toml --jobs 1 --no-progress");
  CHECK(quiet.exit_code == 0);
  CHECK(quiet.err.empty());  // was "[2/3] surface aid ... done (0.05 s)", "[3/3] optimize preload ... slsqp done ..."
  CHECK(quiet.out.empty());
  REQUIRE(fs::is_regular_file(s.work / "results/sizing/summary.json"));
  // The same study with progress: the lines --no-progress leaves out (so the check above can fail).
  const CliRun shown = s.Cli("run study.toml --jobs 1");
  CHECK(shown.exit_code == 0);
  for (const char* line : {"clutchopt: estimated work: doe quasi_static: ", "[1/3] doe quasi_static: 16 cases on 1 thread(s)\n",
                           "[2/3] surface aid ... done (", "[3/3] optimize preload ... slsqp", "clutchopt: wrote results/sizing ("})
    CHECK_THAT(shown.err, Catch::Contains(line));
}

}  // namespace studies_debris_and_messages_test

namespace studies_debris_and_messages_test {

TEST_CASE("a variant label too long or unwritable as a file name is refused before any work", "[reliability][messages]") {
  // A 250-byte label was found only when trajectory_LABEL.csv was written, after every case.
  CliScratch s("messages");
  auto study = [](const std::string& label) {
    return "name = \"sims\"\n[[simulation]]\nname = \"short\"\nduration_s = 0.05\n"
           "steps = [ { time_s = 0.01, value = 1.0 } ]\nvariants = [ { label = \"" + label + "\" } ]\n";
  };
  const std::string allowed = "; allowed: 1 to 200 bytes of UTF-8 text without control, bidirectional or invisible "
                              "format characters (it names the file trajectory_LABEL.csv)\n";
  const std::vector<std::pair<std::string, std::string>> refused = {
      {std::string(250, 'x'), "'" + std::string(40, 'x') + "...' (250 bytes) is longer than 200 bytes"},
      {std::string(201, 'y'), "'" + std::string(40, 'y') + "...' (201 bytes) is longer than 200 bytes"},
      {"", "'' is empty"},
      {"a\\u0001b", "'a\\x01b' contains a control character"},
      {"a\\u0085b", "'a\\xC2\\x85b' contains a control character"},
      {"a\\u202Eb", "'a\\xE2\\x80\\xAEb' contains the bidirectional control character U+202E, which shows the text "
                    "around it reordered"},
  };
  for (const auto& [label, why] : refused) {
    WriteTextFile(s.work / "sims.toml", study(label));
    const auto before = s.Snapshot();
    const CliRun run = s.Cli("run sims.toml --no-progress");
    INFO(label);
    CHECK(run.exit_code == 2);
    CHECK(run.err == "clutchopt: error: sims.toml:6: simulation[1].variants[1].label: " + why + allowed);
    CHECK(s.Snapshot() == before);
  }
  // 200 bytes is a label clutchopt writes.
  WriteTextFile(s.work / "sims.toml", study(std::string(200, 'z')));
  REQUIRE(s.Cli("run sims.toml --no-progress").exit_code == 0);
  CHECK(fs::is_regular_file(s.work / "results/sims/short" / ("trajectory_" + std::string(200, 'z') + ".csv")));
}

TEST_CASE("a data file's path is shown quoted in the CSV reader's messages, as in every reader's", "[reliability][messages]") {
  CliScratch s("messages");
  WriteTextFile(s.work / "my data.csv", "travel_mm,force_N\n0,0\n1,abc\n");
  WriteTextFile(s.work / "it's.csv", "travel_mm,force_N\n0,0\n1,abc\n");
  const std::string rest = ":3: column 'force_N': 'abc' is not a number; expected a finite force as a plain decimal number "
                           "(e.g. 12.5 or -1.25e3; no hex, inf, nan or spaces)\n";
  s.CheckRefused("fit 'my data.csv' --out out", "clutchopt: error: 'my data.csv'" + rest);
  s.CheckRefused("fit \"it's.csv\" --out out", "clutchopt: error: 'it's.csv'" + rest);
}

// The afternoon review of 2026-12-25: a CSV cell holding ESC or NUL was "not finite" (any cell with an i
// or n was), a 300-byte file name "does not exist", and a folder where the lock file goes
// gave no "nothing was changed".
TEST_CASE("a non-number cell, an over-long file name and a folder as lock file are named for what they are",
          "[reliability][messages]") {
  CliScratch s("messages");
  const std::string rule =
      "; expected a finite force as a plain decimal number (e.g. 12.5 or -1.25e3; no hex, inf, nan or spaces)\n";
  const std::vector<std::pair<std::string, std::string>> cells = {
      {"nan", "'nan' is not finite"},
      {"-Infinity", "'-Infinity' is not finite"},
      {"+inf", "'+inf' is not finite"},
      {"NaN(1)", "'NaN(1)' is not finite"},
      {"none", "'none' is not a number"},
      {std::string("1\x1b[31m"), "'1\\x1B[31m' is not a number"},
      {std::string("in\0f", 4), "'in\\x00f' is not a number"},
  };
  for (const auto& [cell, why] : cells) {
    INFO(why);
    WriteTextFile(s.work / "d.csv", "travel_mm,force_N\n0,0\n1," + cell + "\n");
    s.CheckRefused("fit d.csv --out out", "clutchopt: error: d.csv:3: column 'force_N': " + why + rule);
  }
  const std::string long_name(300, 'a');
  s.CheckRefused("fit " + long_name + ".csv --out out",
                 "clutchopt: error: " + long_name + ".csv: cannot open the file (File name too long)\n");
  fs::create_directories(s.work / ".maps.lock");
  s.CheckRefused(
      "surface --x lever_angle_rad=0:0.2:3 --y spring.preload=1000:3000:3 --out maps",
      "clutchopt: error: output folder 'maps': cannot create its lock file '.maps.lock': Is a directory; nothing "
      "was changed; allowed: a folder you may write to, without a folder of that name\n");
}

TEST_CASE("a NAME_mm key is reported with the key, value and range the user wrote, in mm", "[reliability][messages]") {
  CliScratch s("messages");
  WriteTextFile(s.work / "p.toml", "lever.spring_attachment_arm_mm = 99\n");
  WriteTextFile(s.work / "q.toml", "[lever]\nspring_attachment_arm_mm = 2000\n");
  const auto before = s.Snapshot();
  const std::string geometry = ": impossible geometry: l0 = 0.099 m must be less than l2 = lever.spring_pivot_distance = 0.07 m\n";
  const std::vector<std::pair<std::string, std::string>> refused = {
      {"params --set lever.spring_attachment_arm_mm=99", "--set: lever.spring_attachment_arm_mm = 99 mm" + geometry},
      {"params --params p.toml", "p.toml:1: lever.spring_attachment_arm_mm = 99 mm" + geometry},
      {"params --set lever.spring_attachment_arm_mm=-5",
       "--set: lever.spring_attachment_arm_mm = -5 mm is out of range; allowed [0.1, 1000] mm\n"},
      {"params --params q.toml", "q.toml:2: lever.spring_attachment_arm_mm = 2000 mm is out of range; allowed [0.1, 1000] mm\n"},
      // An SI key keeps its SI message.
      {"params --set lever.spring_attachment_arm=-5",
       "--set: lever.spring_attachment_arm: value -5 is out of range; allowed [0.0001, 1] m\n"},
  };
  for (const auto& [arguments, message] : refused) {
    INFO(arguments);
    CHECK(s.CheckRefused(arguments, "clutchopt: error: " + message).out.empty());
  }
  CHECK(s.Snapshot() == before);
}

TEST_CASE("a conflict between a user's value and a default names the user's key, not the default", "[reliability][messages]") {
  CliScratch s("messages");
  WriteTextFile(s.work / "g.toml", "[diaphragm]\ngate_gain = 1\n");
  const std::string conflict = "diaphragm.gate_gain = 1 1/m conflicts with the default diaphragm.normal_force_curvature: "
                               "a3 = 3000 /m must be below 2 g = 2 x diaphragm.gate_gain = 2 /m: otherwise (16) grows "
                               "without bound before the kiss point\n";
  s.CheckRefused("params --set diaphragm.gate_gain=1", "clutchopt: error: --set: " + conflict);
  s.CheckRefused("params --params g.toml", "clutchopt: error: g.toml:2: " + conflict);
}

TEST_CASE("an [[upshift]] rule between keys is reported at the key's line, not the section's", "[reliability][messages]") {
  CliScratch s("messages");
  const std::vector<std::pair<std::string, std::string>> refused = {
      {"time_step_s = 0.0001\ncontrol_period_s = 0.00001\n",
       "u.toml:6: upshift[1].control_period_s: 1e-05 is out of range; allowed [time_step_s, 0.1] s"},
      {"shift_engine_speed_rpm = 100\n",
       "u.toml:5: upshift[1].shift_engine_speed: 10.471975511965976 rad/s drops the engine to 6.0126303105467152 rad/s in "
       "2nd, below engine.idle_speed = 83.7758040957278 rad/s"},
      {"post_shift_time_s = 10\ntime_step_s = 1e-7\n",
       "u.toml:6: upshift[1].time_step_s: run time / time_step_s = 11.1 s / 1e-07 s = 111000000 RK4 steps; allowed at most "
       "20000000 (raise time_step_s or shorten pre_shift_time_s, post_shift_time_s or the shift phases)"},
  };
  for (const auto& [keys, message] : refused) {
    WriteTextFile(s.work / "u.toml", "name = \"u\"\n[[upshift]]\nname = \"a\"\n\n" + keys);
    INFO(keys);
    s.CheckRefused("run u.toml --no-progress", "clutchopt: error: " + message + "\n");
  }
}

TEST_CASE("clutchopt page refuses a summary.json that is a pipe or too large as the input readers do", "[reliability][messages]") {
  // A FIFO named summary.json was "no such file"; a 6 MB one "kind: not study".
  CliScratch s("messages");
  fs::create_directories(s.work / "piped");
  REQUIRE(::mkfifo((s.work / "piped/summary.json").c_str(), 0600) == 0);
  fs::create_directories(s.work / "large");
  WriteTextFile(s.work / "large/summary.json", "{\"kind\": \"x\", \"pad\": \"" + std::string(6 << 20, 'p') + "\"}\n");
  s.CheckRefused(
      "page piped",
      "clutchopt: error: piped/summary.json: not a regular file (a device, pipe or socket); allowed: a regular file\n");
  s.CheckRefused("page large", "clutchopt: error: large/summary.json: " + std::to_string((6 << 20) + 25) +
                                   " bytes; allowed at most 4194304 bytes\n");
}

TEST_CASE("clutchopt page checks every folder and the index before it writes any page", "[reliability][messages][data-loss]") {
  // The review of 7c05932: `page a bad` and `page a --index results` wrote a/index.html and
  // then refused with exit 2.
  CliScratch s("messages");
  WriteTextFile(s.work / "study.toml", "name = \"a\"\n[[surface]]\nname = \"map\"\n"
                                       "x = { variable = \"lever_angle_rad\", from = 0.0, to = 0.2, points = 3 }\n"
                                       "y = { variable = \"spring.preload\", from = 1000.0, to = 3000.0, points = 3 }\n");
  REQUIRE(s.Cli("run study.toml --no-progress --out results/a").exit_code == 0);  // its page listed in its marker
  REQUIRE(s.Cli("run study.toml --no-html --no-progress --out results/b").exit_code == 0);
  REQUIRE(s.Cli(kSurface + " --out results/surface").exit_code == 0);  // an output, not a study's
  fs::create_directories(s.work / "results/plain");
  fs::copy_file(s.work / "results/a/summary.json", s.work / "results/plain/summary.json");  // not marked
  WriteTextFile(s.work / "results/a/index.html", "old page\n");  // clutchopt's, edited: rewritten by a page that is written
  WriteTextFile(s.work / "README.md", "# notes\n");
  fs::create_directories(s.work / "results/nosections");
  fs::copy_file(s.work / "results/a/.clutchopt-output", s.work / "results/nosections/.clutchopt-output");
  WriteTextFile(s.work / "results/nosections/summary.json", "{\"kind\": \"study\", \"name\": \"a\"}\n");
  WriteTextFile(s.work / "results/index.html", "<html>my own index</html>\n");
  const std::string not_study = ": kind: not \"study\"; a report page is made from a study's output folder (clutchopt run)\n";
  s.CheckRefused("page results/a results/surface", "clutchopt: error: results/surface/summary.json" + not_study);
  s.CheckRefused("page results/a results/b results/plain",
                 "clutchopt: error: results/plain: not an output folder of clutchopt (no .clutchopt-output marker); its "
                 "index.html is not written\n");
  s.CheckRefused("page results/a results/missing",
                 "clutchopt: error: results/missing: no such folder; allowed: a study output folder of clutchopt\n");
  s.CheckRefused("page results/a --index results",
                 "clutchopt: error: results/index.html: exists and was not written by `clutchopt page --index`; it is not "
                 "replaced\n");
  // A file is not a folder; a summary without its sections is not a study's.
  s.CheckRefused("page results/a README.md",
                 "clutchopt: error: README.md: is a file, not a folder; allowed: a study output folder of clutchopt\n");
  s.CheckRefused("page --index README.md", "clutchopt: error: README.md: is a file, not a folder\n");
  s.CheckRefused("page results/a results/nosections",
                 "clutchopt: error: results/nosections/summary.json: sections: missing; a study's summary lists its "
                 "sections (clutchopt run writes it)\n");
  // An index.html the marker of results/b (run with --no-html) does not list is not clutchopt's.
  WriteTextFile(s.work / "results/b/index.html", "my own page\n");
  s.CheckRefused("page results/a results/b",
                 "clutchopt: error: results/b/index.html: exists and clutchopt did not write it (the folder's "
                 ".clutchopt-output does not list it); it is not replaced and no page was written; allowed: move it out "
                 "of the folder or delete it, then run again\n");
  fs::remove(s.work / "results/b/index.html");
  fs::create_directory(s.work / "results/b/index.html");  // a folder where the page goes
  s.CheckRefused("page results/a results/b",
                 "clutchopt: error: results/b/index.html: exists and is not a regular file (a folder, link or pipe); it "
                 "is not replaced and no page was written\n");
  fs::remove(s.work / "results/b/index.html");
  fs::remove(s.work / "results/index.html");
  fs::create_directory(s.work / "results/index.html");
  s.CheckRefused("page results/a --index results",
                 "clutchopt: error: results/index.html: exists and is not a regular file (a folder, link or pipe); it is "
                 "not replaced\n");
  fs::remove(s.work / "results/index.html");
  // All well: every page written, a folder named twice once; the index links the pages
  // written with it.
  const CliRun run = s.Cli("page results/a ./results/a results/b --index results");
  CHECK(run.exit_code == 0);
  CHECK(run.err == "clutchopt: wrote results/a/index.html\nclutchopt: wrote results/b/index.html\n"
                   "clutchopt: wrote results/index.html\n");
  CHECK(SlurpFile(s.work / "results/a/index.html").starts_with("<!DOCTYPE html>"));
  CHECK(SlurpFile(s.work / "results/b/index.html").starts_with("<!DOCTYPE html>"));
  const std::string index = SlurpFile(s.work / "results/index.html");
  CHECK_THAT(index, Catch::Contains("href=\"a/index.html\"") && Catch::Contains("href=\"b/index.html\""));
  std::vector<std::string> hidden;  // no .index.html.partial-PID or lock file left
  for (const auto& entry : fs::recursive_directory_iterator(s.work / "results"))
    if (entry.path().filename().string().starts_with(".") && entry.path().filename() != ".clutchopt-output")
      hidden.push_back(entry.path().string());
  CHECK(hidden.empty());
}

// Another user's interrupted run: its case database cannot be written by this user. --resume
// failed with SQLite's "attempt to write a readonly database" and the advice to discard the
// cases with --restart (afternoon review of 2026-12-25); that is no damage, and --restart no remedy.
TEST_CASE("a work folder this user may not write is refused on resume without the restart advice",
          "[reliability][messages]") {
  CliScratch s("debris");
  WriteTextFile(s.work / "study.toml", clutchopt::testing::kSixteenCaseDoeStudy);
  {
    clutchopt::testing::HeldRun held(s, "run study.toml --jobs 1 --no-progress");
    held.Kill();
  }
  REQUIRE(fs::is_regular_file(s.work / "results/.sizing.cases/cases.sqlite"));
  const Undeletable theirs(s, s.work / "results/.sizing.cases");
  const CliRun run = theirs.CliUnprivileged("run study.toml --resume --jobs 1 --no-progress");
  CHECK(run.exit_code == 2);
  CHECK(run.err ==
        "clutchopt: error: results/.sizing.cases: --resume: not writable by this user (Permission denied); "
        "nothing was changed; allowed: a work folder and case database this user may write: run as the user "
        "who wrote them, or give this user write permission\n");
  CHECK(fs::is_regular_file(s.work / "results/.sizing.cases/cases.sqlite"));
  CHECK_FALSE(fs::exists(s.work / "results/sizing"));
}

// A parameters_file this user may not read was "noperm.toml: cannot open the file", without
// the study line that names it nor the reason (the second review of 2026-12-25).
TEST_CASE("a parameters_file this user may not read is named with its key and the reason", "[reliability][messages]") {
  CliScratch s("debris");
  WriteTextFile(s.work / "noperm.toml", "spring.preload = 3000.0\n");
  WriteTextFile(s.work / "s.toml",
                "name = \"x\"\nparameters_file = \"noperm.toml\"\n[[quasi_static]]\nname = \"p\"\n"
                "at = { normal_force_N = 1000.0 }\n");
  const Undeletable theirs(s, s.work / "noperm.toml");
  fs::permissions(s.work / "noperm.toml", fs::perms::none, fs::perm_options::replace);
  const CliRun run = theirs.CliUnprivileged("run s.toml --out o --no-progress");
  fs::permissions(s.work / "noperm.toml", fs::perms::owner_read | fs::perms::owner_write, fs::perm_options::replace);
  CHECK(run.exit_code == 2);
  CHECK(run.err ==
        "clutchopt: error: s.toml:2: parameters_file: noperm.toml: cannot open the file (Permission denied)\n");
  CHECK_FALSE(fs::exists(s.work / "o"));
}

}  // namespace studies_debris_and_messages_test
