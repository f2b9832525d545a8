// Strapdown INS/GNSS error-state extended Kalman filter.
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
#pragma once

#include <Eigen/Core>
#include <array>
#include <utility>
#include <vector>

#include "generated/ins_ekf/model_info.h"
#include "runtime/estimation/sensors.h"
#include "runtime/model/plant_types.h"

namespace heli {

namespace ekf = gen::ins_ekf;

inline constexpr int kEkfStates = ekf::state::kSize;             // 17
inline constexpr int kEkfErrorStates = ekf::error_state::kSize;  // 16
inline constexpr int kEkfNoise = ekf::noise::kSize;              // 13

using EkfStateVector = Eigen::Matrix<double, kEkfStates, 1>;
using EkfCovariance = Eigen::Matrix<double, kEkfErrorStates, kEkfErrorStates>;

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

  // IMU steps kept for delayed measurements (0.64 s at 100 Hz).
  int history_length = 64;
  // Longest interval between IMU samples that is predicted over.
  double max_imu_interval_s = 0.1;
};

// Throws InputError naming the field if a value is out of range.
void ValidateEstimatorOptions(const InsEkfOptions& options);

// The filter tuned to a sensor suite: its process noise from the IMU's densities and its
// measurement noise from the sensors' standard deviations (GNSS position: the white and the
// correlated part together, hypot(white, correlated); floored, for ideal sensors,
// at 1e-5 rad/s/sqrt(Hz), 1e-4 m/s^2/sqrt(Hz), 0.01 m, 0.01 m/s, 0.001 rad).
InsEkfOptions EstimatorOptionsFor(const SensorOptions& sensors, double gravity_mps2);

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

// One measurement update: innovation z - h(x) (heading wrapped), its standard deviation
// sqrt(diag S), the normalised innovation squared nu^T S^-1 nu and the gate.
struct InnovationReport {
  AidingKind kind = AidingKind::kGnssPosition;
  double time_s = 0.0;  // time of validity
  UpdateStatus status = UpdateStatus::kNotInitialized;
  int size = 0;  // components used of the vectors below
  Eigen::Vector3d innovation = Eigen::Vector3d::Zero();
  Eigen::Vector3d innovation_std = Eigen::Vector3d::Zero();
  double nis = 0.0;
  double gate = 0.0;
};

// What a controller reads.
struct InsEkfEstimate {
  double time_s = 0.0;
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ned_mps = Eigen::Vector3d::Zero();
  Eigen::Vector4d quaternion = Eigen::Vector4d(1.0, 0.0, 0.0, 0.0);  // body to NED, [w, x, y, z]
  Eigen::Vector3d euler_rad = Eigen::Vector3d::Zero();               // roll, pitch, yaw (Z-Y-X)
  Eigen::Vector3d body_rate_rad_s = Eigen::Vector3d::Zero();         // last gyro sample minus bias
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_mps2 = Eigen::Vector3d::Zero();
  double baro_bias_m = 0.0;
  EkfCovariance covariance = EkfCovariance::Zero();            // error state
  Eigen::Matrix3d euler_covariance = Eigen::Matrix3d::Zero();  // of euler_rad
};

// `unestimated` with the estimated components put in: position, velocity, Euler angles,
// body rates.  The rest (flapping, flybar, gyro integrator) is taken from `unestimated`.
StateVector EstimatedPlantState(const InsEkfEstimate& estimate, const StateVector& unestimated);

struct InsEkfInitialState {
  double time_s = 0.0;
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ned_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d euler_rad = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_mps2 = Eigen::Vector3d::Zero();
  double baro_bias_m = 0.0;
  EkfCovariance covariance = EkfCovariance::Identity();
};

// Diagonal initial covariance: the given position, velocity, tilt and yaw standard
// deviations, the bias ones of `options`.
EkfCovariance InitialCovariance(const InsEkfOptions& options, const Eigen::Vector3d& position_std_m,
                                const Eigen::Vector3d& velocity_std_mps, double tilt_std_rad, double yaw_std_rad);

class InsEkf {
 public:
  // Throws InputError on invalid options.
  explicit InsEkf(const InsEkfOptions& options);

  // Starts the filter at `initial` (its covariance must be symmetric positive definite:
  // InputError otherwise).  The next IMU sample predicts from initial.time_s.
  void Initialize(const InsEkfInitialState& initial);
  bool initialized() const { return initialized_; }

  // Everything a SensorSuite delivers, in the order it delivers it.  IMU samples
  // predict; the others update, at their time of validity.  Before initialisation the
  // filter keeps the IMU samples and the latest heading, and initialises on the first
  // GNSS fix: position and velocity from the fix, roll and pitch from the accelerometer
  // sample at the fix's time (at rest or unaccelerated), yaw from the latest heading
  // (else options.initial_yaw_rad), then re-runs the IMU samples since the fix.
  // Reports of updates (and rejections) are appended to `reports` when not null.
  // Throws NumericalError if the state or covariance stops being finite or positive, and
  // InputError for a measurement valid after the latest IMU sample, or for IMU samples
  // that go back in time or leave a gap longer than options.max_imu_interval_s.
  void Process(const Measurement& measurement, std::vector<InnovationReport>* reports = nullptr);

  // The latest estimate (a default one before initialisation).
  InsEkfEstimate Estimate() const;
  // Nominal state, error-state covariance and time of the latest step; only once
  // initialized().
  const EkfStateVector& state() const;
  const EkfCovariance& covariance() const;
  double time_s() const;
  const InsEkfOptions& options() const { return options_; }

  // The covariance reset after injecting an attitude correction d_theta (NED axes):
  // P <- J P J^T with J = I except J_angle = I + [d_theta / 2]x (first order).
  static Eigen::Matrix3d AttitudeResetJacobian(const Eigen::Vector3d& d_theta);

 private:
  static constexpr int kMaxAidingPerStep = 8;

  // A measurement applied at a step, kept so that a re-run applies it again.
  struct Aiding {
    AidingKind kind = AidingKind::kGnssPosition;
    Eigen::Vector3d value = Eigen::Vector3d::Zero();
  };
  // One IMU step: its raw sample, the input and interval that predicted into it, and the
  // state and covariance after it and its updates.
  struct Step {
    double time_s = 0.0;
    ImuMeasurement imu;
    Eigen::Matrix<double, 6, 1> input = Eigen::Matrix<double, 6, 1>::Zero();
    double dt = 0.0;
    EkfStateVector x = EkfStateVector::Zero();
    EkfCovariance P = EkfCovariance::Zero();
    bool has_imu = false;  // false for a step started by Initialize()
    std::array<Aiding, kMaxAidingPerStep> aiding;
    int num_aiding = 0;
  };

  void ProcessImu(const ImuMeasurement& imu);
  // Updates the step valid at `time_s` with `n` measurements, then re-runs the later steps.
  void ProcessAiding(double time_s, const std::pair<AidingKind, Eigen::Vector3d>* items, int n,
                     std::vector<InnovationReport>* reports);
  void InitializeFromFix(const GnssMeasurement& fix, std::vector<InnovationReport>* reports);
  // The prediction from `from` into `to` (whose input and dt are set).
  void PredictStep(const Step& from, Step* to) const;
  // Updates a step with one measurement; gated unless `force`.
  InnovationReport Update(Step* step, AidingKind kind, const Eigen::Vector3d& value, bool force) const;
  template <int M>
  InnovationReport UpdateWith(Step* step, AidingKind kind, const Eigen::Matrix<double, M, 1>& value,
                              const Eigen::Matrix<double, M, 1>& innovation,
                              const Eigen::Matrix<double, M, kEkfErrorStates>& H,
                              const Eigen::Matrix<double, M, 1>& noise_std, double gate, bool force) const;
  // Re-runs the steps after `from` (predictions and their recorded measurements).
  void Replay(int from);
  // The latest step valid at or before time_s, -1 if none is kept.
  int StepAt(double time_s) const;
  void Check(const Step& step, const char* where) const;

  // History ring: step i (0 = oldest) is history_[(first_ + i) % capacity].
  Step& At(int i) { return history_[(first_ + i) % history_.size()]; }
  const Step& At(int i) const { return history_[(first_ + i) % history_.size()]; }
  Step& PushStep();

  InsEkfOptions options_;
  Eigen::Matrix<double, 1, 1> parameters_;
  std::vector<Step> history_;
  size_t first_ = 0;
  int count_ = 0;
  bool initialized_ = false;
  bool have_heading_ = false;
  double latest_heading_rad_ = 0.0;
};

}  // namespace heli
