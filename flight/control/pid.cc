#include "flight/control/pid.h"

#include <cmath>

#include "flight/angles.h"

namespace heli {
namespace flight {

namespace st = plant::state;
namespace in = plant::input;

template <typename Scalar>
Pid<Scalar>::Pid(const PidGains& gains, double input_limit)
    : gains_(gains),
      g_{Scalar(gains.collective_trim),
         Scalar(gains.kp_z),
         Scalar(gains.ki_z),
         Scalar(gains.kd_z),
         Scalar(gains.kp_x),
         Scalar(gains.ki_x),
         Scalar(gains.kd_x),
         Scalar(gains.k_pitch),
         Scalar(gains.k_pitch_rate),
         Scalar(gains.kp_y),
         Scalar(gains.ki_y),
         Scalar(gains.kd_y),
         Scalar(gains.k_roll),
         Scalar(gains.k_roll_rate),
         Scalar(gains.kp_yaw),
         Scalar(gains.ki_yaw),
         Scalar(gains.kd_yaw)},
      input_limit_(input_limit) {}

template <typename Scalar>
typename Pid<Scalar>::Errors Pid<Scalar>::TrackingErrors(const State<Scalar>& x, const Reference<Scalar>& r,
                                                         bool with_rates) {
  using std::cos;
  using std::sin;
  const Scalar psi = x(st::kYaw);
  const Scalar c = cos(psi), s = sin(psi);
  const Vector3<Scalar> e = x.template segment<3>(st::kNorth) - r.position;
  Errors err{};
  err.x = c * e(0) + s * e(1);
  err.y = -s * e(0) + c * e(1);
  err.z = e(2);
  err.yaw = WrapAngle(Scalar(psi - r.yaw));
  if (!with_rates) return err;
  const Vector3<Scalar> e_rate = x.template segment<3>(st::kVNorth) - r.velocity;
  err.x_rate = c * e_rate(0) + s * e_rate(1);
  err.y_rate = -s * e_rate(0) + c * e_rate(1);
  err.z_rate = e_rate(2);
  // psi_dot from the Euler kinematics (3).
  const Scalar phi = x(st::kRoll), theta = x(st::kPitch);
  const Scalar psi_dot = (sin(phi) * x(st::kPitchRate) + cos(phi) * x(st::kYawRate)) / cos(theta);
  err.yaw_rate = psi_dot - r.yaw_rate;
  return err;
}

template <typename Scalar>
Status Pid<Scalar>::Output(const State<Scalar>& x, const InternalState<Scalar>& z, const Reference<Scalar>& r,
                           Input<Scalar>* out) const {
  const Errors e = TrackingErrors(x, r);
  const ScalarGains& g = g_;
  Input<Scalar>& u = *out;
  u(in::kDeltaCol) = g.collective_trim + g.kp_z * e.z + g.ki_z * z(kPidIntegralZ) + g.kd_z * e.z_rate;
  u(in::kDeltaLon) = (g.kp_x * e.x + g.ki_x * z(kPidIntegralX) + g.kd_x * e.x_rate) - g.k_pitch * x(st::kPitch) -
                     g.k_pitch_rate * x(st::kPitchRate);
  u(in::kDeltaLat) = -(g.kp_y * e.y + g.ki_y * z(kPidIntegralY) + g.kd_y * e.y_rate) - g.k_roll * x(st::kRoll) -
                     g.k_roll_rate * x(st::kRollRate);
  u(in::kDeltaPed) = -(g.kp_yaw * e.yaw + g.ki_yaw * z(kPidIntegralYaw) + g.kd_yaw * e.yaw_rate);
  return Status::kOk;
}

template <typename Scalar>
Status Pid<Scalar>::InternalDerivative(const State<Scalar>& x, const InternalState<Scalar>&, const Reference<Scalar>& r,
                                       const Input<Scalar>& applied, InternalState<Scalar>* z_dot) const {
  // The integrals read the errors, not their rates (the roll's and pitch's trigonometry).
  const Errors e = TrackingErrors(x, r, /*with_rates=*/false);
  // d(input)/d(integral) has the sign +, +, -, - for collective, lon, lat, pedal; stop
  // integrating when that would push a saturated input further.
  const Scalar limit = input_limit_;
  const Scalar margin = Scalar(1.0 - 1e-12);
  auto conditional = [limit, margin](Scalar error, Scalar input, Scalar sign) {
    const bool saturated_high = input >= limit * margin, saturated_low = input <= -limit * margin;
    const Scalar push = sign * error;
    if ((saturated_high && push > Scalar(0)) || (saturated_low && push < Scalar(0))) return Scalar(0);
    return error;
  };
  z_dot->resize(kPidIntegrals);
  (*z_dot)(kPidIntegralZ) = conditional(e.z, applied(in::kDeltaCol), Scalar(1));
  (*z_dot)(kPidIntegralX) = conditional(e.x, applied(in::kDeltaLon), Scalar(1));
  (*z_dot)(kPidIntegralY) = conditional(e.y, applied(in::kDeltaLat), Scalar(-1));
  (*z_dot)(kPidIntegralYaw) = conditional(e.yaw, applied(in::kDeltaPed), Scalar(-1));
  return Status::kOk;
}

template class Pid<double>;
template class Pid<float>;

}  // namespace flight
}  // namespace heli
