#include "flight/estimation/ins_ekf.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "flight/angles.h"
#include "generated/ins_ekf/baro_altitude.h"
#include "generated/ins_ekf/euler_angles.h"
#include "generated/ins_ekf/gnss_position.h"
#include "generated/ins_ekf/gnss_velocity.h"
#include "generated/ins_ekf/heading.h"
#include "generated/ins_ekf/predict.h"
#include "generated/ins_ekf/propagate_covariance.h"
#include "generated/ins_ekf/quaternion_from_euler.h"

namespace heli {
namespace flight {
namespace {

namespace es = ekf::error_state;
namespace st = ekf::state;

template <typename Scalar>
Matrix3<Scalar> Skew(const Vector3<Scalar>& v) {
  Matrix3<Scalar> m;
  m << Scalar(0), -v(2), v(1), v(2), Scalar(0), -v(0), -v(1), v(0), Scalar(0);
  return m;
}

// exp(d_theta) (x) q, renormalised: the attitude correction in NED axes.
template <typename Scalar>
Vector4<Scalar> RotateGlobally(const Vector4<Scalar>& q, const Vector3<Scalar>& d_theta) {
  using Quaternion = Eigen::Quaternion<Scalar>;
  const Scalar angle = d_theta.norm();
  const Quaternion correction =
      angle > Scalar(0) ? Quaternion(Eigen::AngleAxis<Scalar>(angle, d_theta / angle)) : Quaternion::Identity();
  Quaternion result = correction * Quaternion(q(0), q(1), q(2), q(3));
  result.normalize();
  return {result.w(), result.x(), result.y(), result.z()};
}

template <typename Scalar>
void NormaliseQuaternion(EkfState<Scalar>* x) {
  const Scalar norm = x->template segment<4>(st::kQW).norm();
  x->template segment<4>(st::kQW) /= norm;
}

// A H^T for a measurement Jacobian H, over the states H reads: the generated Jacobians are
// selections (GNSS position and velocity: one state per row, the barometer: two) or read
// the attitude alone (heading), so all but one to three of the 16 columns are zeros.  Each
// read column adds its outer product; for one or two of them that is the dense product to
// the bit (the zeros add nothing).
template <typename Scalar, int R, int M>
Eigen::Matrix<Scalar, R, M> TimesTransposedJacobian(const Eigen::Matrix<Scalar, R, kEkfErrorStates>& A,
                                                    const Eigen::Matrix<Scalar, M, kEkfErrorStates>& H) {
  Eigen::Matrix<Scalar, R, M> product = Eigen::Matrix<Scalar, R, M>::Zero();
  for (int k = 0; k < kEkfErrorStates; ++k) {
    if ((H.col(k).array() == Scalar(0)).all()) continue;
    product.noalias() += A.col(k).lazyProduct(H.col(k).transpose());
  }
  return product;
}

// Whether the symmetric P is positive definite: the pivots of its Cholesky factorisation
// (on a copy of the lower triangle) are all positive, as Eigen's LLT reports it, in
// fixed-size loops (Eigen's general path costs several times as much at 16 x 16).  The
// entries of a column below the diagonal are formed two rows at a time: two independent
// chains of the same operations in the same order (k = 0, 1, ..., j - 1) as one row at a
// time, the same bits, about a quarter faster.
template <typename Scalar>
bool PositiveDefinite(EkfCovariance<Scalar> L) {
  using std::sqrt;
  for (int j = 0; j < kEkfErrorStates; ++j) {
    const Scalar pivot = L(j, j) - L.row(j).head(j).squaredNorm();
    if (pivot <= Scalar(0)) return false;
    const Scalar diagonal = sqrt(pivot);
    int i = j + 1;
    for (; i + 1 < kEkfErrorStates; i += 2) {
      Scalar upper = L(i, j), lower = L(i + 1, j);
      for (int k = 0; k < j; ++k) {
        upper -= L(i, k) * L(j, k);
        lower -= L(i + 1, k) * L(j, k);
      }
      L(i, j) = upper / diagonal;
      L(i + 1, j) = lower / diagonal;
    }
    for (; i < kEkfErrorStates; ++i) {
      Scalar value = L(i, j);
      for (int k = 0; k < j; ++k) value -= L(i, k) * L(j, k);
      L(i, j) = value / diagonal;
    }
  }
  return true;
}

// Whether every entry of m is finite, without a branch per entry: m * 0 is zero for
// finite entries and NaN for infinite or NaN ones, so the sum is zero exactly when all are
// finite (what allFinite() says).
template <typename Derived>
bool AllFinite(const Eigen::MatrixBase<Derived>& m) {
  using Scalar = typename Derived::Scalar;
  return (m.array() * Scalar(0)).sum() == Scalar(0);
}

// P <- (P + P^T) / 2, in place.
template <typename Scalar>
void Symmetrise(EkfCovariance<Scalar>* P) {
  for (int j = 0; j < kEkfErrorStates; ++j) {
    for (int i = 0; i < j; ++i) {
      const Scalar mean = Scalar(0.5) * ((*P)(i, j) + (*P)(j, i));
      (*P)(i, j) = (*P)(j, i) = mean;
    }
  }
}

bool Positive(double value) { return std::isfinite(value) && value > 0.0; }
bool NonNegative(double value) { return std::isfinite(value) && value >= 0.0; }

}  // namespace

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

Status CheckInsEkfOptions(const InsEkfOptions& o, int capacity) {
  const bool ok = NonNegative(o.gravity_mps2) && NonNegative(o.gyro_noise_density_rad_s_sqrt_hz) &&
                  NonNegative(o.accel_noise_density_mps2_sqrt_hz) &&
                  NonNegative(o.gyro_bias_random_walk_rad_s2_sqrt_hz) &&
                  NonNegative(o.accel_bias_random_walk_mps3_sqrt_hz) && NonNegative(o.baro_bias_random_walk_m_sqrt_s) &&
                  Positive(o.gnss_position_std_horizontal_m) && Positive(o.gnss_position_std_vertical_m) &&
                  Positive(o.gnss_velocity_std_horizontal_mps) && Positive(o.gnss_velocity_std_vertical_mps) &&
                  Positive(o.baro_std_m) && Positive(o.heading_std_rad) && Positive(o.initial_tilt_std_rad) &&
                  std::isfinite(o.initial_yaw_rad) && Positive(o.initial_yaw_std_rad) &&
                  Positive(o.initial_gyro_bias_std_rad_s) && Positive(o.initial_accel_bias_std_mps2) &&
                  Positive(o.initial_baro_bias_std_m) && Positive(o.gate_gnss_position) &&
                  Positive(o.gate_gnss_velocity) && Positive(o.gate_baro) && Positive(o.gate_heading) &&
                  Positive(o.max_imu_interval_s) && o.history_length >= 2 && o.history_length <= capacity;
  return ok ? Status::kOk : Status::kInvalidConfiguration;
}

template <typename Scalar, int kHistory>
Matrix3<Scalar> InsEkf<Scalar, kHistory>::AttitudeResetJacobian(const Vector3<Scalar>& d_theta) {
  // The true attitude exp(e) (x) q is exp(e') (x) exp(d_theta) (x) q after the
  // correction, so exp(e') = exp(e) exp(-d_theta) and, by Baker-Campbell-Hausdorff,
  // e' = e - d_theta + (d_theta x e) / 2 + O(|.|^2): de'/de = I + [d_theta / 2]x.
  return Matrix3<Scalar>::Identity() + Skew<Scalar>(Scalar(0.5) * d_theta);
}

template <typename Scalar, int kHistory>
InsEkf<Scalar, kHistory>::InsEkf(const InsEkfOptions& options) : options_(options) {
  status_ = CheckInsEkfOptions(options_, kHistory);
  parameters_(0) = Scalar(options_.gravity_mps2);
  length_ = Ok(status_) ? options_.history_length : 1;
  Eigen::Matrix<Scalar, kEkfErrorStates, 1> floor;
  floor << Vector3<Scalar>::Constant(Scalar(1e-8)), Vector3<Scalar>::Constant(Scalar(1e-10)),
      Vector3<Scalar>::Constant(Scalar(1e-12)), Vector3<Scalar>::Constant(Scalar(1e-16)),
      Vector3<Scalar>::Constant(Scalar(1e-12)), Scalar(1e-8);
  variance_floor_ = floor;
}

template <typename Scalar, int kHistory>
typename InsEkf<Scalar, kHistory>::Step& InsEkf<Scalar, kHistory>::PushStep() {
  if (count_ < length_) {
    ++count_;
  } else {
    first_ = (first_ + 1) % length_;
  }
  Step& step = At(count_ - 1);
  step.num_aiding = 0;
  step.has_imu = false;
  step.dt = 0.0;
  return step;
}

template <typename Scalar, int kHistory>
Status InsEkf<Scalar, kHistory>::Initialize(const EkfInitialState<Scalar>& initial) {
  if (!Ok(status_)) return status_;
  const Covariance& P = initial.covariance;
  const bool finite = std::isfinite(initial.time_s) && initial.position_ned_m.allFinite() &&
                      initial.velocity_ned_mps.allFinite() && initial.euler_rad.allFinite() &&
                      initial.gyro_bias_rad_s.allFinite() && initial.accel_bias_mps2.allFinite() &&
                      std::isfinite(initial.baro_bias_m) && P.allFinite();
  if (!finite) return Status::kInvalidInput;
  const Scalar tolerance = Scalar(sizeof(Scalar) < sizeof(double) ? 1e-6 : 1e-12);
  if (!(P - P.transpose()).isZero(tolerance * P.cwiseAbs().maxCoeff()) || !PositiveDefinite(P)) {
    return Status::kInvalidInput;
  }
  first_ = 0;
  count_ = 0;
  Step& step = PushStep();
  step.time_s = initial.time_s;
  step.x << initial.position_ned_m, initial.velocity_ned_mps, ekf::QuaternionFromEuler(initial.euler_rad),
      initial.gyro_bias_rad_s, initial.accel_bias_mps2, initial.baro_bias_m;
  step.P = P;
  initialized_ = true;
  return Status::kOk;
}

template <typename Scalar, int kHistory>
Status InsEkf<Scalar, kHistory>::ProcessGnss(const GnssSample<Scalar>& fix, InnovationReports<Scalar>* reports) {
  if (!Ok(status_)) return status_;
  if (!initialized_) return InitializeFromFix(fix, reports);
  const AidingItem items[2] = {{AidingKind::kGnssPosition, fix.position_ned_m},
                               {AidingKind::kGnssVelocity, fix.velocity_ned_mps}};
  return ProcessAiding(fix.time_s, items, 2, reports);
}

template <typename Scalar, int kHistory>
Status InsEkf<Scalar, kHistory>::ProcessBaro(double time_s, Scalar altitude_m, InnovationReports<Scalar>* reports) {
  if (!Ok(status_)) return status_;
  const AidingItem item = {AidingKind::kBaroAltitude, Vector3<Scalar>(altitude_m, Scalar(0), Scalar(0))};
  return ProcessAiding(time_s, &item, 1, reports);
}

template <typename Scalar, int kHistory>
Status InsEkf<Scalar, kHistory>::ProcessHeading(double time_s, Scalar heading_rad, InnovationReports<Scalar>* reports) {
  if (!Ok(status_)) return status_;
  if (!initialized_ && std::isfinite(heading_rad)) {
    have_heading_ = true;
    latest_heading_rad_ = heading_rad;
  }
  const AidingItem item = {AidingKind::kHeading, Vector3<Scalar>(heading_rad, Scalar(0), Scalar(0))};
  return ProcessAiding(time_s, &item, 1, reports);
}

template <typename Scalar, int kHistory>
Status InsEkf<Scalar, kHistory>::ProcessImu(const ImuSample<Scalar>& imu) {
  if (!Ok(status_)) return status_;
  if (!std::isfinite(imu.time_s)) return Status::kInvalidInput;
  if (count_ > 0) {
    Step& last = At(count_ - 1);
    const double dt = imu.time_s - last.time_s;
    if (std::abs(dt) <= SampleTimeTolerance(imu.time_s)) {
      // The sample of the current instant (e.g. the one at the initial time).
      last.imu = imu;
      last.has_imu = true;
      return Status::kOk;
    }
    if (dt < 0.0) return Status::kInvalidInput;  // older than the filter's time
    if (dt > options_.max_imu_interval_s) {
      if (initialized_) return Status::kInvalidInput;  // a gap longer than max_imu_interval_s
      count_ = 0;                                      // before initialisation: forget the samples before the gap
    }
  }
  if (count_ == 0) {
    Step& step = PushStep();
    step.time_s = imu.time_s;
    step.imu = imu;
    step.has_imu = true;
    return Status::kOk;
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
  const ImuSample<Scalar>& start = previous.has_imu ? previous.imu : imu;
  step.input << Scalar(0.5) * (start.gyro_rad_s + imu.gyro_rad_s), Scalar(0.5) * (start.accel_mps2 + imu.accel_mps2);
  if (initialized_) return PredictStep(previous, &step);
  return Status::kOk;
}

template <typename Scalar, int kHistory>
Status InsEkf<Scalar, kHistory>::PredictStep(const Step& from, Step* to) const {
  StateVector x_next;
  Eigen::Matrix<Scalar, kEkfErrorStates, kEkfErrorStates> F;
  Eigen::Matrix<Scalar, kEkfErrorStates, kEkfNoise> G;
  const Scalar dt_scalar(to->dt);
  ekf::Predict<Scalar>(from.x, to->input, dt_scalar, parameters_, &x_next, &F, &G);
  NormaliseQuaternion(&x_next);
  // Per-step noise variances: the white noise of the mean IMU sample (density^2 / dt, so
  // that the angle and velocity increments have density^2 dt) and the bias random walks.
  const double dt = to->dt;
  const InsEkfOptions& o = options_;
  Eigen::Matrix<Scalar, kEkfNoise, 1> q;
  q << Vector3<Scalar>::Constant(Scalar(o.gyro_noise_density_rad_s_sqrt_hz * o.gyro_noise_density_rad_s_sqrt_hz / dt)),
      Vector3<Scalar>::Constant(Scalar(o.accel_noise_density_mps2_sqrt_hz * o.accel_noise_density_mps2_sqrt_hz / dt)),
      Vector3<Scalar>::Constant(
          Scalar(o.gyro_bias_random_walk_rad_s2_sqrt_hz * o.gyro_bias_random_walk_rad_s2_sqrt_hz * dt)),
      Vector3<Scalar>::Constant(
          Scalar(o.accel_bias_random_walk_mps3_sqrt_hz * o.accel_bias_random_walk_mps3_sqrt_hz * dt)),
      Scalar(o.baro_bias_random_walk_m_sqrt_s * o.baro_bias_random_walk_m_sqrt_s * dt);
  to->x = x_next;
  // F P F^T + G Q G^T with the structure of F and G (generated: their zeros and ones, and
  // the position rows formed from the velocity rows), 2131 operations against about 23 000
  // for the dense products.
  using Flat256 = Eigen::Matrix<Scalar, kEkfErrorStates * kEkfErrorStates, 1>;
  using FlatG = Eigen::Matrix<Scalar, kEkfErrorStates * kEkfNoise, 1>;
  // Symmetric by construction: both triangles are written from the same terms.
  to->P = ekf::PropagateCovariance<Scalar>(Eigen::Map<const Flat256>(F.data()), Eigen::Map<const FlatG>(G.data()),
                                           Eigen::Map<const Flat256>(from.P.data()), q, dt_scalar);
  return Check(to);
}

template <typename Scalar, int kHistory>
int InsEkf<Scalar, kHistory>::StepAt(double time_s) const {
  const double tol = SampleTimeTolerance(time_s);
  for (int i = count_ - 1; i >= 0; --i) {
    if (At(i).time_s <= time_s + tol) return i;
  }
  return -1;
}

template <typename Scalar, int kHistory>
Status InsEkf<Scalar, kHistory>::ProcessAiding(double time_s, const AidingItem* items, int n,
                                               InnovationReports<Scalar>* reports) {
  auto report_all = [&](UpdateStatus status) {
    if (reports == nullptr) return;
    for (int k = 0; k < n; ++k) {
      InnovationReport<Scalar> r;
      r.kind = items[k].kind;
      r.time_s = time_s;
      r.status = status;
      reports->Add(r);
    }
  };
  if (!initialized_) {
    report_all(UpdateStatus::kNotInitialized);
    return Status::kOk;
  }
  if (!std::isfinite(time_s)) {
    report_all(UpdateStatus::kRejectedInvalid);
    return Status::kOk;
  }
  const double now = At(count_ - 1).time_s;
  if (time_s > now + SampleTimeTolerance(now)) return Status::kInvalidInput;  // ahead of the latest IMU sample
  const int index = StepAt(time_s);
  if (index < 0) {
    report_all(UpdateStatus::kRejectedTooOld);
    return Status::kOk;
  }
  Step& step = At(index);
  bool changed = false;
  Status status = Status::kOk;
  for (int k = 0; k < n; ++k) {
    const InnovationReport<Scalar> r = Update(&step, items[k].kind, items[k].value, false, &status);
    if (!Ok(status)) return status;
    if (reports != nullptr) {
      reports->Add(r);
      reports->items[reports->size - 1].time_s = time_s;
    }
    if (r.status != UpdateStatus::kAccepted) continue;
    changed = true;
    if (step.num_aiding == kMaxAidingPerStep) return Status::kInvalidInput;  // too many at one IMU step
    step.aiding[step.num_aiding++] = {items[k].kind, items[k].value};
  }
  if (changed) return Replay(index);
  return Status::kOk;
}

template <typename Scalar, int kHistory>
Status InsEkf<Scalar, kHistory>::Replay(int from) {
  Status status = Status::kOk;
  for (int i = from + 1; i < count_; ++i) {
    Step& step = At(i);
    status = PredictStep(At(i - 1), &step);
    if (!Ok(status)) return status;
    for (int k = 0; k < step.num_aiding; ++k) {
      Update(&step, step.aiding[k].kind, step.aiding[k].value, true, &status);
      if (!Ok(status)) return status;
    }
  }
  return status;
}

template <typename Scalar, int kHistory>
Status InsEkf<Scalar, kHistory>::InitializeFromFix(const GnssSample<Scalar>& fix, InnovationReports<Scalar>* reports) {
  using std::atan2;
  using std::hypot;
  const int index = count_ > 0 && std::isfinite(fix.time_s) ? StepAt(fix.time_s) : -1;
  const bool usable = index >= 0 && At(index).has_imu && fix.position_ned_m.allFinite() &&
                      fix.velocity_ned_mps.allFinite() && At(index).imu.accel_mps2.allFinite();
  if (!usable) {
    if (reports != nullptr) {
      for (AidingKind kind : {AidingKind::kGnssPosition, AidingKind::kGnssVelocity}) {
        InnovationReport<Scalar> r;
        r.kind = kind;
        r.time_s = fix.time_s;
        r.status = UpdateStatus::kNotInitialized;
        reports->Add(r);
      }
    }
    return Status::kOk;
  }
  // Forget the samples before the fix; the fix's step becomes the first.
  first_ = (first_ + index) % length_;
  count_ -= index;
  Step& step = At(0);
  step.num_aiding = 0;
  // Roll and pitch from the accelerometer (gravity alone), yaw from the heading.
  const Vector3<Scalar> f = step.imu.accel_mps2;
  const Vector3<Scalar> euler(atan2(-f(1), -f(2)), atan2(f(0), hypot(f(1), f(2))),
                              have_heading_ ? latest_heading_rad_ : Scalar(options_.initial_yaw_rad));
  const Scalar yaw_std(have_heading_ ? options_.heading_std_rad : options_.initial_yaw_std_rad);
  const Vector3<Scalar> position_std(Scalar(options_.gnss_position_std_horizontal_m),
                                     Scalar(options_.gnss_position_std_horizontal_m),
                                     Scalar(options_.gnss_position_std_vertical_m));
  const Vector3<Scalar> velocity_std(Scalar(options_.gnss_velocity_std_horizontal_mps),
                                     Scalar(options_.gnss_velocity_std_horizontal_mps),
                                     Scalar(options_.gnss_velocity_std_vertical_mps));
  step.x << fix.position_ned_m, fix.velocity_ned_mps, ekf::QuaternionFromEuler(euler), Vector3<Scalar>::Zero(),
      Vector3<Scalar>::Zero(), Scalar(0);
  step.P =
      InitialCovariance<Scalar>(options_, position_std, velocity_std, Scalar(options_.initial_tilt_std_rad), yaw_std);
  initialized_ = true;
  return Replay(0);
}

template <typename Scalar, int kHistory>
InnovationReport<Scalar> InsEkf<Scalar, kHistory>::Update(Step* step, AidingKind kind, const Vector3<Scalar>& value,
                                                          bool force, Status* status) const {
  const InsEkfOptions& o = options_;
  switch (kind) {
    case AidingKind::kGnssPosition:
    case AidingKind::kGnssVelocity: {
      const bool position = kind == AidingKind::kGnssPosition;
      Vector3<Scalar> h;
      Eigen::Matrix<Scalar, 3, kEkfErrorStates> H;
      if (position) {
        ekf::GnssPosition<Scalar>(step->x, &h, &H);
      } else {
        ekf::GnssVelocity<Scalar>(step->x, &h, &H);
      }
      const Vector3<Scalar> std_dev =
          position
              ? Vector3<Scalar>(Scalar(o.gnss_position_std_horizontal_m), Scalar(o.gnss_position_std_horizontal_m),
                                Scalar(o.gnss_position_std_vertical_m))
              : Vector3<Scalar>(Scalar(o.gnss_velocity_std_horizontal_mps), Scalar(o.gnss_velocity_std_horizontal_mps),
                                Scalar(o.gnss_velocity_std_vertical_mps));
      return UpdateWith<3>(step, kind, value, value - h, H, std_dev,
                           Scalar(position ? o.gate_gnss_position : o.gate_gnss_velocity), force, status);
    }
    case AidingKind::kBaroAltitude:
    case AidingKind::kHeading: {
      const bool baro = kind == AidingKind::kBaroAltitude;
      Scalar h = Scalar(0);
      Eigen::Matrix<Scalar, 1, kEkfErrorStates> H;
      if (baro) {
        ekf::BaroAltitude<Scalar>(step->x, &h, &H);
      } else {
        ekf::Heading<Scalar>(step->x, &h, &H);
      }
      const Scalar innovation = baro ? Scalar(value(0) - h) : WrapAngle(Scalar(value(0) - h));
      return UpdateWith<1>(step, kind, value.template head<1>(), Eigen::Matrix<Scalar, 1, 1>(innovation), H,
                           Eigen::Matrix<Scalar, 1, 1>(Scalar(baro ? o.baro_std_m : o.heading_std_rad)),
                           Scalar(baro ? o.gate_baro : o.gate_heading), force, status);
    }
  }
  *status = Status::kInvalidInput;  // an unknown measurement kind
  return InnovationReport<Scalar>{};
}

template <typename Scalar, int kHistory>
template <int M>
InnovationReport<Scalar> InsEkf<Scalar, kHistory>::UpdateWith(Step* step, AidingKind kind,
                                                              const Eigen::Matrix<Scalar, M, 1>& value,
                                                              const Eigen::Matrix<Scalar, M, 1>& innovation,
                                                              const Eigen::Matrix<Scalar, M, kEkfErrorStates>& H,
                                                              const Eigen::Matrix<Scalar, M, 1>& noise_std, Scalar gate,
                                                              bool force, Status* status) const {
  using MatrixM = Eigen::Matrix<Scalar, M, M>;
  InnovationReport<Scalar> report;
  report.kind = kind;
  report.time_s = step->time_s;
  report.size = M;
  report.gate = gate;
  if (!value.allFinite()) {
    report.status = UpdateStatus::kRejectedInvalid;
    return report;
  }
  // Products of these small fixed sizes are evaluated coefficient-wise (lazyProduct):
  // Eigen's blocked GEMM path costs more in packing than it saves here; those with H
  // skip the states it does not read.
  const Covariance& P = step->P;
  const Eigen::Matrix<Scalar, kEkfErrorStates, M> PHt = TimesTransposedJacobian(P, H);
  const MatrixM R = noise_std.cwiseAbs2().asDiagonal();
  const MatrixM S = MatrixM(TimesTransposedJacobian<Scalar, M, M>(PHt.transpose(), H).transpose()) + R;
  const Eigen::LLT<MatrixM> llt(S);
  if (llt.info() != Eigen::Success || !S.allFinite()) {
    *status = Status::kNotPositiveDefinite;  // the innovation covariance
    return report;
  }
  report.innovation.template head<M>() = innovation;
  report.innovation_std.template head<M>() = S.diagonal().cwiseSqrt();
  report.nis = innovation.dot(llt.solve(innovation));
  if (!std::isfinite(report.nis)) {
    *status = Status::kNotFinite;
    return report;
  }
  if (!force && report.nis > gate) {
    report.status = UpdateStatus::kRejectedByGate;
    return report;
  }
  report.status = UpdateStatus::kAccepted;

  // Gain K = P H^T S^-1, error estimate K nu, and the Joseph form
  // (I - K H) P (I - K H)^T + K R K^T, multiplied out in the order that costs O(n^2 m):
  // B = (I - K H) P = P - K (P H^T)^T, then B (I - K H)^T + K R K^T = B - (B H^T - K R) K^T.
  const Eigen::Matrix<Scalar, kEkfErrorStates, M> K = llt.solve(PHt.transpose()).transpose();
  const Eigen::Matrix<Scalar, kEkfErrorStates, 1> dx = K * innovation;
  const Covariance B = P - K.lazyProduct(PHt.transpose());
  const Eigen::Matrix<Scalar, kEkfErrorStates, M> BHt = TimesTransposedJacobian(B, H);
  const Eigen::Matrix<Scalar, kEkfErrorStates, M> KR = K * R;
  Covariance P_new = B - BHt.lazyProduct(K.transpose()) + KR.lazyProduct(K.transpose());

  // Inject the error estimate into the nominal state; reset the error to zero.
  StateVector& x = step->x;
  x.template segment<6>(st::kNorth) += dx.template segment<6>(es::kDNorth);
  const Vector3<Scalar> d_theta = dx.template segment<3>(es::kDAngleNorth);
  x.template segment<4>(st::kQW) = RotateGlobally<Scalar>(x.template segment<4>(st::kQW), d_theta);
  x.template segment<7>(st::kGyroBiasX) += dx.template segment<7>(es::kDGyroBiasX);
  const Matrix3<Scalar> J = AttitudeResetJacobian(d_theta);
  const Eigen::Matrix<Scalar, 3, kEkfErrorStates> rows = J.lazyProduct(P_new.template middleRows<3>(es::kDAngleNorth));
  P_new.template middleRows<3>(es::kDAngleNorth) = rows;
  const Eigen::Matrix<Scalar, kEkfErrorStates, 3> cols =
      P_new.template middleCols<3>(es::kDAngleNorth).lazyProduct(J.transpose());
  P_new.template middleCols<3>(es::kDAngleNorth) = cols;
  step->P = P_new;
  Symmetrise(&step->P);
  *status = Check(step);
  if (!Ok(*status)) return report;
  // The Joseph form keeps P positive definite in exact arithmetic; confirm it (a 16 x 16
  // Cholesky factorisation, about a fifth of an update's cost).
  if (!PositiveDefinite(step->P)) *status = Status::kNotPositiveDefinite;
  return report;
}

template <typename Scalar, int kHistory>
Status InsEkf<Scalar, kHistory>::Check(Step* step) const {
  if (options_.variance_floor) {
    for (int i = 0; i < kEkfErrorStates; ++i) {
      if (step->P(i, i) < variance_floor_(i)) step->P(i, i) = variance_floor_(i);
    }
  }
  const bool finite = AllFinite(step->x) && AllFinite(step->P);
  if (!finite) return Status::kNotFinite;
  return (step->P.diagonal().array() > Scalar(0)).all() ? Status::kOk : Status::kNotPositiveDefinite;
}

template <typename Scalar, int kHistory>
EkfEstimate<Scalar> InsEkf<Scalar, kHistory>::Estimate() const {
  EkfEstimate<Scalar> e;
  if (!initialized_) return e;
  const Step& step = At(count_ - 1);
  const StateVector& x = step.x;
  e.time_s = step.time_s;
  e.position_ned_m = x.template segment<3>(st::kNorth);
  e.velocity_ned_mps = x.template segment<3>(st::kVNorth);
  e.quaternion = x.template segment<4>(st::kQW);
  e.gyro_bias_rad_s = x.template segment<3>(st::kGyroBiasX);
  e.accel_bias_mps2 = x.template segment<3>(st::kAccelBiasX);
  e.baro_bias_m = x(st::kBaroBias);
  e.body_rate_rad_s = (step.has_imu ? step.imu.gyro_rad_s : Vector3<Scalar>::Zero()) - e.gyro_bias_rad_s;
  e.covariance = step.P;
  Vector4<Scalar> q = e.quaternion;
  Matrix3<Scalar> d_euler;
  ekf::EulerAngles<Scalar>(q, &e.euler_rad, &d_euler);
  e.euler_covariance = d_euler * step.P.template block<3, 3>(es::kDAngleNorth, es::kDAngleNorth) * d_euler.transpose();
  return e;
}

template <typename Scalar, int kHistory>
void InsEkf<Scalar, kHistory>::Navigation(Vector3<Scalar>* position, Vector3<Scalar>* velocity,
                                          Vector3<Scalar>* euler) const {
  if (!initialized_) {
    position->setZero();
    velocity->setZero();
    euler->setZero();
    return;
  }
  const StateVector& x = At(count_ - 1).x;
  *position = x.template segment<3>(st::kNorth);
  *velocity = x.template segment<3>(st::kVNorth);
  Vector4<Scalar> q = x.template segment<4>(st::kQW);
  ekf::EulerAngles<Scalar>(q, euler);
}

template class InsEkf<double, kDefaultEkfHistory>;
template class InsEkf<float, kDefaultEkfHistory>;
template class InsEkf<double, kFlightComputerEkfHistory>;
template class InsEkf<float, kFlightComputerEkfHistory>;

}  // namespace flight
}  // namespace heli
