// The identification pipeline behind `heli check-log` and `heli identify`: load a log
// through its mapping, resample it, select time windows, low-pass filter it, remove trims
// for perturbation models, check its kinematic consistency, and fit.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "identification/compatibility_check.h"
#include "identification/flight_log_reader.h"
#include "identification/ident_model.h"
#include "identification/log_mapping.h"
#include "identification/output_error.h"
#include "identification/types.h"
#include "identification/uniform_log.h"

namespace heli {
namespace ident {

struct LogRequest {
  std::string log_path;
  std::string mapping_path;
  double sample_rate_hz = 0.0;      // 0: the mapping's, else the log's median rate
  std::vector<TimeWindow> windows;  // empty: the whole log
  double lowpass_hz = 0.0;          // 0: no filter; applied to every signal alike
};

struct PreparedLog {
  LogMapping mapping;
  FlightLog flight;
  UniformLog uniform;
  std::vector<std::pair<int, int>> runs;  // selected valid samples
  std::vector<std::string> notes;
};

// Throws InputError with file, line and key for every problem of the mapping or the log.
PreparedLog PrepareLog(const LogRequest& request);

struct IdentifyRequest {
  LogRequest log;
  std::string model = "helicopter";
  std::string init;                                        // parameter file or shipped set; empty: the model's default
  std::vector<std::pair<std::string, double>> set_values;  // start values overriding `init`
  OutputErrorOptions fit;                                  // initial_parameters and runs are filled in
  TrimRemoval remove_trim = TrimRemoval::kAuto;            // kAuto: for perturbation models
  bool check = true;                                       // run the compatibility check first (when possible)
  CompatibilityOptions check_options;
};

struct IdentifyReport {
  IdentifyRequest request;
  PreparedLog log;
  ModelParameters init;
  std::vector<std::string> parameter_units;
  OutputErrorResult fit;
  std::optional<CompatibilityResult> check;
  std::vector<std::string> notes;
};

IdentifyReport RunIdentification(const IdentifyRequest& request);

// The states of a named channel of `model` ("rates_flapping", "roll", "pitch", "yaw",
// "heave", "full"; docs/identification.md), or an empty list when `name` is not a preset.
std::vector<std::string> SimulationPreset(const IdentModel& model, const std::string& name);

}  // namespace ident
}  // namespace heli
