// A scratch folder for tests that run the `clutchopt` executable (CLUTCHOPT_EXECUTABLE):
// root/work is the CLI's working folder; its stdout and stderr are captured beside it, so
// they do not count as something the CLI wrote. Snapshot() lists every file and folder
// under work/ with its content, to compare the disk before and after a refused run.
#pragma once

#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

namespace clutchopt::testing {

struct CliRun {
  int exit_code;  ///< WEXITSTATUS; -1 when the process did not exit normally (a crash)
  std::string out;
  std::string err;
};

inline std::string SlurpFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

inline void WriteTextFile(const std::filesystem::path& path, const std::string& text) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

struct CliScratch {
  std::filesystem::path root;
  std::filesystem::path work;
  CliScratch() {
    std::string pattern = (std::filesystem::temp_directory_path() / "clutchopt_cli_XXXXXX").string();
    REQUIRE(::mkdtemp(pattern.data()) != nullptr);
    root = pattern;
    work = root / "work";
    std::filesystem::create_directories(work);
  }
  ~CliScratch() {
    std::error_code ignored;
    std::filesystem::remove_all(root, ignored);
  }
  CliScratch(const CliScratch&) = delete;
  CliScratch& operator=(const CliScratch&) = delete;
  /// `clutchopt ARGUMENTS` (shell syntax) in work/; `redirect_stdout` replaces the capture
  /// of stdout (e.g. "> /dev/full").
  CliRun Cli(const std::string& arguments, const std::string& redirect_stdout = "") const {
    const std::string out = redirect_stdout.empty() ? "> '" + (root / "stdout.txt").string() + "'" : redirect_stdout;
    const std::string command = "cd '" + work.string() + "' && '" CLUTCHOPT_EXECUTABLE "' " + arguments + " " + out +
                                " 2> '" + (root / "stderr.txt").string() + "'";
    const int status = std::system(command.c_str());
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return {code, redirect_stdout.empty() ? SlurpFile(root / "stdout.txt") : "", SlurpFile(root / "stderr.txt")};
  }
  std::map<std::string, std::string> Snapshot() const {
    std::map<std::string, std::string> files;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(work))
      files[std::filesystem::relative(entry.path(), work).string()] = entry.is_directory() ? "<dir>" : SlurpFile(entry.path());
    return files;
  }
};

}  // namespace clutchopt::testing
