#include "runtime/estimation/sensors.h"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <sstream>

#include "flight/angles.h"
#include "generated/ins_ekf/quaternion_from_euler.h"
#include "runtime/common/errors.h"

namespace heli {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Noise sources, one stream each (the second word of the stream's seed).
enum Source : std::uint64_t {
  kGyroNoise = 1,
  kGyroWalk,
  kAccelNoise,
  kAccelWalk,
  kGnssPosition,
  kGnssVelocity,
  kBaroNoise,
  kHeadingNoise,
  kGnssCorrelated,  // appended: the other streams keep their seeds
};

// Body-to-NED rotation of the plant's Z-Y-X Euler angles.
Eigen::Matrix3d BodyToNed(const StateVector& x) {
  Eigen::Vector3d euler(x(plant::state::kRoll), x(plant::state::kPitch), x(plant::state::kYaw));
  const Eigen::Vector4d q = gen::ins_ekf::QuaternionFromEuler(euler);
  return Eigen::Quaterniond(q(0), q(1), q(2), q(3)).toRotationMatrix();
}

}  // namespace

double TimeOfValidity(const Measurement& measurement) {
  return std::visit([](const auto& m) { return m.time_s; }, measurement);
}

Eigen::Vector3d SpecificForce(const StateVector& x, const StateVector& x_dot, double gravity_mps2) {
  const Eigen::Vector3d acceleration = x_dot.segment<3>(plant::state::kVNorth);
  return BodyToNed(x).transpose() * (acceleration - Eigen::Vector3d(0.0, 0.0, gravity_mps2));
}

bool SensorSuite::Clock::Due(double t, const char* key) {
  if (!started) {
    started = true;
    start_s = t;
    count = 1;
    return true;
  }
  const double tol = SampleTimeTolerance(t);
  if (t + tol < start_s + static_cast<double>(count) / rate_hz) return false;
  ++count;
  if (t + tol >= start_s + static_cast<double>(count) / rate_hz) {
    std::ostringstream s;
    s << "sensors." << key << ".rate_hz = " << rate_hz
      << " Hz is faster than the sensors are sampled (a sample was missed at t = " << t
      << " s); sample at least as often as the fastest sensor";
    throw InputError(s.str());
  }
  return true;
}

SensorSuite::Stream::Stream(std::uint64_t seed, std::uint64_t source) {
  std::seed_seq sequence{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(source)};
  engine.seed(sequence);
}

Eigen::Vector3d SensorSuite::Stream::Next3() {
  const double a = Next();
  const double b = Next();
  const double c = Next();
  return {a, b, c};
}

SensorSuite::SensorSuite(const SensorOptions& options, double gravity_mps2)
    : options_(options),
      gravity_mps2_(gravity_mps2),
      gyro_noise_(options.seed, kGyroNoise),
      gyro_walk_noise_(options.seed, kGyroWalk),
      accel_noise_(options.seed, kAccelNoise),
      accel_walk_noise_(options.seed, kAccelWalk),
      gnss_position_noise_(options.seed, kGnssPosition),
      gnss_velocity_noise_(options.seed, kGnssVelocity),
      baro_noise_(options.seed, kBaroNoise),
      heading_noise_(options.seed, kHeadingNoise),
      gnss_correlated_noise_(options.seed, kGnssCorrelated) {
  ValidateSensorOptions(options_);
  if (!std::isfinite(gravity_mps2)) throw InputError("sensor suite: gravity must be finite");
  imu_clock_.rate_hz = options_.imu.rate_hz;
  gnss_clock_.rate_hz = options_.gnss.rate_hz;
  baro_clock_.rate_hz = options_.baro.rate_hz;
  heading_clock_.rate_hz = options_.heading.rate_hz;
  if (options_.gnss.enabled) {
    pending_gnss_.reserve(static_cast<size_t>(std::ceil(options_.gnss.latency_s * options_.gnss.rate_hz)) + 2);
  }
}

void SensorSuite::Sample(double t, const StateVector& x, const StateVector& x_dot, std::vector<Measurement>* out) {
  if (!std::isfinite(t) || (have_time_ && !(t > last_time_s_))) {
    throw InputError("sensor suite: Sample times must be finite and increase (t = " + std::to_string(t) + " s after " +
                     std::to_string(last_time_s_) + " s)");
  }
  have_time_ = true;
  last_time_s_ = t;
  last_specific_force_ = SpecificForce(x, x_dot, gravity_mps2_);

  const ImuOptions& imu = options_.imu;
  if (imu.enabled && imu_clock_.Due(t, "imu")) {
    if (have_imu_) {
      const double dt = t - last_imu_s_;
      gyro_walk_ += imu.gyro_bias_random_walk_rad_s2_sqrt_hz * std::sqrt(dt) * gyro_walk_noise_.Next3();
      accel_walk_ += imu.accel_bias_random_walk_mps3_sqrt_hz * std::sqrt(dt) * accel_walk_noise_.Next3();
    }
    last_imu_s_ = t;
    const double root_rate = std::sqrt(imu.rate_hz);
    const Eigen::Vector3d rates = x.segment<3>(plant::state::kRollRate);
    ImuMeasurement m;
    m.time_s = t;
    m.gyro_rad_s = (Eigen::Vector3d::Ones() + imu.gyro_scale_factor_error).cwiseProduct(rates) + gyro_bias_rad_s() +
                   imu.gyro_noise_density_rad_s_sqrt_hz * root_rate * gyro_noise_.Next3();
    m.accel_mps2 = (Eigen::Vector3d::Ones() + imu.accel_scale_factor_error).cwiseProduct(last_specific_force_) +
                   accel_bias_mps2() + imu.accel_noise_density_mps2_sqrt_hz * root_rate * accel_noise_.Next3();
    const SensorFaultOptions& faults = options_.faults;
    if (imu_dropped_ < faults.imu_dropout_samples && t + SampleTimeTolerance(t) >= faults.imu_dropout_start_s) {
      ++imu_dropped_;  // never delivered
    } else {
      if (imu_corrupted_ < faults.imu_not_finite_samples &&
          t + SampleTimeTolerance(t) >= faults.imu_not_finite_start_s) {
        ++imu_corrupted_;
        m.gyro_rad_s.setConstant(kNaN);
        m.accel_mps2.setConstant(std::numeric_limits<double>::infinity());
      }
      last_imu_ = m;
      have_imu_ = true;
      out->push_back(m);
    }
  }

  const BaroOptions& baro = options_.baro;
  if (baro.enabled && baro_clock_.Due(t, "baro")) {
    BaroMeasurement m;
    m.time_s = t;
    m.altitude_m = -x(plant::state::kDown) + baro.bias_m + baro.noise_std_m * baro_noise_.Next();
    last_baro_ = m;
    have_baro_ = true;
    out->push_back(m);
  }

  const HeadingOptions& heading = options_.heading;
  if (heading.enabled && heading_clock_.Due(t, "heading")) {
    HeadingMeasurement m;
    m.time_s = t;
    m.heading_rad = WrapAngle(x(plant::state::kYaw) + heading.bias_rad + heading.noise_std_rad * heading_noise_.Next());
    last_heading_ = m;
    have_heading_ = true;
    out->push_back(m);
  }

  const GnssOptions& gnss = options_.gnss;
  if (gnss.enabled) {
    if (gnss_clock_.Due(t, "gnss")) {
      const Eigen::Vector3d position_std(gnss.position_std_horizontal_m, gnss.position_std_horizontal_m,
                                         gnss.position_std_vertical_m);
      const Eigen::Vector3d velocity_std(gnss.velocity_std_horizontal_mps, gnss.velocity_std_horizontal_mps,
                                         gnss.velocity_std_vertical_mps);
      GnssMeasurement m;
      m.time_s = t;
      m.position_ned_m = x.segment<3>(plant::state::kNorth) + position_std.cwiseProduct(gnss_position_noise_.Next3());
      if (gnss.correlated()) {
        AdvanceGnssCorrelatedError(t);
        m.position_ned_m += gnss_correlated_error_;
      }
      m.velocity_ned_mps =
          x.segment<3>(plant::state::kVNorth) + velocity_std.cwiseProduct(gnss_velocity_noise_.Next3());
      const SensorFaultOptions& faults = options_.faults;
      const double tol = SampleTimeTolerance(t);
      auto in = [&](double start_s, double duration_s) {
        return duration_s > 0.0 && t + tol >= start_s && t + tol < start_s + duration_s;
      };
      if (in(faults.gnss_jump_start_s, faults.gnss_jump_duration_s)) m.position_ned_m += faults.gnss_jump_m;
      if (gnss_corrupted_ < faults.gnss_not_finite_fixes && t + tol >= faults.gnss_not_finite_start_s) {
        ++gnss_corrupted_;
        m.position_ned_m.setConstant(kNaN);
        m.velocity_ned_mps.setConstant(std::numeric_limits<double>::infinity());
      }
      if (!in(faults.gnss_outage_start_s, faults.gnss_outage_duration_s)) pending_gnss_.push_back(m);
    }
    size_t delivered = 0;
    while (delivered < pending_gnss_.size() &&
           t + SampleTimeTolerance(t) >= pending_gnss_[delivered].time_s + gnss.latency_s) {
      GnssMeasurement& m = pending_gnss_[delivered++];
      m.delivery_time_s = t;
      last_gnss_ = m;
      have_gnss_ = true;
      out->push_back(m);
    }
    pending_gnss_.erase(pending_gnss_.begin(), pending_gnss_.begin() + static_cast<long>(delivered));
  }
}

void SensorSuite::AdvanceGnssCorrelatedError(double t) {
  const GnssOptions& gnss = options_.gnss;
  const Eigen::Vector3d w = gnss_correlated_noise_.Next3();
  if (!have_gnss_fix_) {
    have_gnss_fix_ = true;  // the first fix sets the local origin: no error yet
  } else {
    const double dt = t - last_gnss_fix_s_;
    const double sigma[3] = {gnss.correlated_position_std_horizontal_m, gnss.correlated_position_std_horizontal_m,
                             gnss.correlated_position_std_vertical_m};
    const double tau[3] = {gnss.correlation_time_horizontal_s, gnss.correlation_time_horizontal_s,
                           gnss.correlation_time_vertical_s};
    for (int i = 0; i < 3; ++i) {
      if (!(sigma[i] > 0.0)) continue;
      const double phi = std::exp(-dt / tau[i]);
      gnss_correlated_error_(i) = phi * gnss_correlated_error_(i) + sigma[i] * std::sqrt(1.0 - phi * phi) * w(i);
    }
  }
  last_gnss_fix_s_ = t;
}

std::vector<LogChannel> SensorSuite::LogColumns() const {
  std::vector<LogChannel> columns;
  if (options_.imu.enabled) {
    for (const char* name : {"gyro_x", "gyro_y", "gyro_z"}) columns.push_back({name, "rad/s"});
    for (const char* name : {"accel_x", "accel_y", "accel_z"}) columns.push_back({name, "m/s^2"});
  }
  if (options_.gnss.enabled) {
    for (const char* name : {"gnss_north", "gnss_east", "gnss_down"}) columns.push_back({name, "m"});
    for (const char* name : {"gnss_v_north", "gnss_v_east", "gnss_v_down"}) columns.push_back({name, "m/s"});
    columns.push_back({"gnss_time", "s"});  // the fix's time of validity: what a replay needs to fuse it
  }
  if (options_.baro.enabled) columns.push_back({"baro_altitude", "m"});
  if (options_.heading.enabled) columns.push_back({"heading", "rad"});
  for (const char* name : {"specific_force_x", "specific_force_y", "specific_force_z"}) {
    columns.push_back({name, "m/s^2"});
  }
  return columns;
}

void SensorSuite::LogValues(double* values) const {
  int k = 0;
  auto put3 = [&](bool have, const Eigen::Vector3d& v) {
    for (int i = 0; i < 3; ++i) values[k++] = have ? v(i) : kNaN;
  };
  if (options_.imu.enabled) {
    put3(have_imu_, last_imu_.gyro_rad_s);
    put3(have_imu_, last_imu_.accel_mps2);
  }
  if (options_.gnss.enabled) {
    put3(have_gnss_, last_gnss_.position_ned_m);
    put3(have_gnss_, last_gnss_.velocity_ned_mps);
    values[k++] = have_gnss_ ? last_gnss_.time_s : kNaN;
  }
  if (options_.baro.enabled) values[k++] = have_baro_ ? last_baro_.altitude_m : kNaN;
  if (options_.heading.enabled) values[k++] = have_heading_ ? last_heading_.heading_rad : kNaN;
  put3(have_time_, last_specific_force_);
}

}  // namespace heli
