// The page that links the shipped studies: results/index.html (docs/report-page.md).
// One row per study output folder below the results folder (a folder whose summary.json has
// "kind": "study"), linking the folder's index.html (its summary.json when it has no page)
// with the study's description and exit status. The one-line answers are not written twice:
// where results/README.md has a table row whose first cell links into the folder, the row's
// "what it answers" and "key figures" cells are shown as the README has them (links, code
// and bold of its Markdown kept), under the README's section headings, in its order;
// folders the README does not list follow.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace clutchopt {

/// The HTML of the index of `results`. A study folder links its index.html when it has one,
/// or when it is one of `pages_to_come` (folders whose page is written with the index).
std::string ResultsIndexHtml(const std::filesystem::path& results,
                             const std::vector<std::filesystem::path>& pages_to_come = {});

/// Refuses (InputError, nothing written) to write the index of `results`: a `results` that is
/// no folder, or an index.html there that WriteResultsIndex did not write (it starts with its
/// marker comment).
void CheckResultsIndexTarget(const std::filesystem::path& results);

/// Writes ResultsIndexHtml(results) as results/index.html atomically, after
/// CheckResultsIndexTarget(results).
void WriteResultsIndex(const std::filesystem::path& results);

/// One line of Markdown as HTML: [text](target) links, `code`, **bold**; the rest escaped.
std::string MarkdownInlineHtml(const std::string& markdown);

}  // namespace clutchopt
