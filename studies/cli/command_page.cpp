// `clutchopt page FOLDER...`: (re)writes the interactive report page index.html of study
// output folders from the files they hold (studies/io/report_page.hpp), e.g. for folders
// written before the page existed or with `run --no-html`; `clutchopt page --index
// results` writes results/index.html, the page linking every study folder there
// (studies/io/results_index.hpp). Exit codes: 0 done; 2 a folder that is not a study output
// of clutchopt (nothing written for it or after it).
#include <cstdio>
#include <filesystem>

#include "studies/cli/commands.hpp"
#include "studies/io/report_page.hpp"
#include "studies/io/results_index.hpp"
#include "studies/io/input_error.hpp"
#include "studies/io/output_lock.hpp"
#include "studies/io/parameter_file.hpp"
#include "studies/io/summary_file.hpp"

namespace clutchopt {

void RegisterPageCommand(CLI::App& app) {
  auto* command = app.add_subcommand("page", "write the interactive report page (index.html) of study output folders");
  auto folders = std::make_shared<std::vector<std::string>>();
  auto index = std::make_shared<std::string>();
  command->add_option("folders", *folders, "study output folders, e.g. results/fig13");
  command->add_option("--index", *index, "also write FOLDER/index.html linking the study folders in FOLDER, e.g. results");
  command->callback([command, folders, index] {
    for (const std::string& folder : *folders) RefuseEmptyPath(folder, "page FOLDER");
    if (index->empty() && command->count("--index") > 0) RefuseEmptyPath(*index, "page --index");
    if (folders->empty() && index->empty()) throw CLI::ValidationError("page", "name at least one study output folder or --index FOLDER");
    for (const std::string& folder : *folders) {
      // Before the lock, whose file lies beside the folder: a missing folder is named as such.
      if (!std::filesystem::is_directory(folder))
        throw InputError(PathInMessage(folder) + ": no such folder; allowed: a study output folder of clutchopt");
      // summary.json is read whole: a pipe or a device of that name, or one beyond a summary's
      // size, is refused as the input readers refuse it (a FIFO was "no such file", a 6 MB
      // file "kind: not study").
      if (const auto summary = std::filesystem::path(folder) / "summary.json"; std::filesystem::exists(summary))
        CheckFileKindAndSize(summary.string(), kMaxSummaryFileBytes);
      const OutputLock lock(folder, "clutchopt page");
      WriteReportPage(folder);
      std::fprintf(stderr, "clutchopt: wrote %s/index.html\n", MessageText(folder).c_str());  // a name's bytes escaped
    }
    if (!index->empty()) {
      WriteResultsIndex(*index);
      std::fprintf(stderr, "clutchopt: wrote %s/index.html\n", MessageText(*index).c_str());
    }
  });
}

}  // namespace clutchopt
