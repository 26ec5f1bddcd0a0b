#include "studies/output_directory.hpp"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <stdexcept>

namespace clutchopt {
namespace fs = std::filesystem;

namespace {
std::string ShellQuote(const std::string& s) {
  std::string quoted = "'";
  for (char c : s) quoted += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}
}  // namespace

OutputDirectory::OutputDirectory(fs::path target) : target_(std::move(target)) {
  if (target_.filename().empty()) target_ = target_.parent_path();
  const fs::path parent = target_.has_parent_path() ? target_.parent_path() : fs::path(".");
  fs::create_directories(parent);
  staging_ = parent / ("." + target_.filename().string() + ".partial-" + std::to_string(::getpid()));
  fs::remove_all(staging_);
  fs::create_directories(staging_);
}

OutputDirectory::~OutputDirectory() {
  if (!committed_) {
    std::error_code ignored;
    fs::remove_all(staging_, ignored);
  }
}

void OutputDirectory::Write(const std::string& name, const std::string& content) const {
  const fs::path path = File(name);
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << content;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

void OutputDirectory::RunGnuplot(const std::string& script_name) const {
  const fs::path script = File(script_name);
  const fs::path folder = script.parent_path();
  const std::string command = "cd " + ShellQuote(folder.string()) + " && gnuplot " +
                              ShellQuote(script.filename().string()) + " 2> gnuplot.log";
  const int status = std::system(command.c_str());
  if (status != 0) {
    std::ifstream log(folder / "gnuplot.log");
    const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    throw std::runtime_error("gnuplot failed on " + script_name + " (is gnuplot installed?): " + text);
  }
  fs::remove(folder / "gnuplot.log");
}

void OutputDirectory::Commit() {
  const fs::path old = target_.string() + ".old-" + std::to_string(::getpid());
  if (fs::exists(target_)) fs::rename(target_, old);
  fs::rename(staging_, target_);
  committed_ = true;
  std::error_code ignored;
  fs::remove_all(old, ignored);
}

}  // namespace clutchopt
