// The report page's script and style sheet (studies/io/report_page_assets/report.js and
// report.css), compiled into clutchopt by studies/io/embed_report_page_assets.cmake so that
// every page carries them inline: the page needs no file beside it and no network.
#pragma once

namespace clutchopt {

/// The text of report.js.
const char* ReportPageScript();
/// The text of report.css.
const char* ReportPageStyle();

}  // namespace clutchopt
