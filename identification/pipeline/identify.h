// The identification pipeline behind `heli check-log`, `heli identify` and `heli validate`:
// load one or several logs through a mapping, resample them, select time windows and hold
// some out, low-pass filter, remove trims for perturbation models, check the kinematic
// consistency, fit, and predict data the fit has not seen.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "identification/compatibility/compatibility_check.h"
#include "identification/logs/flight_log_reader.h"
#include "identification/logs/log_mapping.h"
#include "identification/logs/uniform_log.h"
#include "identification/time_domain/ident_model.h"
#include "identification/time_domain/output_error.h"
#include "identification/types.h"

namespace heli {
namespace ident {

struct LogRequest {
  std::string log_path;
  std::string mapping_path;
  double sample_rate_hz = 0.0;       // 0: the mapping's, else the log's median rate
  std::vector<TimeWindow> windows;   // empty: the whole log
  std::vector<TimeWindow> hold_out;  // inside the windows, kept out of the fit for validation
  double lowpass_hz = 0.0;           // 0: no filter; applied to every signal alike
  // Further logs of the same mapping, fitted together with the first: each is resampled at
  // the first one's rate, and windows and hold-out apply to each in its own time.
  std::vector<std::string> additional_log_paths;
};

// Where a log of several sits in the combined uniform log.
struct LogPart {
  std::string path;
  int first_sample = 0;  // in the combined log
  int samples = 0;
  double time_offset_s = 0.0;  // combined time - the log's own time
};

struct PreparedLog {
  LogMapping mapping;
  FlightLog flight;    // the first log
  UniformLog uniform;  // every log, one after the other, parted by an invalid sample
  std::vector<LogPart> parts;
  std::vector<std::pair<int, int>> runs;           // selected valid samples for the fit
  std::vector<std::pair<int, int>> held_out_runs;  // selected, and held out for validation
  std::vector<std::string> notes;

  // Every selected run, fitted or held out, in sample order.
  std::vector<std::pair<int, int>> SelectedRuns() const;
};

// Throws InputError with file, line and key for every problem of the mapping or the logs
// (logs of one mapping that do not share its signals, or whose rates differ).
PreparedLog PrepareLog(const LogRequest& request);

struct IdentifyRequest {
  LogRequest log;
  std::string model = "helicopter";
  std::string init;                                        // parameter file or shipped set; empty: the model's default
  std::vector<std::pair<std::string, double>> set_values;  // start values overriding `init`
  OutputErrorOptions fit;                                  // initial_parameters and runs are filled in
  TrimRemoval remove_trim = TrimRemoval::kAuto;            // kAuto: for perturbation models
  // Overrides fit.hold_inputs: kAuto takes the mapping's declaration, else detects it
  // (input_interpolation.h); the choice is in the report's notes.
  InputInterpolation input_interpolation = InputInterpolation::kAuto;
  bool check = true;  // run the compatibility check first (when possible)
  CompatibilityOptions check_options;
};

struct IdentifyReport {
  IdentifyRequest request;
  PreparedLog log;
  ModelParameters init;
  std::vector<std::string> parameter_units;
  OutputErrorResult fit;
  std::optional<CompatibilityResult> check;
  std::optional<OutputErrorResult> validation;  // on the held-out runs, with the fitted values
  std::vector<std::string> notes;
};

IdentifyReport RunIdentification(const IdentifyRequest& request);

// Sets the start values `set_values` (name, value) of `model`'s parameters in `init`, each
// checked against the parameter's range, its source recording the --set; throws InputError
// "--set: ..." for a name that is not a parameter of the model or a value out of range.
void SetStartValues(const IdentModel& model, const std::vector<std::pair<std::string, double>>& set_values,
                    ModelParameters* init);

// Validation of a fitted model on a log (heli validate): the log's inputs (and, for the
// states not simulated, its measured states) drive the model with the parameters and
// delays held fixed; only each segment's initial state is fitted.  `fit` says what is
// simulated and compared (as for identify); segment_s 0 means one segment per run of valid
// samples, the strictest prediction.
struct ValidateRequest {
  LogRequest log;
  std::string model = "helicopter";
  std::string parameters;  // parameter file (heli identify --params-out) or shipped set; empty: the model's
  std::vector<std::pair<std::string, double>> delays_s;  // input delays of the fit, held fixed
  double segment_s = 0.0;  // 0: one segment per run of valid samples (overrides fit.segment_s)
  OutputErrorOptions fit;
  TrimRemoval remove_trim = TrimRemoval::kAuto;
  InputInterpolation input_interpolation = InputInterpolation::kAuto;  // as for identify
};

struct ValidationReport {
  ValidateRequest request;
  PreparedLog log;
  ModelParameters parameters;
  OutputErrorResult result;  // outputs: RMS, VAF, Theil's U; trace: measured and predicted
  std::vector<std::string> notes;
};

ValidationReport RunValidation(const ValidateRequest& request);

// Theil's U at or below this is the usual guideline for a model fit to fly with
// (Tischler & Remple: 0.25 to 0.3; the upper end is used) [1].
inline constexpr double kTheilUGuideline = 0.3;

// True when every output's Theil's U is within kTheilUGuideline: a prediction to use.
bool PredictionAcceptable(const std::vector<OutputFit>& outputs);

// The states of a named channel of `model` ("rates_flapping", "roll", "pitch", "yaw",
// "heave", "full"; docs/identification.md), or an empty list when `name` is not a preset.
std::vector<std::string> SimulationPreset(const IdentModel& model, const std::string& name);

}  // namespace ident
}  // namespace heli
