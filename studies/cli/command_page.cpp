// `clutchopt page FOLDER...`: (re)writes the interactive report page index.html of study
// output folders from the files they hold (studies/io/report_page.hpp), e.g. for folders
// written before the page existed or with `run --no-html`; `clutchopt page --index
// results` writes results/index.html, the page linking every study folder there
// (studies/io/results_index.hpp). Exit codes: 0 done; 2 a folder that is not a study output
// of clutchopt, or an index.html that is not clutchopt's (nothing written: every folder is
// checked and every page made before the first page is written).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <utility>
#include <vector>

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
    namespace fs = std::filesystem;
    for (const std::string& folder : *folders) RefuseEmptyPath(folder, "page FOLDER");
    if (index->empty() && command->count("--index") > 0) RefuseEmptyPath(*index, "page --index");
    if (folders->empty() && index->empty()) throw CLI::ValidationError("page", "name at least one study output folder or --index FOLDER");
    // Everything is checked and every page made before the first is written: a refusal (exit
    // 2) leaves the disk as it was (`page a bad` and `page a --index results` wrote a's page
    // and then refused). A folder named twice gets its page once.
    std::vector<std::string> unique;
    std::vector<fs::path> resolved;
    for (const std::string& folder : *folders) {
      // Before the lock, whose file lies beside the folder: a missing folder is named as such.
      if (!fs::is_directory(folder))
        throw InputError(PathInMessage(folder) + NotAFolder(folder) + "; allowed: a study output folder of clutchopt");
      std::error_code error;
      const fs::path canonical = fs::weakly_canonical(folder, error);
      if (std::find(resolved.begin(), resolved.end(), canonical) != resolved.end()) continue;
      resolved.push_back(canonical);
      unique.push_back(folder);
    }
    const auto refuse_unreplaceable = [](const fs::path& page) {
      std::error_code error;
      const fs::file_status status = fs::symlink_status(page, error);
      if (fs::exists(status) && status.type() != fs::file_type::regular)
        throw InputError(PathInMessage(page.string()) + ": exists and is not a regular file (a folder, link or pipe); it is "
                         "not replaced and no page was written");
    };
    std::vector<std::unique_ptr<OutputLock>> locks;
    std::vector<std::pair<fs::path, std::string>> pages;
    for (const std::string& folder : unique) {
      // summary.json is read whole: a pipe or a device of that name, or one beyond a summary's
      // size, is refused as the input readers refuse it (a FIFO was "no such file", a 6 MB
      // file "kind: not study").
      if (const auto summary = fs::path(folder) / "summary.json"; fs::exists(summary))
        CheckFileKindAndSize(summary.string(), kMaxSummaryFileBytes);
      refuse_unreplaceable(fs::path(folder) / "index.html");
      locks.push_back(std::make_unique<OutputLock>(folder, "clutchopt page"));
      for (auto& file : ReportPageFilesOfOutput(folder)) pages.push_back(std::move(file));  // the page, its marker's list
    }
    if (!index->empty()) {
      CheckResultsIndexTarget(*index);
      pages.emplace_back(fs::path(*index) / "index.html", ResultsIndexHtml(*index, resolved));
    }
    WriteTextFilesAtomically(pages);
    for (const std::string& folder : unique)
      std::fprintf(stderr, "clutchopt: wrote %s/index.html\n", MessageText(folder).c_str());  // a name's bytes escaped
    if (!index->empty()) std::fprintf(stderr, "clutchopt: wrote %s/index.html\n", MessageText(*index).c_str());
  });
}

}  // namespace clutchopt
