// Tuning of the PID baseline: Nelder-Mead over the logarithms of eleven gain groups (the
// four loops; x and y share the outer-loop gains, roll and pitch the attitude damping; the
// collective trim stays the trimmed value), each bounded to [1/range, range] times its
// starting value, minimising over one scenario
//
//   J = rms |P - P_ref| [m] + w_yaw rms |psi error| [rad] + w_rate rms |d delta / dt| [1/s]
//       (+ a large penalty if the run diverges or saturates more than a limit, or if it
//        diverges with the loop gains doubled or with 40 ms of extra input delay)
//
// The input-rate term stops the optimiser from buying tracking with gains that no real
// helicopter (servo bandwidth, sensor noise) would tolerate; it is the only thing that
// does, since the simulation has perfect state feedback.  docs/pid-baseline.md.
#pragma once

#include "runtime/pid_controller.h"
#include "runtime/scenario.h"

namespace heli {

struct PidTuningOptions {
  int max_evaluations = 800;
  double yaw_weight_m_per_rad = 1.0;
  double input_rate_weight_s = 0.1;
  double max_saturated_fraction = 0.01;
  double gain_range = 5.0;
  // Robustness required of every candidate, checked by simulating the same scenario
  // again: with all loop gains multiplied by this factor (2: a 6 dB gain margin) ...
  double gain_margin_factor = 2.0;
  // ... and with this extra transport delay on the inputs (a phase-margin proxy: 40 ms
  // is 23 degrees at 10 rad/s).  A candidate that diverges in either is rejected.
  double delay_margin_s = 0.04;
};

struct PidTuningResult {
  PidGains start;
  PidGains tuned;
  double start_cost = 0.0;
  double tuned_cost = 0.0;
  int evaluations = 0;
  SimulationResult tuned_run;
  double tuned_input_rate_rms = 0.0;
};

// The cost J of `gains` on `scenario` (and the run's result and input-rate rms).
double PidTuningCost(const Scenario& scenario, const PidGains& gains, const PidTuningOptions& options,
                     SimulationResult* run = nullptr, double* input_rate_rms = nullptr);

PidTuningResult TunePid(const Scenario& scenario, const PidGains& start, const PidTuningOptions& options = {});

// Gains file text (keys of PidGainFields), with `comment` lines at the top.
std::string PidGainsYaml(const PidGains& gains, const std::vector<std::string>& comment);

}  // namespace heli
