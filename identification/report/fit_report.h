// What identification writes: FIT.json (docs/identification.md lists every key), the
// check-log JSON, a parameter file in the format of params/, and the data of a report
// directory: the measured and simulated outputs (fit.csv), fit.json and a summary
// (Markdown).  The plots of a report are drawn from those files by
// identification/report/plot_fit.py, which the command line runs (apps/heli/plots.h).
// Every file is written through AtomicFileWriter: complete or absent.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "identification/compatibility/compatibility_check.h"
#include "identification/pipeline/identify.h"

namespace heli {
namespace ident {

using Json = nlohmann::ordered_json;

Json CompatibilityJson(const CompatibilityResult& check, const PreparedLog& log);
// One estimate (estimate, std, cr_percent, ...) and the uncertainty block, as in FIT.json.
Json EstimateJson(const Estimate& estimate);
Json UncertaintyJson(const UncertaintyResult& uncertainty);
Json FitJson(const IdentifyReport& report);
// The prediction figures of a validation (per output RMS, VAF, Theil's U; acceptable when
// every Theil's U is within kTheilUGuideline), as FIT.json's "validation" and as the whole
// of `heli validate --json`.
Json ValidationResultJson(const OutputErrorResult& result, const PreparedLog& log);
Json ValidationJson(const ValidationReport& report);

// A parameter file in the format of params/ (docs/parameter-files.md): every parameter of
// the model, the identified ones with their estimate and a source that records the fit.
std::string ParameterFileYaml(const IdentifyReport& report, const std::string& name);

// Creates `directory` and its parents; throws InputError if it cannot or it is not a directory.
void MakeDirectory(const std::string& directory);
// What a parameter file records of any fit: the tool and the data it fitted, the start
// values, every parameter after the fit and the estimates.
struct IdentifiedParameters {
  std::string tool;  // "heli identify", "heli freq-fit"
  std::string model;
  std::string data_path;  // the log or the frequency-response file
  const ModelParameters* init = nullptr;
  const std::vector<double>* parameters = nullptr;
  const std::vector<Estimate>* estimates = nullptr;
};
std::string ParameterFileYaml(const IdentifiedParameters& fit, const std::string& name);

// The name of the parameter set a parameter file written to `path` holds (--params-out):
// its file name without ".yaml".
std::string ParameterSetNameOf(const std::string& path);

// Writes fit.csv, fit.json and summary.md into `directory` (created if needed); throws
// InputError if the directory cannot be written.
void WriteReport(const std::string& directory, const OutputErrorResult& fit, const Json& json,
                 const std::string& title);

}  // namespace ident
}  // namespace heli
