// The ground side's sensor measurements (runtime/estimation/sensors.h) as the flight
// library's samples, in double or float: the one conversion, used by the ground-side EKF
// and estimation loop and by the tests that drive flight/'s filter in float.
#pragma once

#include <variant>

#include "flight/estimation/ins_ekf.h"
#include "flight/status.h"
#include "runtime/estimation/sensors.h"

namespace heli {

template <typename Scalar>
flight::ImuSample<Scalar> ToFlightSample(const ImuMeasurement& imu) {
  flight::ImuSample<Scalar> s;
  s.time_s = imu.time_s;
  s.gyro_rad_s = imu.gyro_rad_s.cast<Scalar>();
  s.accel_mps2 = imu.accel_mps2.cast<Scalar>();
  return s;
}

template <typename Scalar>
flight::GnssSample<Scalar> ToFlightSample(const GnssMeasurement& fix) {
  flight::GnssSample<Scalar> s;
  s.time_s = fix.time_s;
  s.position_ned_m = fix.position_ned_m.cast<Scalar>();
  s.velocity_ned_mps = fix.velocity_ned_mps.cast<Scalar>();
  return s;
}

// One measurement into a flight-library estimator in `Scalar` (flight::InsEkf,
// flight::StateEstimator, flight::SampledEstimator: each has ProcessImu, ProcessGnss,
// ProcessBaro and ProcessHeading); the updates' reports go to `reports`.  Allocates nothing.
template <typename Scalar, typename Estimator>
flight::Status ProcessMeasurement(const Measurement& measurement, Estimator* estimator,
                                  flight::InnovationReports<Scalar>* reports) {
  if (const auto* imu = std::get_if<ImuMeasurement>(&measurement)) {
    return estimator->ProcessImu(ToFlightSample<Scalar>(*imu));
  }
  if (const auto* fix = std::get_if<GnssMeasurement>(&measurement)) {
    return estimator->ProcessGnss(ToFlightSample<Scalar>(*fix), reports);
  }
  if (const auto* baro = std::get_if<BaroMeasurement>(&measurement)) {
    return estimator->ProcessBaro(baro->time_s, static_cast<Scalar>(baro->altitude_m), reports);
  }
  const HeadingMeasurement& heading = std::get<HeadingMeasurement>(measurement);
  return estimator->ProcessHeading(heading.time_s, static_cast<Scalar>(heading.heading_rad), reports);
}

// What a measurement is, for messages: "IMU sample", "GNSS fix", "baro_altitude measurement"
// or "heading measurement".
inline const char* MeasurementName(const Measurement& measurement) {
  constexpr const char* kNames[] = {"IMU sample", "GNSS fix", "baro_altitude measurement", "heading measurement"};
  static_assert(sizeof(kNames) / sizeof(kNames[0]) == std::variant_size_v<Measurement>, "one name per measurement");
  return kNames[measurement.index()];
}

}  // namespace heli
