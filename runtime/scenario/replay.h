// Replay, as PX4's ekf2 replay: a logged flight's sensor samples go through the flight
// library offline, the estimator (and the controller, with the scenario's gains and
// reference) built on the ground side from the scenario exactly as the simulator builds
// them, stepped sample by sample in the simulator's order.  Replaying a `heli sim --log`
// log reproduces the in-loop estimates and commands bit for bit in double.
//
// The log is given as columns (read through a mapping by the command line,
// identification/logs): each sensor's latest sample per row, held between samples and
// NaN before the first, as `heli sim --log` writes them.  docs/flight.md, "Replay".
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "flight/status.h"
#include "runtime/common/log_row.h"
#include "runtime/model/plant_types.h"
#include "runtime/scenario/scenario.h"
#include "runtime/simulation/simulator.h"

namespace heli {

// A logged flight, one row per control sample.  An empty column: the sensor is not in the log.
struct ReplayLog {
  std::vector<double> time_s;  // strictly increasing
  // IMU: a new sample at a row when its values change (every real sample carries noise, as
  // firmware/trace reads a sim log), valid at the row's time.
  std::array<std::vector<double>, 3> gyro_rad_s, accel_mps2;
  // GNSS: a new fix when gnss_time_s changes (its time of validity, before the delivery).
  std::array<std::vector<double>, 3> gnss_position_ned_m, gnss_velocity_ned_mps;
  std::vector<double> gnss_time_s;
  // Barometer and heading: new when their value changes, valid at the row's time.
  std::vector<double> baro_altitude_m, heading_rad;
  // The log's own attitude estimate (roll, pitch, yaw), for the comparison only.
  std::array<std::vector<double>, 3> log_euler_rad;
};

// The sensors whose new samples row k of `log` carries.  A sensor's columns hold a new
// sample when they are finite and, past the first row, changed (every real sample carries
// noise); a GNSS fix when its time of validity (gnss_time) changes.  A sensor not in the log
// has none.  The replay reads a log by this rule, and firmware/trace a sim log.
struct RowSamples {
  bool imu = false, gnss = false, baro = false, heading = false;
};
RowSamples NewSamplesAt(const ReplayLog& log, size_t k);

struct ReplayOptions {
  // False: the estimator alone (a log whose commands are not this controller's); the
  // rotor observer then reads zero commands.
  bool controller = true;
  // A log without GNSS: fuse a fix of zero position and velocity every 1 / hold_position_hz
  // seconds instead (the vehicle held about its start, as PX4's EKF2 fuses a fake position
  // when it has no aiding), with the scenario's GNSS accuracies.  0: off.
  double hold_position_hz = 0.0;
  // > 0: start the filter aligned with the log: roll and pitch from the mean accelerometer
  // sample over the first align_s seconds (gravity), yaw the log's own at the first row
  // (without heading aiding a replay cannot find north: its yaw then shows the drift).
  double align_s = 0.0;
  // The attitude comparison with the log's own estimate starts here [s].
  double compare_after_s = 0.0;
};

// The replayed attitude against the log's own estimate, over the rows from compare_after_s.
struct AttitudeDifference {
  long rows = 0;
  double rms_rad[3] = {0.0, 0.0, 0.0};  // roll, pitch, yaw (wrapped)
  double max_rad[3] = {0.0, 0.0, 0.0};
};

// What a replay counted, for the summary.
struct ReplayResult {
  std::string controller;  // empty without the controller
  long rows = 0;
  long imu_samples = 0, gnss_fixes = 0, baro_samples = 0, heading_samples = 0;
  flight::HealthFlags estimator_health = flight::kHealthy;   // OR over the rows
  flight::HealthFlags controller_health = flight::kHealthy;  // OR over the rows
  long rows_saturated = 0;                                   // rows where any command was clipped to the input limit
  AttitudeDifference attitude_difference;                    // when the log has its own attitude
};

// The columns of a replay's output log: time [s] (from the log's first row), est_<state>
// for every plant state, the estimator's health flags, then (with the controller)
// <input>_cmd (the controller's output) and <input> (saturated, what is sent) and the
// controller's health flags; log_roll, log_pitch, log_yaw when the log has its attitude.
std::vector<LogChannel> ReplayColumns(const ReplayOptions& options, bool log_attitude = false);

// Replays `log` through the estimator the scenario configures (`estimator.type: ekf`), from
// the scenario's initial estimate, and records every row (ReplayColumns' order) in
// `recorder` (may be null).  Throws InputError (a scenario without the EKF, a log without
// IMU samples, time that does not increase, columns of unequal length) or NumericalError
// (the filter or the controller failed).
ReplayResult Replay(const Scenario& scenario, const ReplayLog& log, const ReplayOptions& options,
                    FlightRecorder* recorder);

}  // namespace heli
