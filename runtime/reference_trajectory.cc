#include "runtime/reference_trajectory.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "runtime/errors.h"

namespace heli {

double WrapAngle(double angle) {
  const double wrapped = std::remainder(angle, 2.0 * M_PI);  // in [-pi, pi]
  return wrapped == -M_PI ? M_PI : wrapped;
}

void MinimumJerk(double tau, double d[5]) {
  if (tau <= 0.0 || tau >= 1.0) {
    d[0] = tau <= 0.0 ? 0.0 : 1.0;
    d[1] = d[2] = d[3] = d[4] = 0.0;
    return;
  }
  const double t2 = tau * tau, t3 = t2 * tau, t4 = t3 * tau, t5 = t4 * tau;
  d[0] = 10.0 * t3 - 15.0 * t4 + 6.0 * t5;
  d[1] = 30.0 * t2 - 60.0 * t3 + 30.0 * t4;
  d[2] = 60.0 * tau - 180.0 * t2 + 120.0 * t3;
  d[3] = 60.0 - 360.0 * tau + 360.0 * t2;
  d[4] = -360.0 + 720.0 * tau;
}

void MinimumSnap(double tau, double d[5]) {
  if (tau <= 0.0 || tau >= 1.0) {
    d[0] = tau <= 0.0 ? 0.0 : 1.0;
    d[1] = d[2] = d[3] = d[4] = 0.0;
    return;
  }
  const double t2 = tau * tau, t3 = t2 * tau, t4 = t3 * tau, t5 = t4 * tau, t6 = t5 * tau, t7 = t6 * tau;
  d[0] = 35.0 * t4 - 84.0 * t5 + 70.0 * t6 - 20.0 * t7;
  d[1] = 140.0 * t3 - 420.0 * t4 + 420.0 * t5 - 140.0 * t6;
  d[2] = 420.0 * t2 - 1680.0 * t3 + 2100.0 * t4 - 840.0 * t5;
  d[3] = 840.0 * tau - 5040.0 * t2 + 8400.0 * t3 - 4200.0 * t4;
  d[4] = 840.0 - 10080.0 * tau + 25200.0 * t2 - 16800.0 * t3;
}

void RestToRestProfile(LegProfile profile, double tau, double d[5]) {
  if (profile == LegProfile::kMinimumSnap) {
    MinimumSnap(tau, d);
  } else {
    MinimumJerk(tau, d);
  }
}

HoverReference::HoverReference(const Eigen::Vector3d& position, double yaw) {
  sample_.position = position;
  sample_.yaw = yaw;
}

ReferenceSample HoverReference::Evaluate(double) const { return sample_; }

std::string HoverReference::Describe() const {
  std::ostringstream s;
  s << "hover at NED [" << sample_.position.transpose() << "] m, yaw " << sample_.yaw << " rad";
  return s.str();
}

WaypointReference::WaypointReference(std::vector<Waypoint> waypoints, LegProfile profile)
    : waypoints_(std::move(waypoints)), profile_(profile) {
  if (waypoints_.empty()) throw InputError("waypoint reference: needs at least one waypoint");
  for (size_t i = 1; i < waypoints_.size(); ++i) {
    if (!(waypoints_[i].time_s > waypoints_[i - 1].time_s)) {
      throw InputError("waypoint reference: waypoint " + std::to_string(i) +
                       " time must be later than the previous waypoint's");
    }
    // Unwrap: turn the short way from the previous heading.
    waypoints_[i].yaw = waypoints_[i - 1].yaw + WrapAngle(waypoints_[i].yaw - waypoints_[i - 1].yaw);
  }
}

ReferenceSample WaypointReference::Evaluate(double t) const {
  ReferenceSample r;
  if (t <= waypoints_.front().time_s) {
    r.position = waypoints_.front().position;
    r.yaw = waypoints_.front().yaw;
    return r;
  }
  if (t >= waypoints_.back().time_s) {
    r.position = waypoints_.back().position;
    r.yaw = waypoints_.back().yaw;
    return r;
  }
  size_t k = 0;
  while (!(t < waypoints_[k + 1].time_s)) ++k;
  const Waypoint& a = waypoints_[k];
  const Waypoint& b = waypoints_[k + 1];
  const double duration = b.time_s - a.time_s;
  double s[5];
  RestToRestProfile(profile_, (t - a.time_s) / duration, s);
  const Eigen::Vector3d delta = b.position - a.position;
  const double dyaw = b.yaw - a.yaw;
  const double inv = 1.0 / duration, inv2 = inv * inv, inv3 = inv2 * inv, inv4 = inv3 * inv;
  r.position = a.position + s[0] * delta;
  r.velocity = s[1] * inv * delta;
  r.acceleration = s[2] * inv2 * delta;
  r.jerk = s[3] * inv3 * delta;
  r.snap = s[4] * inv4 * delta;
  r.yaw = a.yaw + s[0] * dyaw;
  r.yaw_rate = s[1] * inv * dyaw;
  r.yaw_acceleration = s[2] * inv2 * dyaw;
  r.yaw_jerk = s[3] * inv3 * dyaw;
  return r;
}

std::string WaypointReference::Describe() const {
  return std::to_string(waypoints_.size()) + " waypoints joined by minimum-jerk segments";
}

namespace {

std::vector<WaypointReference::Waypoint> SquareCorners(const SquareReference::Options& o) {
  const double down = -o.altitude_m;
  const Eigen::Vector3d corners[5] = {{0.0, 0.0, down},
                                      {o.side_m, 0.0, down},
                                      {o.side_m, o.side_m, down},
                                      {0.0, o.side_m, down},
                                      {0.0, 0.0, down}};
  std::vector<WaypointReference::Waypoint> points;
  for (int k = 0; k < 5; ++k) points.push_back({o.start_s + k * o.leg_duration_s, corners[k], 0.0});
  return points;
}

}  // namespace

SquareReference::SquareReference(const Options& options)
    : options_(options), path_(SquareCorners(options), options.profile) {
  if (!(options.side_m > 0.0) || !(options.leg_duration_s > 0.0) || !(options.heading_blend_s >= 0.0) ||
      !(options.heading_blend_s < options.leg_duration_s) || !(options.start_s >= 0.0)) {
    throw InputError("square reference: need side_m > 0, leg_duration_s > 0, start_s >= 0 and "
                     "0 <= heading_blend_s < leg_duration_s");
  }
}

ReferenceSample SquareReference::Evaluate(double t) const {
  ReferenceSample r = path_.Evaluate(t);
  // Heading of leg k (0..3) is k * pi / 2, unwrapped, held after the last leg.  The turn
  // onto leg k is centred on its start corner.
  r.yaw = r.yaw_rate = r.yaw_acceleration = r.yaw_jerk = 0.0;
  const double blend = options_.heading_blend_s;
  for (int k = 1; k < 4; ++k) {
    const double corner = options_.start_s + k * options_.leg_duration_s;
    if (blend <= 0.0) {
      if (t >= corner) r.yaw += 0.5 * M_PI;
      continue;
    }
    double s[5];
    RestToRestProfile(options_.profile, (t - (corner - 0.5 * blend)) / blend, s);
    r.yaw += 0.5 * M_PI * s[0];
    r.yaw_rate += 0.5 * M_PI * s[1] / blend;
    r.yaw_acceleration += 0.5 * M_PI * s[2] / (blend * blend);
    r.yaw_jerk += 0.5 * M_PI * s[3] / (blend * blend * blend);
  }
  return r;
}

std::string SquareReference::Describe() const {
  std::ostringstream s;
  s << (options_.profile == LegProfile::kMinimumSnap ? "minimum-snap " : "minimum-jerk ") << "square, side "
    << options_.side_m << " m at " << options_.altitude_m << " m altitude, legs of "
    << options_.leg_duration_s << " s from t = " << options_.start_s << " s, heading blend "
    << options_.heading_blend_s << " s";
  return s.str();
}

SpiralReference::SpiralReference(const Options& options) : options_(options) {
  if (!(options.radius_m > 0.0) || !(options.period_s > 0.0)) {
    throw InputError("spiral reference: need radius_m > 0 and period_s > 0");
  }
}

ReferenceSample SpiralReference::Evaluate(double t) const {
  const double w = 2.0 * M_PI / options_.period_s;
  const double R = options_.radius_m;
  const double s = std::sin(w * t), c = std::cos(w * t);
  const double w2 = w * w, w3 = w2 * w, w4 = w3 * w;
  ReferenceSample r;
  r.position = {R * s, R * (1.0 - c), -options_.start_altitude_m + options_.descent_rate_mps * t};
  r.velocity = {R * w * c, R * w * s, options_.descent_rate_mps};
  r.acceleration = {-R * w2 * s, R * w2 * c, 0.0};
  r.jerk = {-R * w3 * c, -R * w3 * s, 0.0};
  r.snap = {R * w4 * s, -R * w4 * c, 0.0};
  r.yaw = options_.yaw_rad;
  return r;
}

std::string SpiralReference::Describe() const {
  std::ostringstream s;
  s << "descending spiral, radius " << options_.radius_m << " m, period " << options_.period_s
    << " s, from " << options_.start_altitude_m << " m descending at " << options_.descent_rate_mps
    << " m/s, yaw " << options_.yaw_rad << " rad";
  return s.str();
}

}  // namespace heli
