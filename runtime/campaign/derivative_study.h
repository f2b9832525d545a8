// How good are the virtual-control derivatives?  Runs a scenario with the backstepping
// controller and compares, for every virtual-control derivative (alpha_V north/east,
// alpha_R p/q, alpha_psi), the three estimates -- the command filter, the analytic
// (design-model) derivative and the derivative along the full model -- against the exact
// derivative along the simulated trajectory (generated Jacobians times the true state
// derivative): RMS, max and relative error over the scenario's metrics window.  Also over
// a sweep of command-filter natural frequencies, and the closed-loop tracking flown with
// each derivative source.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "runtime/control/controller_types.h"
#include "runtime/scenario/scenario.h"

namespace heli {

inline constexpr int kNumVirtualControlDerivatives = 5;
extern const char* const kVirtualControlDerivativeNames[kNumVirtualControlDerivatives];

struct DerivativeError {
  double rms = 0.0;       // rms of (estimate - exact)
  double max = 0.0;       // max |estimate - exact|
  double relative = 0.0;  // rms error / rms exact
};

// The estimates compared, indexed by DerivativeSource: filter, analytic, model.
inline constexpr int kNumDerivativeSources = 3;
extern const DerivativeSource kDerivativeSourcesStudied[kNumDerivativeSources];

// One closed-loop run and the errors of every estimate in it.
struct DerivativeRun {
  DerivativeSource derivatives = DerivativeSource::kFilter;  // the source the controller flew with
  double filter_frequency_scale = 1.0;
  SimulationResult result;
  DerivativeError errors[kNumDerivativeSources][kNumVirtualControlDerivatives];  // [estimate][derivative]
  const DerivativeError& error(DerivativeSource estimate, int derivative) const {
    return errors[static_cast<int>(estimate)][derivative];
  }
  // Time series (for plots): time and, per derivative, the exact one and every estimate.
  std::vector<double> time;
  std::vector<std::vector<double>> exact;                          // [derivative][sample]
  std::vector<std::vector<double>> series[kNumDerivativeSources];  // [estimate][derivative][sample]
};

struct DerivativeStudy {
  DerivativeRun runs[kNumDerivativeSources];   // flown with each source (kDerivativeSourcesStudied)
  std::vector<DerivativeRun> frequency_sweep;  // filter source, natural frequencies scaled
  const DerivativeRun& run(DerivativeSource flown) const { return runs[static_cast<int>(flown)]; }
};

// Runs `scenario` with controller `controller` ("backstepping") flown with every source
// and for each filter natural-frequency scale factor.  `keep_series` keeps the time
// series of the runs flown with each source.  Throws InputError if the controller does
// not expose the derivative channels, or a scale is not > 0.
DerivativeStudy StudyDerivatives(const Scenario& scenario, const std::string& controller,
                                 const std::vector<double>& frequency_scales, bool keep_series = false);

// One run with derivative source `derivatives` and the filters' natural frequencies scaled.
DerivativeRun RunDerivativeCase(const Scenario& scenario, const std::string& controller, DerivativeSource derivatives,
                                double frequency_scale, bool keep_series);

// The study as `heli derivatives --summary` writes it (docs/cli.md): scenario, controller,
// metrics_window, filter_natural_frequencies_rad_s (of the unscaled filters), filter_run,
// analytic_run, model_run and frequency_sweep, each run with its tracking errors and every
// derivative's error {rms, max, relative} by estimate.
nlohmann::ordered_json DerivativeStudyJson(const Scenario& scenario, const std::string& controller,
                                           const DerivativeStudy& study);

}  // namespace heli
