// A parameter file's `diaphragm_fit = "PATH"`: the summary.json a fit wrote (`clutchopt fit`,
// a [[fit]] section) loaded into the model's diaphragm.
#pragma once

#include <map>
#include <string>

#include "model/diaphragm.hpp"

namespace clutchopt {

/// Sets the DiaphragmParams fields a fit's summary.json determines ("model_diaphragm");
/// valid_travel_max becomes the smallest data range of the fits applied so far.
/// `where` ("file:line") prefixes messages; `origin` records "where (diaphragm_fit PATH)".
void ApplyDiaphragmFit(const std::string& summary_path, const std::string& where, DiaphragmParams<double>& diaphragm,
                       std::map<std::string, std::string>& origin);

}  // namespace clutchopt
