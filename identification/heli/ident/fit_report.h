// What identification writes: FIT.json (docs/identification.md lists every key), the
// check-log JSON, a parameter file `heli sim --params` can load, and a report directory
// with the measured and simulated outputs (CSV), a summary (Markdown) and plots drawn by
// identification/report/plot_fit.py with Debian's matplotlib.  Every file is written
// through AtomicFileWriter: complete or absent.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "heli/ident/compatibility_check.h"
#include "heli/ident/identify.h"

namespace heli {
namespace ident {

using Json = nlohmann::ordered_json;

Json CompatibilityJson(const CompatibilityResult& check, const PreparedLog& log);
Json FitJson(const IdentifyReport& report);

// A parameter file in the format of params/ (docs/parameter-files.md): every parameter of
// the model, the identified ones with their estimate and a source that records the fit.
std::string ParameterFileYaml(const IdentifyReport& report, const std::string& name);

// Writes fit.csv, fit.json, summary.md and the plots into `directory` (created if needed).
// Returns warnings (for example when the plots could not be drawn); throws InputError if
// the directory cannot be written.
std::vector<std::string> WriteReport(const std::string& directory, const OutputErrorResult& fit,
                                     const Json& json, const std::string& title);

}  // namespace ident
}  // namespace heli
