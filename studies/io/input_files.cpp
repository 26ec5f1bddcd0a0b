#include "studies/io/input_files.hpp"

#include <mutex>

namespace clutchopt {
namespace fs = std::filesystem;

namespace {

struct RecordedFile {
  InputFile file;
  fs::path resolved;  // absolute, symbolic links resolved as far as they exist: one entry per file
};

// The log of the outermost InputFileLog; `depth` counts the logs alive.
struct InputFileRegistry {
  std::mutex mutex;
  int depth = 0;
  std::vector<RecordedFile> files;
};

InputFileRegistry& Registry() {
  static InputFileRegistry registry;
  return registry;
}

}  // namespace

void RecordInputFile(const fs::path& path, const std::string& named_by) {
  if (path.empty()) return;
  std::error_code error;
  fs::path resolved = fs::weakly_canonical(fs::absolute(path, error), error);
  if (error) resolved = fs::absolute(path, error).lexically_normal();
  InputFileRegistry& registry = Registry();
  const std::lock_guard<std::mutex> lock(registry.mutex);
  if (registry.depth == 0) return;
  for (RecordedFile& recorded : registry.files) {
    if (recorded.resolved != resolved) continue;
    if (recorded.file.named_by.empty() && !named_by.empty()) recorded.file.named_by = named_by;
    return;
  }
  registry.files.push_back({{path, named_by}, resolved});
}

std::vector<InputFile> RecordedInputFiles() {
  InputFileRegistry& registry = Registry();
  const std::lock_guard<std::mutex> lock(registry.mutex);
  std::vector<InputFile> files;
  for (const RecordedFile& recorded : registry.files) files.push_back(recorded.file);
  return files;
}

InputFileLog::InputFileLog() {
  InputFileRegistry& registry = Registry();
  const std::lock_guard<std::mutex> lock(registry.mutex);
  ++registry.depth;
}

InputFileLog::~InputFileLog() {
  InputFileRegistry& registry = Registry();
  const std::lock_guard<std::mutex> lock(registry.mutex);
  if (--registry.depth == 0) registry.files.clear();
}

}  // namespace clutchopt
