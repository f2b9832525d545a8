// Second-order command filter with magnitude and rate limits (Farrell, Sharma, Polycarpou,
// JGCD 28(6) 2005; Farrell et al., IEEE TAC 54(6) 2009), controller-reconstruction.md (F4)-(F6):
//
//   q1' = q2
//   q2' = 2 zeta w_n [ S_R( (w_n / (2 zeta)) (S_M(alpha0) - q1) ) - q2 ]
//
// q1 tracks the raw command alpha0, q2 estimates its time derivative; S_M and S_R
// saturate at the magnitude and rate limits.  Without saturation it is the linear filter
// w_n^2 / (s^2 + 2 zeta w_n s + w_n^2).  Its states are internal states of the controller.
#pragma once

#include <algorithm>
#include <limits>

namespace heli {
namespace flight {

// The configuration (double, filled on the ground).
struct CommandFilterOptions {
  double natural_frequency_rad_s = 40.0;
  double damping = 0.9;
  double magnitude_limit = std::numeric_limits<double>::infinity();  // |q1| <= limit
  double rate_limit = std::numeric_limits<double>::infinity();       // |q2| <= limit per second
};

// The filter's constants in the Scalar it runs in, computed once.
template <typename Scalar>
class CommandFilter {
 public:
  CommandFilter() = default;
  explicit CommandFilter(const CommandFilterOptions& o)
      : magnitude_limit_(o.magnitude_limit),
        rate_limit_(o.rate_limit),
        rate_gain_(o.natural_frequency_rad_s / (2.0 * o.damping)),
        bandwidth_(2.0 * o.damping * o.natural_frequency_rad_s) {}

  // d/dt of the state (q1, q2) for the raw command `input`.
  void Derivative(Scalar input, Scalar q1, Scalar q2, Scalar* q1_dot, Scalar* q2_dot) const {
    const Scalar limited = std::clamp(input, -magnitude_limit_, magnitude_limit_);
    const Scalar rate_command = std::clamp(rate_gain_ * (limited - q1), -rate_limit_, rate_limit_);
    *q1_dot = q2;
    *q2_dot = bandwidth_ * (rate_command - q2);
  }

 private:
  Scalar magnitude_limit_ = Scalar(0), rate_limit_ = Scalar(0);
  Scalar rate_gain_ = Scalar(0);  // w_n / (2 zeta)
  Scalar bandwidth_ = Scalar(0);  // 2 zeta w_n
};

}  // namespace flight
}  // namespace heli
