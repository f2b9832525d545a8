// The four-loop PID baseline of Zhou et al. (the PID "proposed in [25]"), as
// reconstructed in controller-reconstruction.md section 7: four SISO loops with the
// attitude damping a bare helicopter needs.
//
//   e = P - P_ref (NED), rotated into the heading frame: e_h = Rz(psi)^T e  (x forward, y right)
//   delta_col = trim + kp_z e_z + ki_z int e_z + kd_z de_z/dt            (e_z > 0: too low)
//   delta_lon = +(kp_x e_x + ki_x int e_x + kd_x de_x/dt) - k_pitch theta - k_q q
//   delta_lat = -(kp_y e_y + ki_y int e_y + kd_y de_y/dt) - k_roll phi - k_p p
//   delta_ped = -(kp_yaw e_psi + ki_yaw int e_psi + kd_yaw de_psi/dt)
// Signs follow the plant: delta_lon > 0 pitches up (and tilts the rotor back), delta_lat
// > 0 rolls right, delta_col > 0 raises thrust, delta_ped > 0 commands a nose-right yaw
// rate.  Error rates come from the measured velocities and rates minus the reference's.
// The four integrators are internal states; an integrator stops while its input is
// saturated in the direction the integral would push (conditional integration).
//
// Flight library: templated on Scalar, no allocation, no exceptions.  The gains' table
// (gains-file keys, units) is on the ground side (runtime/control/pid_controller.h).
#pragma once

#include "flight/control/controller.h"

namespace heli {
namespace flight {

struct PidGains {
  double collective_trim = 0.0;               // [1] collective feedforward
  double kp_z = 0.0, ki_z = 0.0, kd_z = 0.0;  // [1/m], [1/(m s)], [s/m]
  double kp_x = 0.0, ki_x = 0.0, kd_x = 0.0;
  double k_pitch = 0.0, k_pitch_rate = 0.0;  // [1/rad], [s/rad]
  double kp_y = 0.0, ki_y = 0.0, kd_y = 0.0;
  double k_roll = 0.0, k_roll_rate = 0.0;
  double kp_yaw = 0.0, ki_yaw = 0.0, kd_yaw = 0.0;  // [1/rad], [1/(rad s)], [s/rad]
};

// Internal state order: integrals of e_z, e_x, e_y, e_psi.
enum PidIntegral : int { kPidIntegralZ = 0, kPidIntegralX, kPidIntegralY, kPidIntegralYaw, kPidIntegrals };

template <typename Scalar>
class Pid final : public ControllerLaws<Scalar> {
 public:
  // `input_limit`: the loop's saturation, for the anti-windup.
  Pid(const PidGains& gains, double input_limit);

  const char* name() const override { return "pid"; }
  int num_internal_states() const override { return kPidIntegrals; }
  Status Output(const State<Scalar>& x, const InternalState<Scalar>& z, const Reference<Scalar>& r,
                Input<Scalar>* u) const override;
  Status InternalDerivative(const State<Scalar>& x, const InternalState<Scalar>& z, const Reference<Scalar>& r,
                            const Input<Scalar>& applied, InternalState<Scalar>* z_dot) const override;

  const PidGains& gains() const { return gains_; }

 private:
  struct Errors {
    Scalar z, z_rate, x, x_rate, y, y_rate, yaw, yaw_rate;
  };
  // The errors in the heading frame; their rates only `with_rates` (else zero).
  static Errors TrackingErrors(const State<Scalar>& x, const Reference<Scalar>& r, bool with_rates = true);

  PidGains gains_;
  // The gains in Scalar, in PidGains' order.
  struct ScalarGains {
    Scalar collective_trim, kp_z, ki_z, kd_z, kp_x, ki_x, kd_x, k_pitch, k_pitch_rate, kp_y, ki_y, kd_y, k_roll,
        k_roll_rate, kp_yaw, ki_yaw, kd_yaw;
  } g_;
  Scalar input_limit_;
};

extern template class Pid<double>;
extern template class Pid<float>;

}  // namespace flight
}  // namespace heli
