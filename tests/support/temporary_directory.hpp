// A fresh, uniquely named directory for one test (mkdtemp), removed with its contents when
// the object goes out of scope. Tests run in parallel under `ctest -j`; a fixed name such
// as /tmp/clutchopt_test_x would let two of them write into the same place.
#pragma once

#include <stdlib.h>  // mkdtemp (POSIX)

#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace clutchopt::testing {

/// Creates a new directory TMPDIR/clutchopt_<prefix>_XXXXXX (unique: mkdtemp) and returns it.
inline std::filesystem::path MakeTemporaryDirectory(const std::string& prefix) {
  const std::string pattern = (std::filesystem::temp_directory_path() / ("clutchopt_" + prefix + "_XXXXXX")).string();
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  if (mkdtemp(buffer.data()) == nullptr) throw std::runtime_error("mkdtemp failed for " + pattern);
  return std::filesystem::path(buffer.data());
}

/// A directory made by MakeTemporaryDirectory, removed with its contents on destruction.
class TemporaryDirectory {
 public:
  explicit TemporaryDirectory(const std::string& prefix) : path_(MakeTemporaryDirectory(prefix)) {}
  ~TemporaryDirectory() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TemporaryDirectory(const TemporaryDirectory&) = delete;
  TemporaryDirectory& operator=(const TemporaryDirectory&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::filesystem::path& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

}  // namespace clutchopt::testing
