// What a step of the flight library reports instead of throwing: a status code for the
// call, and health flags that say what the step met (a fallback taken, a measurement
// rejected) without being a failure.  The ground side turns a failed status into its
// InputError or NumericalError; a flight computer reads both and decides.
#pragma once

#include <cstdint>

namespace heli {
namespace flight {

enum class Status : std::uint8_t {
  kOk = 0,
  kInvalidConfiguration,  // the settings make a law singular or a size exceed its capacity
  kInvalidInput,          // an argument out of order or out of range (a sample back in time, a gap)
  kNotFinite,             // a value computed is not finite (the output, a state, a covariance)
  kInflowNotConverged,    // the model's main-rotor inflow solve failed (model derivative source)
  kNotPositiveDefinite,   // a covariance or innovation covariance lost positive definiteness
  kNotInitialized,        // the object was used before its initialisation
};

const char* StatusName(Status status);
inline bool Ok(Status status) { return status == Status::kOk; }
// The first failure of two (kOk if both are).
inline Status FirstFailure(Status first, Status second) { return Ok(first) ? second : first; }

// Health flags, a bit set: what the step met.  Parts of the flight library set them;
// the flags of one step are OR-ed together.
enum HealthFlag : std::uint32_t {
  kHealthy = 0,
  kInflowFailed = 1u << 0,            // model source: the inflow did not converge
  kOutputNotFinite = 1u << 1,         // the controller's output was not finite
  kInternalStateNotFinite = 1u << 2,  // the controller's internal states stopped being finite
  kAidingRejected = 1u << 3,          // the estimator rejected a measurement (gate, invalid, too old)
  kEstimatorFailed = 1u << 4,         // the estimator's state or covariance failed a check
  kSensorNotFinite = 1u << 5,         // a non-finite sensor sample was rejected (the IMU's last good one held)
  kImuGap = 1u << 6,                  // IMU samples were missing: the filter predicted over the gap
  kDeadReckoning = 1u << 7,           // no GNSS fix accepted within the aiding timeout: inertial only
  kEstimatorReset = 1u << 10,         // the divergence detector reset the filter
  kCommandHeld = 1u << 11,            // a non-finite controller output: the last good command held
};
// Bits 8 and 9 are the C API's own (HELI_FLIGHT_HEALTH_SATURATED, _NO_REFERENCE).
// Bits 0 .. kNumHealthFlags - 1 may be set.
inline constexpr int kNumHealthFlags = 12;
// The flag's name ("sensor_not_finite"), for logs and summaries; "" past the last bit.
const char* HealthFlagName(int bit);
using HealthFlags = std::uint32_t;

}  // namespace flight
}  // namespace heli
