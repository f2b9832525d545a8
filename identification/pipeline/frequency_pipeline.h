// The pipelines behind `heli freq-response` and `heli freq-fit`, shared by the command line
// and the Python module: frequency responses with coherence from a flight log (the log
// prepared as for identify, the chosen signals with each run's mean removed, then
// identification/frequency_domain/spectral_estimation.h), and the frequency-domain fit of a
// model to a response file (identification/frequency_domain/frequency_domain_fit.h) with its
// start values.  Errors name the command line's options (--inputs, --time-range-s, --set).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "identification/frequency_domain/spectral_estimation.h"
#include "identification/pipeline/identify.h"
#include "identification/report/frequency_fit_report.h"

namespace heli {
namespace ident {

struct FrequencyResponseRequest {
  LogRequest log;                             // windows and hold-out are not used
  std::vector<std::string> inputs, outputs;   // known signals of the log, each once
  SpectralOptions options;                    // conditioning and the spectral settings
  std::vector<double> time_range_s;           // empty: the whole log; else {begin, end} [s]
  std::vector<double> frequency_range_rad_s;  // empty: automatic; else {lo, hi}, 0 < lo < hi [rad/s]
};

struct FrequencyResponseReport {
  FrequencyResponseRequest request;
  SpectralOptions options;                // as used (the frequency range applied)
  double dt = 0.0;                        // of the resampled log [s]
  std::vector<std::pair<int, int>> runs;  // the runs of valid samples used
  int samples = 0;                        // in them
  std::vector<std::string> notes;         // of preparing the log
  SpectralResult result;                  // its set with the log, mapping and sample rate
};

// Throws InputError naming the option (--inputs, --outputs, --time-range-s,
// --frequency-range-rad-s) or the file, NumericalError as EstimateFrequencyResponses.
FrequencyResponseReport RunFrequencyResponses(const FrequencyResponseRequest& request);

// `heli freq-response --json`: the response file's format (frequency_response.h) with each
// pair's multiple_coherence and excluded_frequency_rad_s, the settings and the warnings.
nlohmann::ordered_json FrequencyResponseReportJson(const FrequencyResponseReport& report);

struct FrequencyFitRequest {
  std::string responses_path;  // a file of heli freq-response --json
  std::string model = "helicopter";
  std::string init;                                        // parameter file or shipped set; empty: the model's
  std::vector<std::pair<std::string, double>> set_values;  // start values overriding `init`
  FrequencyFitOptions options;                             // initial_parameters are filled in
};

// Reads the responses and the start values, and fits; throws as FitFrequencyResponses.
FrequencyFitRun RunFrequencyFit(const FrequencyFitRequest& request);

}  // namespace ident
}  // namespace heli
