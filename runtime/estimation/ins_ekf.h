// The strapdown INS/GNSS error-state EKF on the ground side: the filter is the flight
// library's (flight/estimation/ins_ekf.h, which documents it); here its options' validation with
// messages, its tuning from a sensor suite, and an InsEkf that takes the simulated
// sensors' measurements and turns the flight library's status codes into InputError and
// NumericalError.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "flight/estimation/ins_ekf.h"
#include "runtime/estimation/sensors.h"
#include "runtime/model/plant_types.h"

namespace heli {

using flight::AidingKind;
using flight::AidingName;
using flight::InsEkfOptions;
using flight::UpdateStatus;
using flight::UpdateStatusName;
using EkfStateVector = flight::EkfState<double>;
using EkfCovariance = flight::EkfCovariance<double>;
using InnovationReport = flight::InnovationReport<double>;
using InsEkfEstimate = flight::EkfEstimate<double>;
using InsEkfInitialState = flight::EkfInitialState<double>;
using flight::EstimatedPlantState;

// Throws InputError naming the field if a value is out of range.
void ValidateEstimatorOptions(const InsEkfOptions& options);

// The filter tuned to a sensor suite: its process noise from the IMU's densities and its
// measurement noise from the sensors' standard deviations (GNSS position: the white and the
// correlated part together, hypot(white, correlated); floored, for ideal sensors,
// at 1e-5 rad/s/sqrt(Hz), 1e-4 m/s^2/sqrt(Hz), 0.01 m, 0.01 m/s, 0.001 rad).
InsEkfOptions EstimatorOptionsFor(const SensorOptions& sensors, double gravity_mps2);

// Diagonal initial covariance: the given position, velocity, tilt and yaw standard
// deviations, the bias ones of `options`.
EkfCovariance InitialCovariance(const InsEkfOptions& options, const Eigen::Vector3d& position_std_m,
                                const Eigen::Vector3d& velocity_std_mps, double tilt_std_rad, double yaw_std_rad);

// Throws for a failed status of the flight library's estimator: InputError for input out
// of order (kInvalidInput), NumericalError for the rest; `what` says which measurement
// at which time.
void ThrowIfEstimatorFailed(flight::Status status, const std::string& what);

class InsEkf {
 public:
  // Throws InputError on invalid options.
  explicit InsEkf(const InsEkfOptions& options);

  // Starts the filter at `initial` (its covariance must be symmetric positive definite:
  // InputError otherwise).  The next IMU sample predicts from initial.time_s.
  void Initialize(const InsEkfInitialState& initial);
  bool initialized() const { return filter_->initialized(); }

  // Everything a SensorSuite delivers, in the order it delivers it (flight::InsEkf's
  // ProcessImu, ProcessGnss, ...).  Reports of updates (and rejections) are appended to
  // `reports` when not null.  Throws NumericalError if the state or covariance stops
  // being finite or positive, and InputError for a measurement valid after the latest IMU
  // sample, or for IMU samples that go back in time or leave a gap longer than
  // options.max_imu_interval_s.
  void Process(const Measurement& measurement, std::vector<InnovationReport>* reports = nullptr);

  // The latest estimate (a default one before initialisation).
  InsEkfEstimate Estimate() const { return filter_->Estimate(); }
  // Nominal state, error-state covariance and time of the latest step; only once
  // initialized().
  const EkfStateVector& state() const { return filter_->state(); }
  const EkfCovariance& covariance() const { return filter_->covariance(); }
  double time_s() const { return filter_->time_s(); }
  const InsEkfOptions& options() const { return filter_->options(); }

  static Eigen::Matrix3d AttitudeResetJacobian(const Eigen::Vector3d& d_theta) {
    return flight::InsEkf<double>::AttitudeResetJacobian(d_theta);
  }

 private:
  std::unique_ptr<flight::InsEkf<double>> filter_;  // on the heap once: its history is 160 KB
};

}  // namespace heli
