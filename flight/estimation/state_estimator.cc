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
void StateEstimator<Scalar, kHistory>::BeginSample() {
  health_ = kHealthy;
  if (options_.output_time_constant_s > 0.0) withheld_correction_ *= decay_;
}

template <typename Scalar, int kHistory>
Status StateEstimator<Scalar, kHistory>::Note(Status status, const InnovationReports<Scalar>* reports) {
  if (!Ok(status)) health_ |= kEstimatorFailed;
  if (reports != nullptr) {
    for (int i = 0; i < reports->size; ++i) {
      const UpdateStatus s = reports->items[i].status;
      if (s == UpdateStatus::kRejectedByGate || s == UpdateStatus::kRejectedInvalid ||
          s == UpdateStatus::kRejectedTooOld) {
        health_ |= kAidingRejected;
      }
    }
  }
  return status;
}

template <typename Scalar, int kHistory>
Status StateEstimator<Scalar, kHistory>::ProcessImu(const ImuSample<Scalar>& imu) {
  return Note(ekf_.ProcessImu(imu), nullptr);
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
Status StateEstimator<Scalar, kHistory>::ProcessGnss(const GnssSample<Scalar>& fix,
                                                     InnovationReports<Scalar>* reports) {
  return Aiding([&](InnovationReports<Scalar>* out) { return ekf_.ProcessGnss(fix, out); }, reports);
}

template <typename Scalar, int kHistory>
Status StateEstimator<Scalar, kHistory>::ProcessBaro(double time_s, Scalar altitude_m,
                                                     InnovationReports<Scalar>* reports) {
  return Aiding([&](InnovationReports<Scalar>* out) { return ekf_.ProcessBaro(time_s, altitude_m, out); }, reports);
}

template <typename Scalar, int kHistory>
Status StateEstimator<Scalar, kHistory>::ProcessHeading(double time_s, Scalar heading_rad,
                                                        InnovationReports<Scalar>* reports) {
  return Aiding([&](InnovationReports<Scalar>* out) { return ekf_.ProcessHeading(time_s, heading_rad, out); }, reports);
}

template <typename Scalar, int kHistory>
void StateEstimator<Scalar, kHistory>::EndSample(const Input<Scalar>& last_command, State<Scalar>* estimate) {
  ekf_estimate_ = ekf_.Estimate();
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
