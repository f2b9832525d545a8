// Reference trajectories with analytic time derivatives.
//
// Position derivatives go up to the fourth (snap): the backstepping controller's
// analytic virtual-control derivatives need the reference's acceleration in alpha_P_dot,
// its jerk in alpha_V_dot and its snap in alpha_R_dot.  Heading references carry rate,
// acceleration and jerk.  Heading is unwrapped (continuous, e.g. 0 -> 3 pi / 2 around a
// square); controllers wrap the heading error with WrapAngle.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "flight/angles.h"
#include "runtime/control/reference_sample.h"
#include "runtime/simulation/minimum_snap_spline.h"

namespace heli {

class ReferenceTrajectory {
 public:
  virtual ~ReferenceTrajectory() = default;
  virtual ReferenceSample Evaluate(double t) const = 0;
  virtual std::string Describe() const = 0;
};

// Rest-to-rest profiles s(tau) on [0, 1] (constant outside) and their derivatives
// d^k s / d tau^k, k = 0..4:
//   minimum jerk  s = 10 tau^3 - 15 tau^4 + 6 tau^5: velocity and acceleration continuous,
//                 the jerk steps at the ends;
//   minimum snap  s = 35 tau^4 - 84 tau^5 + 70 tau^6 - 20 tau^7: the jerk is continuous
//                 too (what the analytic backstepping derivatives need to stay continuous:
//                 alpha_R holds the reference's jerk).
enum class LegProfile { kMinimumJerk, kMinimumSnap };
void MinimumJerk(double tau, double derivatives[5]);
void MinimumSnap(double tau, double derivatives[5]);
void RestToRestProfile(LegProfile profile, double tau, double derivatives[5]);

// The reference at t from minimum-snap splines: position and its derivatives to the snap
// from dimensions 0..2 of `position`, heading and its derivatives to the jerk from
// dimension `heading_dim` of `heading` (the same spline as `position` or another).
ReferenceSample SplineReferenceSample(const MinimumSnapSpline& position, const MinimumSnapSpline& heading,
                                      int heading_dim, double t);

// Holds a point and a heading.
class HoverReference : public ReferenceTrajectory {
 public:
  HoverReference(const Eigen::Vector3d& position, double yaw);
  ReferenceSample Evaluate(double t) const override;
  std::string Describe() const override;

 private:
  ReferenceSample sample_;
};

// A sequence of (time, position, heading) waypoints joined by rest-to-rest minimum-jerk
// segments in position and heading; held before the first and after the last.  The
// heading between waypoints turns the short way (the wrapped difference).
class WaypointReference : public ReferenceTrajectory {
 public:
  struct Waypoint {
    double time_s;
    Eigen::Vector3d position;
    double yaw;
  };
  // Throws InputError unless there is at least one waypoint and times increase.
  explicit WaypointReference(std::vector<Waypoint> waypoints, LegProfile profile = LegProfile::kMinimumJerk);
  ReferenceSample Evaluate(double t) const override;
  std::string Describe() const override;
  const std::vector<Waypoint>& waypoints() const { return waypoints_; }

 private:
  std::vector<Waypoint> waypoints_;  // headings unwrapped
  LegProfile profile_;
};

// Waypoints flown through rather than stopped at: one minimum-snap spline
// (runtime/simulation/minimum_snap_spline.h, clamped ends) through the positions and one through the
// headings (unwrapped, each turning the short way from the previous), at the waypoints'
// times.  At rest (velocity, acceleration and jerk zero) at the first and last waypoint
// only, held before and after; derivatives up to the sixth are continuous at the interior
// waypoints, up to the jerk at the first and last (the snap steps there, as on a
// minimum-snap leg).
class WaypointPathReference : public ReferenceTrajectory {
 public:
  // Throws InputError unless there is at least one waypoint and times increase.
  explicit WaypointPathReference(std::vector<WaypointReference::Waypoint> waypoints);
  ReferenceSample Evaluate(double t) const override;
  std::string Describe() const override;
  const std::vector<WaypointReference::Waypoint>& waypoints() const { return waypoints_; }

 private:
  std::vector<WaypointReference::Waypoint> waypoints_;  // headings unwrapped
  MinimumSnapSpline path_;                              // north, east, down, yaw
};

// Simulation 1 of Zhou et al. (reference controller-reconstruction.md 5.2, eq. 84'):
// hover, then four rest-to-rest legs (minimum jerk, or minimum snap) of a square at
// constant altitude, stopping at each corner; the nose points along the leg (eq. 85':
// heading of the current or last leg, held while hovering), each heading change blended
// with a turn of the same profile lasting `heading_blend_s`, centred on the corner.
class SquareReference : public ReferenceTrajectory {
 public:
  struct Options {
    double side_m = 20.0;
    double altitude_m = 10.0;  // above the origin (NED down = -altitude)
    double start_s = 5.0;      // hover before the first leg
    double leg_duration_s = 10.0;
    double heading_blend_s = 1.5;
    LegProfile profile = LegProfile::kMinimumJerk;  // legs and heading turns
  };
  explicit SquareReference(const Options& options);
  ReferenceSample Evaluate(double t) const override;
  std::string Describe() const override;

 private:
  Options options_;
  WaypointReference path_;
};

// Simulation 2 (eq. 86'): descending spiral x = R sin(w t), y = R (1 - cos(w t)),
// z = z0 + v_d t (NED, descending), constant heading.
class SpiralReference : public ReferenceTrajectory {
 public:
  struct Options {
    double radius_m = 5.0;
    double period_s = 10.0;
    double start_altitude_m = 20.0;
    double descent_rate_mps = 0.2;
    double yaw_rad = 0.0;
  };
  explicit SpiralReference(const Options& options);
  ReferenceSample Evaluate(double t) const override;
  std::string Describe() const override;

 private:
  Options options_;
};

// A figure-eight at constant altitude: the lemniscate of Gerono, in axes along and across
// the figure's long axis,
//   x = a sin(theta),  y = (b / 2) sin(2 theta),   a = length / 2, b = width,
// flown at a constant phase rate Omega = 2 pi / period after a ramp-in from hover at the
// crossing point.  Gerono rather than Bernoulli: its coordinates are single harmonics of
// the phase, so every derivative is closed-form and cheap, and its tangent never vanishes
// (x' and y' are not both zero), so the heading along the path is defined everywhere,
// also at rest.  The nose points along the path: yaw = atan2 of the horizontal velocity,
// which is the tangent direction atan2(y', x') of the curve (independent of the speed, so
// also defined while hovering before the ramp), unwrapped; over a lap it swings between
// -pi - alpha and alpha, alpha = atan(b / a), with no net turn.  Peak speed, at the
// crossing: Omega sqrt(a^2 + b^2).
//
// Ramp-in: the phase rate rises from 0 to Omega over `ramp_s` with the minimum-snap
// profile (its first three derivatives vanish at both ends), so the phase has continuous
// derivatives up to the fourth, and the position's up to the snap and the heading's up to
// the jerk are continuous at the start and end of the ramp (chain rule, Faa di Bruno).
class FigureEightReference : public ReferenceTrajectory {
 public:
  struct Options {
    double length_m = 24.0;         // extent along the long axis (2 a)
    double width_m = 12.0;          // extent across (b); length / 2 is Gerono's own shape
    double altitude_m = 10.0;       // above the origin (NED down = -altitude)
    double axis_heading_rad = 0.0;  // direction of the long axis, from north
    double period_s = 30.0;         // one lap at full phase rate
    double start_s = 5.0;           // hover at the crossing point before the ramp
    double ramp_s = 10.0;           // ramp-in of the phase rate, > 0
  };
  explicit FigureEightReference(const Options& options);
  ReferenceSample Evaluate(double t) const override;
  std::string Describe() const override;

  // The period at which the figure of `length_m` x `width_m` is flown at `peak_speed_mps`.
  static double PeriodForPeakSpeed(double length_m, double width_m, double peak_speed_mps);
  double peak_speed_mps() const;

 private:
  Options options_;
};

}  // namespace heli
