// What the controller reads on the flight computer: the INS/GNSS EKF (flight/estimation/ins_ekf.h)
// with its output stage, and the rotor states from the model observer
// (flight/estimation/rotor_state_observer.h).  Once per control sample: BeginSample, the
// measurements that came in, EndSample -> the estimate of the plant state.
//
// The output stage (output_time_constant_s > 0, as PX4 EKF2's EKF2_TAU_POS / EKF2_TAU_VEL):
// each aiding update's correction of position, velocity and attitude is withheld and
// released to the controller over the time constant instead of as a step at the fix;
// between fixes the output moves as the filter's prediction does.  The plant's heading is
// continuous (unwrapped), the filter's in (-pi, pi]: the estimate continues it.
//
// Faults (docs/flight.md, "Faults"): a non-finite sample never reaches the filter (an
// IMU sample is replaced by the last good one, kSensorNotFinite); missing IMU samples are
// predicted over (held input across a gap longer than the filter takes, kImuGap); no GNSS
// position accepted for aiding_timeout_s is dead reckoning (kDeadReckoning); a filter
// whose GNSS position fails the gate reset_after_rejections times in a row is reset on
// the fix, and one whose state or covariance fails its check is reset from the last good
// estimate with its covariance inflated (kEstimatorReset).  The test ratios (NIS / gate,
// as PX4's estimator_status) of the latest update of each aiding kind are kept.
//
// Flight library: templated on Scalar and the EKF's history, no allocation, no exceptions.
// SampledEstimator puts either build behind one double interface for the simulator.
#pragma once

#include "flight/control/controller_types.h"
#include "flight/estimation/ins_ekf.h"
#include "flight/estimation/rotor_state_observer.h"
#include "flight/status.h"
#include "flight/types.h"

namespace heli {
namespace flight {

struct StateEstimatorOptions {
  InsEkfOptions ekf;
  // The output stage's time constant [s]; 0: the filter's estimate as it is.
  double output_time_constant_s = 0.0;
  // The rotor-state observer's model: what the controller believes (the design parameters).
  Parameters<double> observer_parameters = Parameters<double>::Zero();
  double control_period_s = 0.01;  // between samples [s]
  int observer_substeps = 2;       // RK4 steps of the observer per period
  // The IMU's sample interval [s]: an interval above 1.5 times it is a gap (kImuGap);
  // 0: not checked.
  double nominal_imu_interval_s = 0.0;
  // No GNSS position accepted for this long [s] (time of validity): dead reckoning.
  double aiding_timeout_s = 1.0;
  // GNSS positions rejected by the gate in a row before the filter is reset on the fix
  // (PX4 EKF2 resets to GNSS when its checks fail for a timeout); 0: never.
  int reset_after_rejections = 10;
  // The factor on the last good covariance when the filter is reset from it.
  double reset_covariance_inflation = 4.0;
};

// The test ratio of each aiding kind, indexed by AidingKind.
inline constexpr int kNumAidingKinds = 4;

template <typename Scalar, int kHistory = kDefaultEkfHistory>
class StateEstimator {
 public:
  // `start`: the state the observer starts from and the heading the estimate continues.
  StateEstimator(const StateEstimatorOptions& options, const State<Scalar>& start);
  Status status() const { return ekf_.status(); }

  // Starts the filter at `initial` (InsEkf::Initialize).
  Status Initialize(const EkfInitialState<Scalar>& initial);

  // The start of a control sample: the output stage's withheld correction decays over the
  // period.
  void BeginSample();
  // The measurements of the sample, as InsEkf takes them (aiding through the output stage).
  Status ProcessImu(const ImuSample<Scalar>& imu);
  Status ProcessGnss(const GnssSample<Scalar>& fix, InnovationReports<Scalar>* reports = nullptr);
  Status ProcessBaro(double time_s, Scalar altitude_m, InnovationReports<Scalar>* reports = nullptr);
  Status ProcessHeading(double time_s, Scalar heading_rad, InnovationReports<Scalar>* reports = nullptr);
  // The end of the sample: the estimate the controller reads (the filter's output with the
  // rotor states of the observer, advanced with `last_command`, the saturated command sent
  // at the previous sample).
  void EndSample(const Input<Scalar>& last_command, State<Scalar>* estimate);

  // The filter's estimate at the last EndSample (its heading continued).
  const EkfEstimate<Scalar>& ekf_estimate() const { return ekf_estimate_; }
  const State<Scalar>& estimate() const { return estimate_; }
  const InsEkf<Scalar, kHistory>& ekf() const { return ekf_; }
  // kAidingRejected, kEstimatorFailed, kSensorNotFinite, kImuGap, kDeadReckoning,
  // kEstimatorReset: what the sample met.
  HealthFlags health() const { return health_; }
  // NIS / gate of the latest update of each aiding kind (> 1: rejected); 0 before any.
  const Vector4<Scalar>& test_ratios() const { return test_ratios_; }
  // Resets of the divergence detector so far.
  int resets() const { return resets_; }

 private:
  // An aiding measurement through the output stage: the estimate at the filter's time
  // before and after it (a late fix is replayed up to that time) differ by the update's
  // correction alone, which is withheld.
  template <class Process>
  Status Aiding(const Process& process, InnovationReports<Scalar>* reports);
  Status Note(Status status, const InnovationReports<Scalar>* reports);
  // Starts the filter again at `state` (through the output stage, as an update).
  Status Reset(const EkfInitialState<Scalar>& state);
  // A failed filter (kNotFinite, kNotPositiveDefinite) reset from last_good_: kOk if it was.
  Status Recover(Status status);
  // True (flagged) for a measurement valid after the latest IMU sample: dropped.
  bool AfterLatestImu(double time_s);
  // The current estimate with its covariance, as a state to start from.
  EkfInitialState<Scalar> CurrentState() const;
  // `e` (an estimate of the filter's latest step) as a state to start from.
  EkfInitialState<Scalar> StateOf(const EkfEstimate<Scalar>& e) const;

  StateEstimatorOptions options_;
  InsEkf<Scalar, kHistory> ekf_;
  RotorStateObserver<Scalar> observer_;
  Scalar decay_;  // exp(-period / tau) of the output stage
  bool first_sample_ = true;
  State<Scalar> estimate_;
  EkfEstimate<Scalar> ekf_estimate_;
  // The output stage: the part of the updates' corrections not yet released to the
  // controller, [position (3), velocity (3), roll-pitch-yaw (3)].
  Eigen::Matrix<Scalar, 9, 1> withheld_correction_ = Eigen::Matrix<Scalar, 9, 1>::Zero();
  HealthFlags health_ = kHealthy;
  Vector4<Scalar> test_ratios_ = Vector4<Scalar>::Zero();
  ImuSample<Scalar> last_good_imu_;
  bool have_good_imu_ = false;
  double last_gnss_accepted_s_ = 0.0;  // time of validity of the last GNSS position accepted
  int consecutive_rejections_ = 0;     // GNSS positions rejected by the gate in a row
  int resets_ = 0;
  EkfInitialState<Scalar> last_good_;  // at the last healthy EndSample
  bool have_last_good_ = false;
};

extern template class StateEstimator<double, kDefaultEkfHistory>;
extern template class StateEstimator<float, kDefaultEkfHistory>;
extern template class StateEstimator<double, kFlightComputerEkfHistory>;
extern template class StateEstimator<float, kFlightComputerEkfHistory>;

// A StateEstimator behind one interface in double, whatever Scalar runs inside (exact for
// double, rounding for float): what the simulator flies.
class SampledEstimator {
 public:
  virtual ~SampledEstimator() = default;
  virtual Precision precision() const = 0;
  virtual Status status() const = 0;
  virtual Status Initialize(const EkfInitialState<double>& initial) = 0;
  virtual void BeginSample() = 0;
  virtual Status ProcessImu(const ImuSample<double>& imu) = 0;
  virtual Status ProcessGnss(const GnssSample<double>& fix, InnovationReports<double>* reports) = 0;
  virtual Status ProcessBaro(double time_s, double altitude_m, InnovationReports<double>* reports) = 0;
  virtual Status ProcessHeading(double time_s, double heading_rad, InnovationReports<double>* reports) = 0;
  virtual void EndSample(const Input<double>& last_command, State<double>* estimate) = 0;
  virtual EkfEstimate<double> ekf_estimate() const = 0;
  virtual HealthFlags health() const = 0;
  virtual Vector4<double> test_ratios() const = 0;
  virtual int resets() const = 0;
};

template <typename Scalar>
class SampledEstimatorOf final : public SampledEstimator {
 public:
  SampledEstimatorOf(const StateEstimatorOptions& options, const State<double>& start)
      : estimator_(options, start.template cast<Scalar>()) {}

  Precision precision() const override {
    return sizeof(Scalar) < sizeof(double) ? Precision::kFloat : Precision::kDouble;
  }
  Status status() const override { return estimator_.status(); }
  Status Initialize(const EkfInitialState<double>& initial) override;
  void BeginSample() override { estimator_.BeginSample(); }
  Status ProcessImu(const ImuSample<double>& imu) override;
  Status ProcessGnss(const GnssSample<double>& fix, InnovationReports<double>* reports) override;
  Status ProcessBaro(double time_s, double altitude_m, InnovationReports<double>* reports) override;
  Status ProcessHeading(double time_s, double heading_rad, InnovationReports<double>* reports) override;
  void EndSample(const Input<double>& last_command, State<double>* estimate) override;
  EkfEstimate<double> ekf_estimate() const override;
  HealthFlags health() const override { return estimator_.health(); }
  Vector4<double> test_ratios() const override { return estimator_.test_ratios().template cast<double>(); }
  int resets() const override { return estimator_.resets(); }

  const StateEstimator<Scalar>& estimator() const { return estimator_; }

 private:
  StateEstimator<Scalar> estimator_;
};

extern template class SampledEstimatorOf<double>;
extern template class SampledEstimatorOf<float>;

}  // namespace flight
}  // namespace heli
