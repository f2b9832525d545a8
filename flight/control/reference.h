// What a controller is asked to follow at one instant: position and heading with their
// time derivatives, in the Scalar the controller runs in; and where the flight library's
// step reads it from (a trajectory generator on the flight computer, the scenario's
// reference in the simulator).
#pragma once

#include <Eigen/Core>

namespace heli {
namespace flight {

template <typename Scalar>
struct Reference {
  using Vector = Eigen::Matrix<Scalar, 3, 1>;
  Vector position = Vector::Zero();      // NED [m]
  Vector velocity = Vector::Zero();      // [m/s]
  Vector acceleration = Vector::Zero();  // [m/s^2]
  Vector jerk = Vector::Zero();          // [m/s^3]
  Vector snap = Vector::Zero();          // [m/s^4]
  Scalar yaw = Scalar(0);                // [rad], unwrapped
  Scalar yaw_rate = Scalar(0);           // [rad/s]
  Scalar yaw_acceleration = Scalar(0);   // [rad/s^2]
  Scalar yaw_jerk = Scalar(0);           // [rad/s^3]

  template <typename Other>
  Reference<Other> Cast() const {
    Reference<Other> r;
    r.position = position.template cast<Other>();
    r.velocity = velocity.template cast<Other>();
    r.acceleration = acceleration.template cast<Other>();
    r.jerk = jerk.template cast<Other>();
    r.snap = snap.template cast<Other>();
    r.yaw = Other(yaw);
    r.yaw_rate = Other(yaw_rate);
    r.yaw_acceleration = Other(yaw_acceleration);
    r.yaw_jerk = Other(yaw_jerk);
    return r;
  }
};

// The reference at any time [s] (double: times accumulate over a flight).  The controller
// step reads it at the sample and at the Runge-Kutta stages of its internal states.
class ReferenceSource {
 public:
  virtual ~ReferenceSource() = default;
  virtual Reference<double> At(double time_s) const = 0;
};

}  // namespace flight
}  // namespace heli
