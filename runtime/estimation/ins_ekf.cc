#include "runtime/estimation/ins_ekf.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <sstream>

#include "generated/ins_ekf/baro_altitude.h"
#include "generated/ins_ekf/euler_angles.h"
#include "generated/ins_ekf/gnss_position.h"
#include "generated/ins_ekf/gnss_velocity.h"
#include "generated/ins_ekf/heading.h"
#include "generated/ins_ekf/predict.h"
#include "generated/ins_ekf/propagate_covariance.h"
#include "generated/ins_ekf/quaternion_from_euler.h"
#include "runtime/common/angles.h"
#include "runtime/common/errors.h"

namespace heli {
namespace {

namespace es = ekf::error_state;
namespace st = ekf::state;

using NoiseVector = Eigen::Matrix<double, kEkfNoise, 1>;

void Require(bool ok, const char* field, const char* what, double value) {
  if (ok) return;
  std::ostringstream s;
  s << "estimator options: " << field << ": " << what << ", got " << value;
  throw InputError(s.str());
}
#define HELI_REQUIRE_POSITIVE(o, field) Require(std::isfinite(o.field) && o.field > 0.0, #field, "must be > 0", o.field)
#define HELI_REQUIRE_NON_NEGATIVE(o, field) \
  Require(std::isfinite(o.field) && o.field >= 0.0, #field, "must be >= 0", o.field)

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v(2), v(1), v(2), 0.0, -v(0), -v(1), v(0), 0.0;
  return m;
}

// exp(d_theta) (x) q, renormalised: the attitude correction in NED axes.
Eigen::Vector4d RotateGlobally(const Eigen::Vector4d& q, const Eigen::Vector3d& d_theta) {
  const double angle = d_theta.norm();
  const Eigen::Quaterniond correction =
      angle > 0.0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, d_theta / angle)) : Eigen::Quaterniond::Identity();
  Eigen::Quaterniond result = correction * Eigen::Quaterniond(q(0), q(1), q(2), q(3));
  result.normalize();
  return {result.w(), result.x(), result.y(), result.z()};
}

void NormaliseQuaternion(EkfStateVector* x) {
  const double norm = x->segment<4>(st::kQW).norm();
  x->segment<4>(st::kQW) /= norm;
}

// P <- (P + P^T) / 2, in place.
void Symmetrise(EkfCovariance* P) {
  for (int j = 0; j < kEkfErrorStates; ++j) {
    for (int i = 0; i < j; ++i) {
      const double mean = 0.5 * ((*P)(i, j) + (*P)(j, i));
      (*P)(i, j) = (*P)(j, i) = mean;
    }
  }
}

}  // namespace

void ValidateEstimatorOptions(const InsEkfOptions& o) {
  HELI_REQUIRE_NON_NEGATIVE(o, gravity_mps2);
  HELI_REQUIRE_NON_NEGATIVE(o, gyro_noise_density_rad_s_sqrt_hz);
  HELI_REQUIRE_NON_NEGATIVE(o, accel_noise_density_mps2_sqrt_hz);
  HELI_REQUIRE_NON_NEGATIVE(o, gyro_bias_random_walk_rad_s2_sqrt_hz);
  HELI_REQUIRE_NON_NEGATIVE(o, accel_bias_random_walk_mps3_sqrt_hz);
  HELI_REQUIRE_NON_NEGATIVE(o, baro_bias_random_walk_m_sqrt_s);
  HELI_REQUIRE_POSITIVE(o, gnss_position_std_horizontal_m);
  HELI_REQUIRE_POSITIVE(o, gnss_position_std_vertical_m);
  HELI_REQUIRE_POSITIVE(o, gnss_velocity_std_horizontal_mps);
  HELI_REQUIRE_POSITIVE(o, gnss_velocity_std_vertical_mps);
  HELI_REQUIRE_POSITIVE(o, baro_std_m);
  HELI_REQUIRE_POSITIVE(o, heading_std_rad);
  HELI_REQUIRE_POSITIVE(o, initial_tilt_std_rad);
  Require(std::isfinite(o.initial_yaw_rad), "initial_yaw_rad", "must be finite", o.initial_yaw_rad);
  HELI_REQUIRE_POSITIVE(o, initial_yaw_std_rad);
  HELI_REQUIRE_POSITIVE(o, initial_gyro_bias_std_rad_s);
  HELI_REQUIRE_POSITIVE(o, initial_accel_bias_std_mps2);
  HELI_REQUIRE_POSITIVE(o, initial_baro_bias_std_m);
  HELI_REQUIRE_POSITIVE(o, gate_gnss_position);
  HELI_REQUIRE_POSITIVE(o, gate_gnss_velocity);
  HELI_REQUIRE_POSITIVE(o, gate_baro);
  HELI_REQUIRE_POSITIVE(o, gate_heading);
  HELI_REQUIRE_POSITIVE(o, max_imu_interval_s);
  Require(o.history_length >= 2 && o.history_length <= 100000, "history_length", "must be in [2, 100000]",
          o.history_length);
}

#undef HELI_REQUIRE_POSITIVE
#undef HELI_REQUIRE_NON_NEGATIVE

InsEkfOptions EstimatorOptionsFor(const SensorOptions& sensors, double gravity_mps2) {
  InsEkfOptions o;
  o.gravity_mps2 = gravity_mps2;
  const ImuOptions& imu = sensors.imu;
  o.gyro_noise_density_rad_s_sqrt_hz = std::max(imu.gyro_noise_density_rad_s_sqrt_hz, 1e-5);
  o.accel_noise_density_mps2_sqrt_hz = std::max(imu.accel_noise_density_mps2_sqrt_hz, 1e-4);
  o.gyro_bias_random_walk_rad_s2_sqrt_hz = imu.gyro_bias_random_walk_rad_s2_sqrt_hz;
  o.accel_bias_random_walk_mps3_sqrt_hz = imu.accel_bias_random_walk_mps3_sqrt_hz;
  const GnssOptions& gnss = sensors.gnss;
  // A fix's whole error, white and correlated, as a receiver reports its accuracy (PX4 EKF2
  // fuses with the receiver's hAcc / vAcc): the filter does not model the correlated part.
  o.gnss_position_std_horizontal_m =
      std::max(std::hypot(gnss.position_std_horizontal_m, gnss.correlated_position_std_horizontal_m), 0.01);
  o.gnss_position_std_vertical_m =
      std::max(std::hypot(gnss.position_std_vertical_m, gnss.correlated_position_std_vertical_m), 0.01);
  o.gnss_velocity_std_horizontal_mps = std::max(gnss.velocity_std_horizontal_mps, 0.01);
  o.gnss_velocity_std_vertical_mps = std::max(gnss.velocity_std_vertical_mps, 0.01);
  o.baro_std_m = std::max(sensors.baro.noise_std_m, 0.01);
  o.heading_std_rad = std::max(sensors.heading.noise_std_rad, 0.001);
  return o;
}

const char* AidingName(AidingKind kind) {
  switch (kind) {
    case AidingKind::kGnssPosition: return "gnss_position";
    case AidingKind::kGnssVelocity: return "gnss_velocity";
    case AidingKind::kBaroAltitude: return "baro_altitude";
    case AidingKind::kHeading: return "heading";
  }
  return "?";
}

const char* UpdateStatusName(UpdateStatus status) {
  switch (status) {
    case UpdateStatus::kAccepted: return "accepted";
    case UpdateStatus::kRejectedByGate: return "rejected_by_gate";
    case UpdateStatus::kRejectedInvalid: return "rejected_invalid";
    case UpdateStatus::kRejectedTooOld: return "rejected_too_old";
    case UpdateStatus::kNotInitialized: return "not_initialized";
  }
  return "?";
}

StateVector EstimatedPlantState(const InsEkfEstimate& e, const StateVector& unestimated) {
  StateVector x = unestimated;
  x.segment<3>(plant::state::kNorth) = e.position_ned_m;
  x.segment<3>(plant::state::kVNorth) = e.velocity_ned_mps;
  x.segment<3>(plant::state::kRoll) = e.euler_rad;
  x.segment<3>(plant::state::kRollRate) = e.body_rate_rad_s;
  return x;
}

EkfCovariance InitialCovariance(const InsEkfOptions& o, const Eigen::Vector3d& position_std_m,
                                const Eigen::Vector3d& velocity_std_mps, double tilt_std_rad, double yaw_std_rad) {
  Eigen::Matrix<double, kEkfErrorStates, 1> sigma;
  sigma << position_std_m, velocity_std_mps, tilt_std_rad, tilt_std_rad, yaw_std_rad,
      Eigen::Vector3d::Constant(o.initial_gyro_bias_std_rad_s),
      Eigen::Vector3d::Constant(o.initial_accel_bias_std_mps2), o.initial_baro_bias_std_m;
  return sigma.cwiseAbs2().asDiagonal();
}

Eigen::Matrix3d InsEkf::AttitudeResetJacobian(const Eigen::Vector3d& d_theta) {
  // The true attitude exp(e) (x) q is exp(e') (x) exp(d_theta) (x) q after the
  // correction, so exp(e') = exp(e) exp(-d_theta) and, by Baker-Campbell-Hausdorff,
  // e' = e - d_theta + (d_theta x e) / 2 + O(|.|^2): de'/de = I + [d_theta / 2]x.
  return Eigen::Matrix3d::Identity() + Skew(0.5 * d_theta);
}

InsEkf::InsEkf(const InsEkfOptions& options) : options_(options) {
  ValidateEstimatorOptions(options_);
  parameters_(0) = options_.gravity_mps2;
  history_.resize(static_cast<size_t>(options_.history_length));
}

InsEkf::Step& InsEkf::PushStep() {
  if (count_ < static_cast<int>(history_.size())) {
    ++count_;
  } else {
    first_ = (first_ + 1) % history_.size();
  }
  Step& step = At(count_ - 1);
  step.num_aiding = 0;
  step.has_imu = false;
  step.dt = 0.0;
  return step;
}

void InsEkf::Initialize(const InsEkfInitialState& initial) {
  const EkfCovariance& P = initial.covariance;
  const bool finite = std::isfinite(initial.time_s) && initial.position_ned_m.allFinite() &&
                      initial.velocity_ned_mps.allFinite() && initial.euler_rad.allFinite() &&
                      initial.gyro_bias_rad_s.allFinite() && initial.accel_bias_mps2.allFinite() &&
                      std::isfinite(initial.baro_bias_m) && P.allFinite();
  if (!finite) throw InputError("estimator initial state: every value must be finite");
  if (!(P - P.transpose()).isZero(1e-12 * P.cwiseAbs().maxCoeff()) || P.llt().info() != Eigen::Success) {
    throw InputError("estimator initial state: the covariance must be symmetric positive definite");
  }
  first_ = 0;
  count_ = 0;
  Step& step = PushStep();
  step.time_s = initial.time_s;
  step.x << initial.position_ned_m, initial.velocity_ned_mps, ekf::QuaternionFromEuler(initial.euler_rad),
      initial.gyro_bias_rad_s, initial.accel_bias_mps2, initial.baro_bias_m;
  step.P = P;
  initialized_ = true;
}

const EkfStateVector& InsEkf::state() const { return At(count_ - 1).x; }
const EkfCovariance& InsEkf::covariance() const { return At(count_ - 1).P; }
double InsEkf::time_s() const { return count_ > 0 ? At(count_ - 1).time_s : 0.0; }

void InsEkf::Process(const Measurement& measurement, std::vector<InnovationReport>* reports) {
  if (const auto* imu = std::get_if<ImuMeasurement>(&measurement)) {
    ProcessImu(*imu);
  } else if (const auto* gnss = std::get_if<GnssMeasurement>(&measurement)) {
    if (!initialized_) {
      InitializeFromFix(*gnss, reports);
      return;
    }
    const std::array<std::pair<AidingKind, Eigen::Vector3d>, 2> items = {
        {{AidingKind::kGnssPosition, gnss->position_ned_m}, {AidingKind::kGnssVelocity, gnss->velocity_ned_mps}}};
    ProcessAiding(gnss->time_s, items.data(), 2, reports);
  } else if (const auto* baro = std::get_if<BaroMeasurement>(&measurement)) {
    const std::pair<AidingKind, Eigen::Vector3d> item = {AidingKind::kBaroAltitude,
                                                         Eigen::Vector3d(baro->altitude_m, 0.0, 0.0)};
    ProcessAiding(baro->time_s, &item, 1, reports);
  } else if (const auto* heading = std::get_if<HeadingMeasurement>(&measurement)) {
    if (!initialized_ && std::isfinite(heading->heading_rad)) {
      have_heading_ = true;
      latest_heading_rad_ = heading->heading_rad;
    }
    const std::pair<AidingKind, Eigen::Vector3d> item = {AidingKind::kHeading,
                                                         Eigen::Vector3d(heading->heading_rad, 0.0, 0.0)};
    ProcessAiding(heading->time_s, &item, 1, reports);
  }
}

void InsEkf::ProcessImu(const ImuMeasurement& imu) {
  if (!std::isfinite(imu.time_s)) throw InputError("estimator: IMU sample time is not finite");
  if (count_ > 0) {
    Step& last = At(count_ - 1);
    const double dt = imu.time_s - last.time_s;
    if (std::abs(dt) <= SampleTimeTolerance(imu.time_s)) {
      // The sample of the current instant (e.g. the one at the initial time).
      last.imu = imu;
      last.has_imu = true;
      return;
    }
    if (dt < 0.0) {
      throw InputError("estimator: IMU sample at t = " + std::to_string(imu.time_s) +
                       " s is older than the filter's time " + std::to_string(last.time_s) + " s");
    }
    if (dt > options_.max_imu_interval_s) {
      if (initialized_) {
        throw InputError("estimator: IMU gap of " + std::to_string(dt) + " s at t = " + std::to_string(imu.time_s) +
                         " s is longer than max_imu_interval_s = " + std::to_string(options_.max_imu_interval_s));
      }
      count_ = 0;  // before initialisation: forget the samples before the gap
    }
  }
  if (count_ == 0) {
    Step& step = PushStep();
    step.time_s = imu.time_s;
    step.imu = imu;
    step.has_imu = true;
    return;
  }
  // PushStep drops the oldest step when the history is full, never the latest.
  const Step& previous = At(count_ - 1);
  Step& step = PushStep();
  step.time_s = imu.time_s;
  step.imu = imu;
  step.has_imu = true;
  step.dt = imu.time_s - previous.time_s;
  // The input over the step: the mean of the samples that bound it (the new one alone
  // when the step starts at an initialisation without a sample).
  const ImuMeasurement& start = previous.has_imu ? previous.imu : imu;
  step.input << 0.5 * (start.gyro_rad_s + imu.gyro_rad_s), 0.5 * (start.accel_mps2 + imu.accel_mps2);
  if (initialized_) PredictStep(previous, &step);
}

void InsEkf::PredictStep(const Step& from, Step* to) const {
  EkfStateVector x_next;
  Eigen::Matrix<double, kEkfErrorStates, kEkfErrorStates> F;
  Eigen::Matrix<double, kEkfErrorStates, kEkfNoise> G;
  ekf::Predict<double>(from.x, to->input, to->dt, parameters_, &x_next, &F, &G);
  NormaliseQuaternion(&x_next);
  // Per-step noise variances: the white noise of the mean IMU sample (density^2 / dt, so
  // that the angle and velocity increments have density^2 dt) and the bias random walks.
  const double dt = to->dt;
  NoiseVector q;
  q << Eigen::Vector3d::Constant(options_.gyro_noise_density_rad_s_sqrt_hz * options_.gyro_noise_density_rad_s_sqrt_hz /
                                 dt),
      Eigen::Vector3d::Constant(options_.accel_noise_density_mps2_sqrt_hz * options_.accel_noise_density_mps2_sqrt_hz /
                                dt),
      Eigen::Vector3d::Constant(options_.gyro_bias_random_walk_rad_s2_sqrt_hz *
                                options_.gyro_bias_random_walk_rad_s2_sqrt_hz * dt),
      Eigen::Vector3d::Constant(options_.accel_bias_random_walk_mps3_sqrt_hz *
                                options_.accel_bias_random_walk_mps3_sqrt_hz * dt),
      options_.baro_bias_random_walk_m_sqrt_s * options_.baro_bias_random_walk_m_sqrt_s * dt;
  to->x = x_next;
  // F P F^T + G Q G^T with the sparsity of F and G (generated), about a third of the
  // dense products' cost.
  using Flat256 = Eigen::Matrix<double, kEkfErrorStates * kEkfErrorStates, 1>;
  using FlatG = Eigen::Matrix<double, kEkfErrorStates * kEkfNoise, 1>;
  // Symmetric by construction: both triangles are written from the same terms.
  to->P = ekf::PropagateCovariance<double>(Eigen::Map<const Flat256>(F.data()), Eigen::Map<const FlatG>(G.data()),
                                           Eigen::Map<const Flat256>(from.P.data()), q);
  Check(*to, "prediction");
}

int InsEkf::StepAt(double time_s) const {
  const double tol = SampleTimeTolerance(time_s);
  for (int i = count_ - 1; i >= 0; --i) {
    if (At(i).time_s <= time_s + tol) return i;
  }
  return -1;
}

void InsEkf::ProcessAiding(double time_s, const std::pair<AidingKind, Eigen::Vector3d>* items, int n,
                           std::vector<InnovationReport>* reports) {
  auto report_all = [&](UpdateStatus status) {
    if (reports == nullptr) return;
    for (int k = 0; k < n; ++k) {
      InnovationReport r;
      r.kind = items[k].first;
      r.time_s = time_s;
      r.status = status;
      reports->push_back(r);
    }
  };
  if (!initialized_) {
    report_all(UpdateStatus::kNotInitialized);
    return;
  }
  if (!std::isfinite(time_s)) {
    report_all(UpdateStatus::kRejectedInvalid);
    return;
  }
  const double now = At(count_ - 1).time_s;
  if (time_s > now + SampleTimeTolerance(now)) {
    std::ostringstream s;
    s << "estimator: " << AidingName(items[0].first) << " measurement valid at t = " << time_s
      << " s is ahead of the latest IMU sample (t = " << now << " s); process the IMU sample first";
    throw InputError(s.str());
  }
  const int index = StepAt(time_s);
  if (index < 0) {
    report_all(UpdateStatus::kRejectedTooOld);
    return;
  }
  Step& step = At(index);
  bool changed = false;
  for (int k = 0; k < n; ++k) {
    const InnovationReport r = Update(&step, items[k].first, items[k].second, false);
    if (reports != nullptr) {
      reports->push_back(r);
      reports->back().time_s = time_s;
    }
    if (r.status != UpdateStatus::kAccepted) continue;
    changed = true;
    if (step.num_aiding == kMaxAidingPerStep) {
      throw InputError("estimator: more than " + std::to_string(kMaxAidingPerStep) +
                       " measurements valid at one IMU step (t = " + std::to_string(step.time_s) + " s)");
    }
    step.aiding[step.num_aiding++] = {items[k].first, items[k].second};
  }
  if (changed) Replay(index);
}

void InsEkf::Replay(int from) {
  for (int i = from + 1; i < count_; ++i) {
    Step& step = At(i);
    PredictStep(At(i - 1), &step);
    for (int k = 0; k < step.num_aiding; ++k) Update(&step, step.aiding[k].kind, step.aiding[k].value, true);
  }
}

void InsEkf::InitializeFromFix(const GnssMeasurement& fix, std::vector<InnovationReport>* reports) {
  const int index = count_ > 0 && std::isfinite(fix.time_s) ? StepAt(fix.time_s) : -1;
  const bool usable = index >= 0 && At(index).has_imu && fix.position_ned_m.allFinite() &&
                      fix.velocity_ned_mps.allFinite() && At(index).imu.accel_mps2.allFinite();
  if (!usable) {
    if (reports != nullptr) {
      for (AidingKind kind : {AidingKind::kGnssPosition, AidingKind::kGnssVelocity}) {
        InnovationReport r;
        r.kind = kind;
        r.time_s = fix.time_s;
        r.status = UpdateStatus::kNotInitialized;
        reports->push_back(r);
      }
    }
    return;
  }
  // Forget the samples before the fix; the fix's step becomes the first.
  first_ = (first_ + static_cast<size_t>(index)) % history_.size();
  count_ -= index;
  Step& step = At(0);
  step.num_aiding = 0;
  // Roll and pitch from the accelerometer (gravity alone), yaw from the heading.
  const Eigen::Vector3d f = step.imu.accel_mps2;
  const Eigen::Vector3d euler(std::atan2(-f(1), -f(2)), std::atan2(f(0), std::hypot(f(1), f(2))),
                              have_heading_ ? latest_heading_rad_ : options_.initial_yaw_rad);
  const double yaw_std = have_heading_ ? options_.heading_std_rad : options_.initial_yaw_std_rad;
  const Eigen::Vector3d position_std(options_.gnss_position_std_horizontal_m, options_.gnss_position_std_horizontal_m,
                                     options_.gnss_position_std_vertical_m);
  const Eigen::Vector3d velocity_std(options_.gnss_velocity_std_horizontal_mps,
                                     options_.gnss_velocity_std_horizontal_mps,
                                     options_.gnss_velocity_std_vertical_mps);
  step.x << fix.position_ned_m, fix.velocity_ned_mps, ekf::QuaternionFromEuler(euler), Eigen::Vector3d::Zero(),
      Eigen::Vector3d::Zero(), 0.0;
  step.P = InitialCovariance(options_, position_std, velocity_std, options_.initial_tilt_std_rad, yaw_std);
  initialized_ = true;
  Replay(0);
}

InnovationReport InsEkf::Update(Step* step, AidingKind kind, const Eigen::Vector3d& value, bool force) const {
  const InsEkfOptions& o = options_;
  switch (kind) {
    case AidingKind::kGnssPosition:
    case AidingKind::kGnssVelocity: {
      const bool position = kind == AidingKind::kGnssPosition;
      Eigen::Vector3d h;
      Eigen::Matrix<double, 3, kEkfErrorStates> H;
      if (position) {
        ekf::GnssPosition<double>(step->x, &h, &H);
      } else {
        ekf::GnssVelocity<double>(step->x, &h, &H);
      }
      const Eigen::Vector3d std_dev =
          position ? Eigen::Vector3d(o.gnss_position_std_horizontal_m, o.gnss_position_std_horizontal_m,
                                     o.gnss_position_std_vertical_m)
                   : Eigen::Vector3d(o.gnss_velocity_std_horizontal_mps, o.gnss_velocity_std_horizontal_mps,
                                     o.gnss_velocity_std_vertical_mps);
      return UpdateWith<3>(step, kind, value, value - h, H, std_dev,
                           position ? o.gate_gnss_position : o.gate_gnss_velocity, force);
    }
    case AidingKind::kBaroAltitude:
    case AidingKind::kHeading: {
      const bool baro = kind == AidingKind::kBaroAltitude;
      double h = 0.0;
      Eigen::Matrix<double, 1, kEkfErrorStates> H;
      if (baro) {
        ekf::BaroAltitude<double>(step->x, &h, &H);
      } else {
        ekf::Heading<double>(step->x, &h, &H);
      }
      const double innovation = baro ? value(0) - h : WrapAngle(value(0) - h);
      return UpdateWith<1>(step, kind, value.head<1>(), Eigen::Matrix<double, 1, 1>(innovation), H,
                           Eigen::Matrix<double, 1, 1>(baro ? o.baro_std_m : o.heading_std_rad),
                           baro ? o.gate_baro : o.gate_heading, force);
    }
  }
  throw InputError("estimator: unknown measurement kind");
}

template <int M>
InnovationReport InsEkf::UpdateWith(Step* step, AidingKind kind, const Eigen::Matrix<double, M, 1>& value,
                                    const Eigen::Matrix<double, M, 1>& innovation,
                                    const Eigen::Matrix<double, M, kEkfErrorStates>& H,
                                    const Eigen::Matrix<double, M, 1>& noise_std, double gate, bool force) const {
  using MatrixM = Eigen::Matrix<double, M, M>;
  InnovationReport report;
  report.kind = kind;
  report.time_s = step->time_s;
  report.size = M;
  report.gate = gate;
  if (!value.allFinite()) {
    report.status = UpdateStatus::kRejectedInvalid;
    return report;
  }
  // Products of these small fixed sizes are evaluated coefficient-wise (lazyProduct):
  // Eigen's blocked GEMM path costs more in packing than it saves here.
  const EkfCovariance& P = step->P;
  const Eigen::Matrix<double, kEkfErrorStates, M> PHt = P.lazyProduct(H.transpose());
  const MatrixM R = noise_std.cwiseAbs2().asDiagonal();
  const MatrixM S = H.lazyProduct(PHt) + R;
  const Eigen::LLT<MatrixM> llt(S);
  if (llt.info() != Eigen::Success || !S.allFinite()) {
    std::ostringstream s;
    s << "estimator: " << AidingName(kind) << " innovation covariance at t = " << step->time_s
      << " s is not positive definite (diagonal " << S.diagonal().transpose() << ")";
    throw NumericalError(s.str());
  }
  report.innovation.head<M>() = innovation;
  report.innovation_std.head<M>() = S.diagonal().cwiseSqrt();
  report.nis = innovation.dot(llt.solve(innovation));
  if (!std::isfinite(report.nis)) {
    throw NumericalError(std::string("estimator: ") + AidingName(kind) + " NIS is not finite");
  }
  if (!force && report.nis > gate) {
    report.status = UpdateStatus::kRejectedByGate;
    return report;
  }
  report.status = UpdateStatus::kAccepted;

  // Gain K = P H^T S^-1, error estimate K nu, and the Joseph form
  // (I - K H) P (I - K H)^T + K R K^T, multiplied out in the order that costs O(n^2 m):
  // B = (I - K H) P = P - K (P H^T)^T, then B (I - K H)^T = B - (B H^T) K^T.
  const Eigen::Matrix<double, kEkfErrorStates, M> K = llt.solve(PHt.transpose()).transpose();
  const Eigen::Matrix<double, kEkfErrorStates, 1> dx = K * innovation;
  const EkfCovariance B = P - K.lazyProduct(PHt.transpose());
  const Eigen::Matrix<double, kEkfErrorStates, M> BHt = B.lazyProduct(H.transpose());
  const Eigen::Matrix<double, kEkfErrorStates, M> KR = K * R;
  EkfCovariance P_new = B - BHt.lazyProduct(K.transpose()) + KR.lazyProduct(K.transpose());

  // Inject the error estimate into the nominal state; reset the error to zero.
  EkfStateVector& x = step->x;
  x.segment<6>(st::kNorth) += dx.segment<6>(es::kDNorth);
  const Eigen::Vector3d d_theta = dx.segment<3>(es::kDAngleNorth);
  x.segment<4>(st::kQW) = RotateGlobally(x.segment<4>(st::kQW), d_theta);
  x.segment<7>(st::kGyroBiasX) += dx.segment<7>(es::kDGyroBiasX);
  const Eigen::Matrix3d J = AttitudeResetJacobian(d_theta);
  const Eigen::Matrix<double, 3, kEkfErrorStates> rows = J.lazyProduct(P_new.middleRows<3>(es::kDAngleNorth));
  P_new.middleRows<3>(es::kDAngleNorth) = rows;
  const Eigen::Matrix<double, kEkfErrorStates, 3> cols =
      P_new.middleCols<3>(es::kDAngleNorth).lazyProduct(J.transpose());
  P_new.middleCols<3>(es::kDAngleNorth) = cols;
  step->P = P_new;
  Symmetrise(&step->P);
  Check(*step, "update");
  // The Joseph form keeps P positive definite in exact arithmetic; confirm it (a 16 x 16
  // Cholesky factorisation, about a tenth of an update's cost).
  if (step->P.llt().info() != Eigen::Success) {
    std::ostringstream s;
    s << "estimator: covariance not positive definite after the " << AidingName(kind)
      << " update at t = " << step->time_s << " s";
    throw NumericalError(s.str());
  }
  return report;
}

void InsEkf::Check(const Step& step, const char* where) const {
  const bool finite = step.x.allFinite() && step.P.allFinite();
  const bool positive = finite && (step.P.diagonal().array() > 0.0).all();
  if (finite && positive) return;
  std::ostringstream s;
  s << "estimator: " << (finite ? "a variance is not positive" : "state or covariance not finite") << " after the "
    << where << " at t = " << step.time_s << " s";
  throw NumericalError(s.str());
}

InsEkfEstimate InsEkf::Estimate() const {
  InsEkfEstimate e;
  if (!initialized_) return e;
  const Step& step = At(count_ - 1);
  const EkfStateVector& x = step.x;
  e.time_s = step.time_s;
  e.position_ned_m = x.segment<3>(st::kNorth);
  e.velocity_ned_mps = x.segment<3>(st::kVNorth);
  e.quaternion = x.segment<4>(st::kQW);
  e.gyro_bias_rad_s = x.segment<3>(st::kGyroBiasX);
  e.accel_bias_mps2 = x.segment<3>(st::kAccelBiasX);
  e.baro_bias_m = x(st::kBaroBias);
  e.body_rate_rad_s = (step.has_imu ? step.imu.gyro_rad_s : Eigen::Vector3d::Zero()) - e.gyro_bias_rad_s;
  e.covariance = step.P;
  Eigen::Vector4d q = e.quaternion;
  Eigen::Matrix3d d_euler;
  ekf::EulerAngles<double>(q, &e.euler_rad, &d_euler);
  e.euler_covariance = d_euler * step.P.block<3, 3>(es::kDAngleNorth, es::kDAngleNorth) * d_euler.transpose();
  return e;
}

}  // namespace heli
