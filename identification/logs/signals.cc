#include "identification/logs/signals.h"

#include "runtime/common/text.h"

namespace heli {
namespace ident {

const std::vector<SignalInfo>& KnownSignals() {
  using A = SignalAxis;
  static const std::vector<SignalInfo> signals = {
      {"north", "m", "position north (NED)", A::kNorth},
      {"east", "m", "position east (NED)", A::kEast},
      {"down", "m", "position down (NED)", A::kDown},
      {"v_north", "m/s", "velocity north (NED)", A::kNorth},
      {"v_east", "m/s", "velocity east (NED)", A::kEast},
      {"v_down", "m/s", "velocity down (NED)", A::kDown},
      {"u_body", "m/s", "velocity along body x", A::kBodyX},
      {"v_body", "m/s", "velocity along body y", A::kBodyY},
      {"w_body", "m/s", "velocity along body z", A::kBodyZ},
      {"roll", "rad", "roll angle (Z-Y-X Euler)", A::kRollAngle},
      {"pitch", "rad", "pitch angle (Z-Y-X Euler)", A::kPitchAngle},
      {"yaw", "rad", "yaw angle (Z-Y-X Euler)", A::kYawAngle},
      {"roll_rate", "rad/s", "body roll rate", A::kBodyX},
      {"pitch_rate", "rad/s", "body pitch rate", A::kBodyY},
      {"yaw_rate", "rad/s", "body yaw rate", A::kBodyZ},
      {"accel_x", "m/s^2", "specific force along body x (accelerometer)", A::kBodyX},
      {"accel_y", "m/s^2", "specific force along body y (accelerometer)", A::kBodyY},
      {"accel_z", "m/s^2", "specific force along body z (accelerometer, about -g at rest)", A::kBodyZ},
      {"flap_lon", "rad", "main-rotor longitudinal flapping, tilt back positive", A::kScalar},
      {"flap_lat", "rad", "main-rotor lateral flapping, tilt right positive", A::kScalar},
      {"flybar_lon", "rad", "stabilizer-bar longitudinal flapping", A::kScalar},
      {"flybar_lat", "rad", "stabilizer-bar lateral flapping", A::kScalar},
      {"yaw_gyro_integral", "s", "integrator state of the AVCS heading-hold gyro", A::kScalar},
      {"yaw_rate_feedback", "rad/s", "yaw-damper feedback state (Mettler model)", A::kScalar},
      {"delta_lat", "1", "lateral cyclic, normalised, positive rolls right", A::kScalar},
      {"delta_lon", "1", "longitudinal cyclic, normalised, positive pitches up", A::kScalar},
      {"delta_col", "1", "collective, normalised, positive raises thrust", A::kScalar},
      {"delta_ped", "1", "pedal (yaw-rate command), normalised", A::kScalar},
      {"wind_north", "m/s", "wind velocity north (NED)", A::kNorth},
      {"wind_east", "m/s", "wind velocity east (NED)", A::kEast},
      {"wind_down", "m/s", "wind velocity down (NED)", A::kDown},
      {"wind_body_x", "m/s", "wind velocity along body x", A::kBodyX},
      {"wind_body_y", "m/s", "wind velocity along body y", A::kBodyY},
      {"wind_body_z", "m/s", "wind velocity along body z", A::kBodyZ},
      {"mass", "kg", "total mass (time-varying, for example an airdrop)", A::kScalar},
      // Sensor samples as delivered to an estimator (`heli replay`): each holds its latest
      // sample between samples, NaN before the first (`held: true` in a mapping).
      {"gnss_north", "m", "GNSS position fix north (NED)", A::kNorth},
      {"gnss_east", "m", "GNSS position fix east (NED)", A::kEast},
      {"gnss_down", "m", "GNSS position fix down (NED)", A::kDown},
      {"gnss_v_north", "m/s", "GNSS velocity fix north (NED)", A::kNorth},
      {"gnss_v_east", "m/s", "GNSS velocity fix east (NED)", A::kEast},
      {"gnss_v_down", "m/s", "GNSS velocity fix down (NED)", A::kDown},
      {"gnss_time", "s", "time of validity of the GNSS fix", A::kScalar},
      {"baro_altitude", "m", "barometric altitude (up)", A::kScalar},
      {"heading", "rad", "heading measurement (magnetometer or dual-antenna GNSS)", A::kScalar},
  };
  return signals;
}

const SignalInfo* FindSignal(const std::string& name) {
  for (const SignalInfo& s : KnownSignals()) {
    if (name == s.name) return &s;
  }
  return nullptr;
}

std::string KnownSignalList() {
  std::vector<std::string> names;
  for (const SignalInfo& s : KnownSignals()) names.push_back(s.name);
  return JoinNames(names);
}

}  // namespace ident
}  // namespace heli
