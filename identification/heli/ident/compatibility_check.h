// Data-compatibility check of a flight log (flight-path reconstruction, Jategaonkar ch. 10):
// are the logged attitude and velocity the integrals of the logged body rates and specific
// forces?  The kinematics model (derivation/models/kinematics.py) is fitted by the same
// output-error machinery as identification, with the rates and accelerations as inputs:
// per channel a scale factor, a bias and a time shift are estimated with their standard
// deviations, and a log whose channels disagree is flagged before any aerodynamic fit.
//
// Channels: roll_rate and pitch_rate when roll and pitch are logged; yaw_rate when yaw is
// logged; accel_x/y/z when the NED velocity and yaw are logged.  Sensor model
// measured = scale * true + bias; time_shift_s > 0 means the channel's samples are late
// relative to the integrated reference (the consistent value at t is the logged value at
// t + time_shift_s).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "heli/ident/output_error.h"
#include "heli/ident/uniform_log.h"

namespace heli {
namespace ident {

struct CompatibilityOptions {
  double segment_s = 10.0;            // segments with free initial attitude and velocity
  bool estimate_time_shifts = true;
  double max_time_shift_s = 0.2;
  double scale_tolerance = 0.05;      // |scale - 1| beyond this (and 3 std) is a finding
  double vaf_limit_percent = 95.0;    // a worse reconstruction, well above the noise, is a finding
  int threads = 1;
  DerivativeMethod derivatives = DerivativeMethod::kAnalytic;
};

struct ChannelCheck {
  std::string name;
  std::string unit;
  bool checked = false;
  std::string reason;  // why not, when not checked
  double scale = 1.0, scale_std = kNaN;
  double bias = 0.0, bias_std = kNaN;
  double time_shift_s = 0.0, time_shift_s_std = kNaN;
};

struct CompatibilityResult {
  std::vector<ChannelCheck> channels;  // roll_rate, pitch_rate, yaw_rate, accel_x, accel_y, accel_z
  bool consistent = true;
  std::vector<std::string> warnings;
  std::vector<std::string> notes;
  OutputErrorResult fit;               // the reconstruction fit (outputs, uncertainty, trace)
};

// Throws InputError if the log has no attitude and rates to check.
CompatibilityResult CheckCompatibility(const UniformLog& log, const std::vector<std::pair<int, int>>& runs,
                                       const CompatibilityOptions& options = {});

}  // namespace ident
}  // namespace heli
