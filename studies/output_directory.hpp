// Atomic output: every file of a result goes into a hidden staging folder beside the
// target; Commit() swaps it into place. A failure or an interrupt before Commit() leaves
// the previous results untouched and no partial folder behind (the destructor removes it).
#pragma once

#include <filesystem>
#include <string>

namespace clutchopt {

class OutputDirectory {
 public:
  explicit OutputDirectory(std::filesystem::path target);
  ~OutputDirectory();
  OutputDirectory(const OutputDirectory&) = delete;
  OutputDirectory& operator=(const OutputDirectory&) = delete;

  /// Path of a file inside the staging folder.
  std::filesystem::path File(const std::string& name) const { return staging_ / name; }
  /// Writes a whole text file into the staging folder.
  void Write(const std::string& name, const std::string& content) const;
  /// Runs gnuplot on a script already written into the staging folder, from the script's folder.
  void RunGnuplot(const std::string& script_name) const;
  /// Moves the staged folder onto the target (replacing an older one).
  void Commit();

  const std::filesystem::path& target() const { return target_; }
  const std::filesystem::path& staging() const { return staging_; }

 private:
  std::filesystem::path target_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

}  // namespace clutchopt
