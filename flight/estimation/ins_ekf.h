// Strapdown INS/GNSS error-state extended Kalman filter, as the flight computer runs it.
//
// The prediction and measurement models and their Jacobians are generated from
// derivation/models/ins_ekf.py (generated/ins_ekf/); this class runs them: the IMU
// predicts, GNSS position and velocity, barometric altitude and heading update.
// Nominal state (17): position and velocity NED, attitude quaternion body to NED, gyro
// and accelerometer biases, barometer bias.  Covariance (16 x 16) over the error state,
// with the attitude error a rotation vector in NED axes.  docs/estimator.md gives the
// equations, tuning, gating and latency handling.
//
// Delayed measurements (GNSS latency) are fused at their time of validity: the filter
// keeps its state and covariance after each of the last `history_length` IMU steps,
// goes back to the step of the measurement, updates there and re-runs the steps since
// (re-applying the measurements they had).  The result equals fusing every measurement
// in time order; the cost is one prediction per step of latency.
//
// Flight library: templated on Scalar (double, float) and on the history's capacity
// (kHistory steps of fixed storage, about 1.3 KiB each in float: a microcontroller build
// picks the latency it needs, 16 steps cover 0.16 s at 100 Hz); no allocation, no
// exceptions.  Bad input is kInvalidInput (nothing changed), numerical trouble
// kNotFinite / kNotPositiveDefinite (the step that failed is kept, for the caller to reset
// the filter).  The covariance stays symmetric (generated propagation writes both
// triangles from the same terms; the update is the Joseph form, symmetrised) and each
// variance is floored (InsEkfOptions::variance_floor), as PX4's EKF2 does, so that float
// rounding cannot make it lose positive definiteness.  The options' validation with
// messages is on the ground side (runtime/estimation/ins_ekf.h).
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "flight/sample_time.h"
#include "flight/status.h"
#include "flight/types.h"
#include "generated/ins_ekf/model_info.h"

namespace heli {

namespace ekf = gen::ins_ekf;

inline constexpr int kEkfStates = ekf::state::kSize;             // 17
inline constexpr int kEkfErrorStates = ekf::error_state::kSize;  // 16
inline constexpr int kEkfNoise = ekf::noise::kSize;              // 13

namespace flight {

// IMU steps the ground build keeps for delayed measurements (0.64 s at 100 Hz).
inline constexpr int kDefaultEkfHistory = 64;
// IMU steps a flight computer's build keeps (flight/c_api/heli_flight.h): 0.24 s at 100 Hz
// in about 31 KiB of float, where the default's 83 KiB would not fit a 64 KiB RAM budget.
inline constexpr int kFlightComputerEkfHistory = 24;

template <typename Scalar>
using EkfState = Eigen::Matrix<Scalar, kEkfStates, 1>;
template <typename Scalar>
using EkfCovariance = Eigen::Matrix<Scalar, kEkfErrorStates, kEkfErrorStates>;

struct InsEkfOptions {
  double gravity_mps2 = 9.80665;

  // Process noise, as the IMU's densities (SensorOptions' units).
  double gyro_noise_density_rad_s_sqrt_hz = 2.4e-4;
  double accel_noise_density_mps2_sqrt_hz = 1.7e-3;
  double gyro_bias_random_walk_rad_s2_sqrt_hz = 4.0e-5;
  double accel_bias_random_walk_mps3_sqrt_hz = 2.0e-3;
  double baro_bias_random_walk_m_sqrt_s = 0.01;

  // Measurement noise standard deviations (all > 0).
  double gnss_position_std_horizontal_m = 2.0;
  double gnss_position_std_vertical_m = 4.0;
  double gnss_velocity_std_horizontal_mps = 0.05;
  double gnss_velocity_std_vertical_mps = 0.1;
  double baro_std_m = 0.1;
  double heading_std_rad = 0.035;

  // Initial standard deviations of what the first fix does not give.
  double initial_tilt_std_rad = 0.05;  // roll and pitch, from the accelerometer
  double initial_yaw_rad = 0.0;        // used when no heading was measured yet
  double initial_yaw_std_rad = 0.5;    // ... with this uncertainty
  double initial_gyro_bias_std_rad_s = 0.005;
  double initial_accel_bias_std_mps2 = 0.1;
  double initial_baro_bias_std_m = 5.0;

  // Chi-square gates on the normalised innovation squared: the 0.999 quantiles for
  // 3 and 1 degrees of freedom.  A larger NIS rejects the measurement.
  double gate_gnss_position = 16.266;
  double gate_gnss_velocity = 16.266;
  double gate_baro = 10.828;
  double gate_heading = 10.828;

  // IMU steps kept for delayed measurements (0.64 s at 100 Hz), at most the filter's
  // capacity.
  int history_length = kDefaultEkfHistory;
  // Longest interval between IMU samples that is predicted over.
  double max_imu_interval_s = 0.1;
  // Smallest variance of each error state after a step, as a fraction of its initial
  // value's scale squared: PX4 EKF2 floors its variances so that rounding (float above
  // all) cannot drive one to zero or below.  The floors (position 1e-8 m^2, velocity
  // 1e-10 (m/s)^2, angle 1e-12 rad^2, gyro bias 1e-16 (rad/s)^2, accel bias 1e-12 (m/s^2)^2,
  // baro bias 1e-8 m^2) lie far below what the filter reaches in double, whose results
  // they do not touch.
  bool variance_floor = true;
};

enum class AidingKind { kGnssPosition, kGnssVelocity, kBaroAltitude, kHeading };
const char* AidingName(AidingKind kind);

enum class UpdateStatus {
  kAccepted,
  kRejectedByGate,   // NIS above the gate
  kRejectedInvalid,  // a measured value is not finite
  kRejectedTooOld,   // valid before the oldest step kept
  kNotInitialized,   // before initialisation (no IMU sample yet, or not a GNSS fix)
};
const char* UpdateStatusName(UpdateStatus status);

// Measurements, each with its time of validity [s].
template <typename Scalar>
struct ImuSample {
  double time_s = 0.0;
  Vector3<Scalar> gyro_rad_s = Vector3<Scalar>::Zero();  // body rates p, q, r
  Vector3<Scalar> accel_mps2 = Vector3<Scalar>::Zero();  // specific force, body axes
};
template <typename Scalar>
struct GnssSample {
  double time_s = 0.0;
  Vector3<Scalar> position_ned_m = Vector3<Scalar>::Zero();
  Vector3<Scalar> velocity_ned_mps = Vector3<Scalar>::Zero();
};

// One measurement update: innovation z - h(x) (heading wrapped), its standard deviation
// sqrt(diag S), the normalised innovation squared nu^T S^-1 nu and the gate.
template <typename Scalar>
struct InnovationReport {
  AidingKind kind = AidingKind::kGnssPosition;
  double time_s = 0.0;  // time of validity
  UpdateStatus status = UpdateStatus::kNotInitialized;
  int size = 0;  // components used of the vectors below
  Vector3<Scalar> innovation = Vector3<Scalar>::Zero();
  Vector3<Scalar> innovation_std = Vector3<Scalar>::Zero();
  Scalar nis = Scalar(0);
  Scalar gate = Scalar(0);
};

// The reports of one measurement (a GNSS fix gives two: position and velocity).
template <typename Scalar>
struct InnovationReports {
  static constexpr int kCapacity = 2;
  InnovationReport<Scalar> items[kCapacity];
  int size = 0;
  void Add(const InnovationReport<Scalar>& r) {
    if (size < kCapacity) items[size++] = r;
  }
};

// What a controller reads.
template <typename Scalar>
struct EkfEstimate {
  double time_s = 0.0;
  Vector3<Scalar> position_ned_m = Vector3<Scalar>::Zero();
  Vector3<Scalar> velocity_ned_mps = Vector3<Scalar>::Zero();
  Vector4<Scalar> quaternion =
      Vector4<Scalar>(Scalar(1), Scalar(0), Scalar(0), Scalar(0));  // body to NED, [w, x, y, z]
  Vector3<Scalar> euler_rad = Vector3<Scalar>::Zero();              // roll, pitch, yaw (Z-Y-X)
  Vector3<Scalar> body_rate_rad_s = Vector3<Scalar>::Zero();        // last gyro sample minus bias
  Vector3<Scalar> gyro_bias_rad_s = Vector3<Scalar>::Zero();
  Vector3<Scalar> accel_bias_mps2 = Vector3<Scalar>::Zero();
  Scalar baro_bias_m = Scalar(0);
  EkfCovariance<Scalar> covariance = EkfCovariance<Scalar>::Zero();  // error state
  Matrix3<Scalar> euler_covariance = Matrix3<Scalar>::Zero();        // of euler_rad
};

// `unestimated` with the estimated components put in: position, velocity, Euler angles,
// body rates.  The rest (flapping, flybar, gyro integrator) is taken from `unestimated`.
template <typename Scalar>
State<Scalar> EstimatedPlantState(const EkfEstimate<Scalar>& estimate, const State<Scalar>& unestimated) {
  State<Scalar> x = unestimated;
  x.template segment<3>(plant::state::kNorth) = estimate.position_ned_m;
  x.template segment<3>(plant::state::kVNorth) = estimate.velocity_ned_mps;
  x.template segment<3>(plant::state::kRoll) = estimate.euler_rad;
  x.template segment<3>(plant::state::kRollRate) = estimate.body_rate_rad_s;
  return x;
}

template <typename Scalar>
struct EkfInitialState {
  double time_s = 0.0;
  Vector3<Scalar> position_ned_m = Vector3<Scalar>::Zero();
  Vector3<Scalar> velocity_ned_mps = Vector3<Scalar>::Zero();
  Vector3<Scalar> euler_rad = Vector3<Scalar>::Zero();
  Vector3<Scalar> gyro_bias_rad_s = Vector3<Scalar>::Zero();
  Vector3<Scalar> accel_bias_mps2 = Vector3<Scalar>::Zero();
  Scalar baro_bias_m = Scalar(0);
  EkfCovariance<Scalar> covariance = EkfCovariance<Scalar>::Identity();
};

// Diagonal initial covariance: the given position, velocity, tilt and yaw standard
// deviations, the bias ones of `options`.
template <typename Scalar>
EkfCovariance<Scalar> InitialCovariance(const InsEkfOptions& options, const Vector3<Scalar>& position_std_m,
                                        const Vector3<Scalar>& velocity_std_mps, Scalar tilt_std_rad,
                                        Scalar yaw_std_rad) {
  Eigen::Matrix<Scalar, kEkfErrorStates, 1> sigma;
  sigma << position_std_m, velocity_std_mps, tilt_std_rad, tilt_std_rad, yaw_std_rad,
      Vector3<Scalar>::Constant(Scalar(options.initial_gyro_bias_std_rad_s)),
      Vector3<Scalar>::Constant(Scalar(options.initial_accel_bias_std_mps2)), Scalar(options.initial_baro_bias_std_m);
  return sigma.cwiseAbs2().asDiagonal();
}

// kOk, or kInvalidConfiguration for options the filter cannot run with (the ground side's
// ValidateEstimatorOptions names the field); `capacity` the history's.
Status CheckInsEkfOptions(const InsEkfOptions& options, int capacity);

template <typename Scalar, int kHistory = kDefaultEkfHistory>
class InsEkf {
 public:
  using StateVector = EkfState<Scalar>;
  using Covariance = EkfCovariance<Scalar>;
  static constexpr int kCapacity = kHistory;

  // status() is kInvalidConfiguration for options CheckInsEkfOptions rejects.
  explicit InsEkf(const InsEkfOptions& options);
  Status status() const { return status_; }

  // Starts the filter at `initial` (its covariance must be symmetric positive definite:
  // kInvalidInput otherwise).  The next IMU sample predicts from initial.time_s.
  Status Initialize(const EkfInitialState<Scalar>& initial);
  bool initialized() const { return initialized_; }

  // The measurements, in the order a sensor suite delivers them.  IMU samples predict;
  // the others update, at their time of validity.  Before initialisation the filter keeps
  // the IMU samples and the latest heading, and initialises on the first GNSS fix:
  // position and velocity from the fix, roll and pitch from the accelerometer sample at
  // the fix's time (at rest or unaccelerated), yaw from the latest heading (else
  // options.initial_yaw_rad), then re-runs the IMU samples since the fix.  Reports of
  // updates (and rejections) go to `reports` when not null.  kInvalidInput for a
  // measurement valid after the latest IMU sample, or for IMU samples that go back in time
  // or leave a gap longer than options.max_imu_interval_s; kNotFinite or
  // kNotPositiveDefinite when the state or covariance stops being finite or positive.
  Status ProcessImu(const ImuSample<Scalar>& imu);
  Status ProcessGnss(const GnssSample<Scalar>& fix, InnovationReports<Scalar>* reports = nullptr);
  Status ProcessBaro(double time_s, Scalar altitude_m, InnovationReports<Scalar>* reports = nullptr);
  Status ProcessHeading(double time_s, Scalar heading_rad, InnovationReports<Scalar>* reports = nullptr);

  // The latest estimate (a default one before initialisation).
  EkfEstimate<Scalar> Estimate() const;
  // Position, velocity and Euler angles of the latest estimate only (the output stage's
  // correction), as Estimate() gives them.
  void Navigation(Vector3<Scalar>* position, Vector3<Scalar>* velocity, Vector3<Scalar>* euler) const;
  // Nominal state, error-state covariance and time of the latest step; only once
  // initialized().
  const StateVector& state() const { return At(count_ - 1).x; }
  const Covariance& covariance() const { return At(count_ - 1).P; }
  double time_s() const { return count_ > 0 ? At(count_ - 1).time_s : 0.0; }
  const InsEkfOptions& options() const { return options_; }

  // The covariance reset after injecting an attitude correction d_theta (NED axes):
  // P <- J P J^T with J = I except J_angle = I + [d_theta / 2]x (first order).
  static Matrix3<Scalar> AttitudeResetJacobian(const Vector3<Scalar>& d_theta);

 private:
  static constexpr int kMaxAidingPerStep = 8;

  // A measurement applied at a step, kept so that a re-run applies it again.
  struct Aiding {
    AidingKind kind = AidingKind::kGnssPosition;
    Vector3<Scalar> value = Vector3<Scalar>::Zero();
  };
  // One IMU step: its raw sample, the input and interval that predicted into it, and the
  // state and covariance after it and its updates.
  struct Step {
    double time_s = 0.0;
    ImuSample<Scalar> imu;
    Eigen::Matrix<Scalar, 6, 1> input = Eigen::Matrix<Scalar, 6, 1>::Zero();
    double dt = 0.0;
    StateVector x = StateVector::Zero();
    Covariance P = Covariance::Zero();
    bool has_imu = false;  // false for a step started by Initialize()
    Aiding aiding[kMaxAidingPerStep];
    int num_aiding = 0;
  };
  struct AidingItem {
    AidingKind kind;
    Vector3<Scalar> value;
  };

  // Updates the step valid at `time_s` with `n` measurements, then re-runs the later steps.
  Status ProcessAiding(double time_s, const AidingItem* items, int n, InnovationReports<Scalar>* reports);
  Status InitializeFromFix(const GnssSample<Scalar>& fix, InnovationReports<Scalar>* reports);
  // The prediction from `from` into `to` (whose input and dt are set).
  Status PredictStep(const Step& from, Step* to) const;
  // Updates a step with one measurement; gated unless `force`.
  InnovationReport<Scalar> Update(Step* step, AidingKind kind, const Vector3<Scalar>& value, bool force,
                                  Status* status) const;
  template <int M>
  InnovationReport<Scalar> UpdateWith(Step* step, AidingKind kind, const Eigen::Matrix<Scalar, M, 1>& value,
                                      const Eigen::Matrix<Scalar, M, 1>& innovation,
                                      const Eigen::Matrix<Scalar, M, kEkfErrorStates>& H,
                                      const Eigen::Matrix<Scalar, M, 1>& noise_std, Scalar gate, bool force,
                                      Status* status) const;
  // Re-runs the steps after `from` (predictions and their recorded measurements).
  Status Replay(int from);
  // The latest step valid at or before time_s, -1 if none is kept.
  int StepAt(double time_s) const;
  // kNotFinite / kNotPositiveDefinite unless the step's state and covariance are finite with
  // positive variances; floors the variances first (options.variance_floor).
  Status Check(Step* step) const;

  // History ring: step i (0 = oldest) is history_[(first_ + i) % history_length].
  Step& At(int i) { return history_[(first_ + i) % length_]; }
  const Step& At(int i) const { return history_[(first_ + i) % length_]; }
  Step& PushStep();

  InsEkfOptions options_;
  Status status_ = Status::kOk;
  Eigen::Matrix<Scalar, 1, 1> parameters_;
  Eigen::Matrix<Scalar, kEkfErrorStates, 1> variance_floor_;
  int length_ = 1;  // history_length, at most kHistory
  Step history_[kHistory];
  int first_ = 0;
  int count_ = 0;
  bool initialized_ = false;
  bool have_heading_ = false;
  Scalar latest_heading_rad_ = Scalar(0);
};

extern template class InsEkf<double, kDefaultEkfHistory>;
extern template class InsEkf<float, kDefaultEkfHistory>;
extern template class InsEkf<double, kFlightComputerEkfHistory>;
extern template class InsEkf<float, kFlightComputerEkfHistory>;

}  // namespace flight
}  // namespace heli
