#include "flight/estimation/state_estimator.h"

#include <cmath>

#include "flight/angles.h"

namespace heli {
namespace flight {
namespace {

namespace st = plant::state;

template <typename To, typename From>
InnovationReports<To> CastReports(const InnovationReports<From>& from) {
  InnovationReports<To> to;
  for (int i = 0; i < from.size; ++i) {
    const InnovationReport<From>& f = from.items[i];
    InnovationReport<To>& t = to.items[i];
    t.kind = f.kind;
    t.time_s = f.time_s;
    t.status = f.status;
    t.size = f.size;
    t.innovation = f.innovation.template cast<To>();
    t.innovation_std = f.innovation_std.template cast<To>();
    t.nis = To(f.nis);
    t.gate = To(f.gate);
  }
  to.size = from.size;
  return to;
}

template <typename To, typename From>
EkfEstimate<To> CastEstimate(const EkfEstimate<From>& f) {
  EkfEstimate<To> t;
  t.time_s = f.time_s;
  t.position_ned_m = f.position_ned_m.template cast<To>();
  t.velocity_ned_mps = f.velocity_ned_mps.template cast<To>();
  t.quaternion = f.quaternion.template cast<To>();
  t.euler_rad = f.euler_rad.template cast<To>();
  t.body_rate_rad_s = f.body_rate_rad_s.template cast<To>();
  t.gyro_bias_rad_s = f.gyro_bias_rad_s.template cast<To>();
  t.accel_bias_mps2 = f.accel_bias_mps2.template cast<To>();
  t.baro_bias_m = To(f.baro_bias_m);
  t.covariance = f.covariance.template cast<To>();
  t.euler_covariance = f.euler_covariance.template cast<To>();
  return t;
}

}  // namespace

template <typename Scalar, int kHistory>
StateEstimator<Scalar, kHistory>::StateEstimator(const StateEstimatorOptions& options, const State<Scalar>& start)
    : options_(options),
      ekf_(options.ekf),
      observer_(options.observer_parameters, start),
      decay_(options.output_time_constant_s > 0.0
                 ? Scalar(std::exp(-options.control_period_s / options.output_time_constant_s))
                 : Scalar(0)),
      estimate_(start) {}

template <typename Scalar, int kHistory>
Status StateEstimator<Scalar, kHistory>::Initialize(const EkfInitialState<Scalar>& initial) {
  const Status status = ekf_.Initialize(initial);
  if (Ok(status)) {
    last_gnss_accepted_s_ = initial.time_s;
    last_good_ = initial;
    have_last_good_ = true;
  }
  return status;
}

template <typename Scalar, int kHistory>
void StateEstimator<Scalar, kHistory>::BeginSample() {
  health_ = kHealthy;
  if (options_.output_time_constant_s > 0.0) withheld_correction_ *= decay_;
}

template <typename Scalar, int kHistory>
Status StateEstimator<Scalar, kHistory>::Note(Status status, const InnovationReports<Scalar>* reports) {
  if (!Ok(status)) health_ |= kEstimatorFailed;
  if (reports != nullptr) {
    for (int i = 0; i < reports->size; ++i) {
      const InnovationReport<Scalar>& r = reports->items[i];
      const UpdateStatus s = r.status;
      if (s == UpdateStatus::kRejectedByGate || s == UpdateStatus::kRejectedInvalid ||
          s == UpdateStatus::kRejectedTooOld) {
        health_ |= kAidingRejected;
      }
      if ((s == UpdateStatus::kAccepted || s == UpdateStatus::kRejectedByGate) && r.gate > Scalar(0)) {
        test_ratios_(static_cast<int>(r.kind)) = r.nis / r.gate;
      }
      if (r.kind == AidingKind::kGnssPosition) {
        if (s == UpdateStatus::kAccepted) {
          last_gnss_accepted_s_ = r.time_s > last_gnss_accepted_s_ ? r.time_s : last_gnss_accepted_s_;
          consecutive_rejections_ = 0;
        } else if (s == UpdateStatus::kRejectedByGate) {
          ++consecutive_rejections_;
        }
      }
    }
  }
  return status;
}

template <typename Scalar, int kHistory>
EkfInitialState<Scalar> StateEstimator<Scalar, kHistory>::CurrentState() const {
  return StateOf(ekf_.Estimate());
}

template <typename Scalar, int kHistory>
EkfInitialState<Scalar> StateEstimator<Scalar, kHistory>::StateOf(const EkfEstimate<Scalar>& e) const {
  EkfInitialState<Scalar> s;
  s.time_s = ekf_.time_s();
  s.position_ned_m = e.position_ned_m;
  s.velocity_ned_mps = e.velocity_ned_mps;
  s.euler_rad = e.euler_rad;
  s.gyro_bias_rad_s = e.gyro_bias_rad_s;
  s.accel_bias_mps2 = e.accel_bias_mps2;
  s.baro_bias_m = e.baro_bias_m;
  s.covariance = e.covariance;
  return s;
}

template <typename Scalar, int kHistory>
Status StateEstimator<Scalar, kHistory>::Reset(const EkfInitialState<Scalar>& state) {
  InnovationReports<Scalar> none;
  const Status status = Aiding([&](InnovationReports<Scalar>*) { return ekf_.Initialize(state); }, &none);
  if (!Ok(status)) return status;
  health_ |= kEstimatorReset;
  ++resets_;
  consecutive_rejections_ = 0;
  return Status::kOk;
}

template <typename Scalar, int kHistory>
Status StateEstimator<Scalar, kHistory>::Recover(Status status) {
  if (status != Status::kNotFinite && status != Status::kNotPositiveDefinite) return status;
  if (!have_last_good_) return status;
  EkfInitialState<Scalar> state = last_good_;
  state.covariance *= Scalar(options_.reset_covariance_inflation);
  // The output stage measures the reset against a non-finite estimate: start it afresh.
  withheld_correction_.setZero();
  const Status reset = ekf_.Initialize(state);
  if (!Ok(reset)) return status;
  health_ |= kEstimatorReset;
  ++resets_;
  consecutive_rejections_ = 0;
  return Status::kOk;
}

template <typename Scalar, int kHistory>
Status StateEstimator<Scalar, kHistory>::ProcessImu(const ImuSample<Scalar>& sample) {
  if (!std::isfinite(sample.time_s)) {
    health_ |= kSensorNotFinite;
    return Status::kOk;  // no time to hold a sample at: dropped
  }
  ImuSample<Scalar> imu = sample;
  if (!imu.gyro_rad_s.allFinite() || !imu.accel_mps2.allFinite()) {
    health_ |= kSensorNotFinite;
    if (!have_good_imu_) return Status::kOk;
    imu.gyro_rad_s = last_good_imu_.gyro_rad_s;
    imu.accel_mps2 = last_good_imu_.accel_mps2;
  } else {
    last_good_imu_ = imu;
    have_good_imu_ = true;
  }
  if (ekf_.initialized()) {
    const double dt = imu.time_s - ekf_.time_s();
    if (options_.nominal_imu_interval_s > 0.0 && dt > 1.5 * options_.nominal_imu_interval_s) health_ |= kImuGap;
    // A gap longer than the filter predicts over: bridged with the last good sample, held,
    // at the nominal interval (or the longest the filter takes).
    const double max_dt = ekf_.options().max_imu_interval_s;
    if (dt > max_dt && have_good_imu_) {
      health_ |= kImuGap;
      const double h = options_.nominal_imu_interval_s > 0.0 && options_.nominal_imu_interval_s < max_dt
                           ? options_.nominal_imu_interval_s
                           : 0.5 * max_dt;
      ImuSample<Scalar> held = last_good_imu_;
      constexpr int kMaxBridgeSteps = 100000;
      for (int k = 1; k < kMaxBridgeSteps && imu.time_s - ekf_.time_s() > max_dt; ++k) {
        held.time_s = ekf_.time_s() + h;
        const Status status = Recover(Note(ekf_.ProcessImu(held), nullptr));
        if (!Ok(status)) return status;
      }
    }
  }
  return Recover(Note(ekf_.ProcessImu(imu), nullptr));
}

template <typename Scalar, int kHistory>
template <class Process>
Status StateEstimator<Scalar, kHistory>::Aiding(const Process& process, InnovationReports<Scalar>* reports) {
  InnovationReports<Scalar> local;
  InnovationReports<Scalar>* out = reports != nullptr ? reports : &local;
  if (!(options_.output_time_constant_s > 0.0)) return Note(process(out), out);
  Vector3<Scalar> position_before, velocity_before, euler_before, position_after, velocity_after, euler_after;
  ekf_.Navigation(&position_before, &velocity_before, &euler_before);
  const Status status = process(out);
  ekf_.Navigation(&position_after, &velocity_after, &euler_after);
  withheld_correction_.template segment<3>(0) += position_after - position_before;
  withheld_correction_.template segment<3>(3) += velocity_after - velocity_before;
  Vector3<Scalar> attitude = euler_after - euler_before;
  attitude(2) = WrapAngle(attitude(2));
  withheld_correction_.template segment<3>(6) += attitude;
  return Note(status, out);
}

template <typename Scalar, int kHistory>
bool StateEstimator<Scalar, kHistory>::AfterLatestImu(double time_s) {
  if (!ekf_.initialized() || !(time_s > ekf_.time_s() + SampleTimeTolerance(time_s))) return false;
  // Valid after the latest IMU sample: samples are missing (a dropout); the filter cannot
  // go there before the IMU does.
  health_ |= kAidingRejected | kImuGap;
  return true;
}

template <typename Scalar, int kHistory>
Status StateEstimator<Scalar, kHistory>::ProcessGnss(const GnssSample<Scalar>& fix,
                                                     InnovationReports<Scalar>* reports) {
  if (!std::isfinite(fix.time_s) || !fix.position_ned_m.allFinite() || !fix.velocity_ned_mps.allFinite()) {
    health_ |= kSensorNotFinite;
    if (reports != nullptr) reports->size = 0;
    return Status::kOk;  // never reaches the filter
  }
  if (AfterLatestImu(fix.time_s)) return Status::kOk;
  const Status status =
      Recover(Aiding([&](InnovationReports<Scalar>* out) { return ekf_.ProcessGnss(fix, out); }, reports));
  if (!Ok(status) || options_.reset_after_rejections <= 0 ||
      consecutive_rejections_ < options_.reset_after_rejections) {
    return status;
  }
  // The filter disagrees with GNSS for longer than noise explains: start it again on the
  // fix (carried to the filter's time), position and velocity with the fix's variances.
  EkfInitialState<Scalar> state = CurrentState();
  const Scalar lag = Scalar(state.time_s - fix.time_s);
  state.position_ned_m = fix.position_ned_m + lag * fix.velocity_ned_mps;
  state.velocity_ned_mps = fix.velocity_ned_mps;
  const InsEkfOptions& e = ekf_.options();
  Eigen::Matrix<Scalar, 6, 1> variance;
  variance << Scalar(e.gnss_position_std_horizontal_m), Scalar(e.gnss_position_std_horizontal_m),
      Scalar(e.gnss_position_std_vertical_m), Scalar(e.gnss_velocity_std_horizontal_mps),
      Scalar(e.gnss_velocity_std_horizontal_mps), Scalar(e.gnss_velocity_std_vertical_mps);
  state.covariance.template topRows<6>().setZero();
  state.covariance.template leftCols<6>().setZero();
  state.covariance.template topLeftCorner<6, 6>() = variance.cwiseAbs2().asDiagonal();
  return Reset(state);
}

template <typename Scalar, int kHistory>
Status StateEstimator<Scalar, kHistory>::ProcessBaro(double time_s, Scalar altitude_m,
                                                     InnovationReports<Scalar>* reports) {
  if (!std::isfinite(time_s) || !std::isfinite(altitude_m)) {
    health_ |= kSensorNotFinite;
    if (reports != nullptr) reports->size = 0;
    return Status::kOk;
  }
  if (AfterLatestImu(time_s)) return Status::kOk;
  return Recover(
      Aiding([&](InnovationReports<Scalar>* out) { return ekf_.ProcessBaro(time_s, altitude_m, out); }, reports));
}

template <typename Scalar, int kHistory>
Status StateEstimator<Scalar, kHistory>::ProcessHeading(double time_s, Scalar heading_rad,
                                                        InnovationReports<Scalar>* reports) {
  if (!std::isfinite(time_s) || !std::isfinite(heading_rad)) {
    health_ |= kSensorNotFinite;
    if (reports != nullptr) reports->size = 0;
    return Status::kOk;
  }
  if (AfterLatestImu(time_s)) return Status::kOk;
  return Recover(
      Aiding([&](InnovationReports<Scalar>* out) { return ekf_.ProcessHeading(time_s, heading_rad, out); }, reports));
}

template <typename Scalar, int kHistory>
void StateEstimator<Scalar, kHistory>::EndSample(const Input<Scalar>& last_command, State<Scalar>* estimate) {
  ekf_estimate_ = ekf_.Estimate();
  if (ekf_.initialized() && ekf_.time_s() - last_gnss_accepted_s_ > options_.aiding_timeout_s) {
    health_ |= kDeadReckoning;
  }
  if (ekf_.initialized() && !(health_ & kEstimatorFailed)) {
    last_good_ = StateOf(ekf_estimate_);  // before the yaw is unwrapped below, as CurrentState() gives it
    have_last_good_ = true;
  }
  ekf_estimate_.euler_rad(2) =
      estimate_(st::kYaw) + WrapAngle(Scalar(ekf_estimate_.euler_rad(2) - estimate_(st::kYaw)));
  EkfEstimate<Scalar> output = ekf_estimate_;
  if (options_.output_time_constant_s > 0.0) {
    output.position_ned_m -= withheld_correction_.template segment<3>(0);
    output.velocity_ned_mps -= withheld_correction_.template segment<3>(3);
    output.euler_rad -= withheld_correction_.template segment<3>(6);
  }
  const State<Scalar> navigation = EstimatedPlantState(output, estimate_);
  if (!first_sample_)
    observer_.Advance(navigation, last_command, options_.control_period_s, options_.observer_substeps);
  first_sample_ = false;
  estimate_ = observer_.Complete(navigation);
  *estimate = estimate_;
}

template class StateEstimator<double, kDefaultEkfHistory>;
template class StateEstimator<float, kDefaultEkfHistory>;
template class StateEstimator<double, kFlightComputerEkfHistory>;
template class StateEstimator<float, kFlightComputerEkfHistory>;

template <typename Scalar>
Status SampledEstimatorOf<Scalar>::Initialize(const EkfInitialState<double>& i) {
  EkfInitialState<Scalar> s;
  s.time_s = i.time_s;
  s.position_ned_m = i.position_ned_m.template cast<Scalar>();
  s.velocity_ned_mps = i.velocity_ned_mps.template cast<Scalar>();
  s.euler_rad = i.euler_rad.template cast<Scalar>();
  s.gyro_bias_rad_s = i.gyro_bias_rad_s.template cast<Scalar>();
  s.accel_bias_mps2 = i.accel_bias_mps2.template cast<Scalar>();
  s.baro_bias_m = Scalar(i.baro_bias_m);
  s.covariance = i.covariance.template cast<Scalar>();
  return estimator_.Initialize(s);
}

template <typename Scalar>
Status SampledEstimatorOf<Scalar>::ProcessImu(const ImuSample<double>& imu) {
  ImuSample<Scalar> s;
  s.time_s = imu.time_s;
  s.gyro_rad_s = imu.gyro_rad_s.template cast<Scalar>();
  s.accel_mps2 = imu.accel_mps2.template cast<Scalar>();
  return estimator_.ProcessImu(s);
}

template <typename Scalar>
Status SampledEstimatorOf<Scalar>::ProcessGnss(const GnssSample<double>& fix, InnovationReports<double>* reports) {
  GnssSample<Scalar> s;
  s.time_s = fix.time_s;
  s.position_ned_m = fix.position_ned_m.template cast<Scalar>();
  s.velocity_ned_mps = fix.velocity_ned_mps.template cast<Scalar>();
  InnovationReports<Scalar> out;
  const Status status = estimator_.ProcessGnss(s, &out);
  if (reports != nullptr) *reports = CastReports<double>(out);
  return status;
}

template <typename Scalar>
Status SampledEstimatorOf<Scalar>::ProcessBaro(double time_s, double altitude_m, InnovationReports<double>* reports) {
  InnovationReports<Scalar> out;
  const Status status = estimator_.ProcessBaro(time_s, Scalar(altitude_m), &out);
  if (reports != nullptr) *reports = CastReports<double>(out);
  return status;
}

template <typename Scalar>
Status SampledEstimatorOf<Scalar>::ProcessHeading(double time_s, double heading_rad,
                                                  InnovationReports<double>* reports) {
  InnovationReports<Scalar> out;
  const Status status = estimator_.ProcessHeading(time_s, Scalar(heading_rad), &out);
  if (reports != nullptr) *reports = CastReports<double>(out);
  return status;
}

template <typename Scalar>
void SampledEstimatorOf<Scalar>::EndSample(const Input<double>& last_command, State<double>* estimate) {
  State<Scalar> x;
  estimator_.EndSample(last_command.template cast<Scalar>(), &x);
  *estimate = x.template cast<double>();
}

template <typename Scalar>
EkfEstimate<double> SampledEstimatorOf<Scalar>::ekf_estimate() const {
  return CastEstimate<double>(estimator_.ekf_estimate());
}

template class SampledEstimatorOf<double>;
template class SampledEstimatorOf<float>;

}  // namespace flight
}  // namespace heli
