// libFuzzer target: the study TOML reader, CheckStudy (studies/study_runner.hpp), which
// reads the study and checks every section and writes nothing. The input is written to
// SCRATCH/studies/study.toml; SCRATCH/data holds copies of the shipped data/*.csv, so the
// shipped studies' "../data/..." paths resolve. The folder must still hold exactly those
// files afterwards (CheckStudy writes nothing).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "fuzz/fuzz_outcome.hpp"
#include "fuzz/scratch_file.hpp"
#include "studies/io/input_error.hpp"
#include "studies/study_runner.hpp"

namespace {

std::size_t CountEntries(const std::filesystem::path& folder) {
  std::size_t count = 0;
  for (auto it = std::filesystem::recursive_directory_iterator(folder); it != std::filesystem::recursive_directory_iterator(); ++it) ++count;
  return count;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  static const clutchopt::fuzzing::ScratchFolder folder("study_check");
  [[maybe_unused]] static const std::filesystem::path data = [] {
    const std::filesystem::path copy = folder.path() / "data";
    std::filesystem::create_directories(copy);
    for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(CLUTCHOPT_SOURCE_DIR) / "data"))
      if (entry.path().extension() == ".csv") std::filesystem::copy_file(entry.path(), copy / entry.path().filename());
    std::filesystem::create_directories(folder.path() / "studies");
    return copy;
  }();
  static const std::size_t entries_before = CountEntries(folder.path()) + 1;  // + study.toml
  clutchopt::StudyOptions options;
  options.study_file = folder.Write("studies/study.toml", std::string(reinterpret_cast<const char*>(bytes), size));
  options.out = (folder.path() / "out").string();
  try {
    clutchopt::CheckStudy(options);
  } catch (const clutchopt::InputError&) {
  } catch (const std::invalid_argument&) {
  }
  if (CountEntries(folder.path()) != entries_before) clutchopt::fuzzing::Violation("CheckStudy wrote or deleted a file");
  return 0;
}
