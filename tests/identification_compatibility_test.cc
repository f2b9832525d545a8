// The data-compatibility check against simulated logs with known sensor errors: a gyro
// scale factor, biases, a time shift of one rate channel and accelerometer errors are
// recovered within three reported standard deviations and reported as findings; a clean
// log is consistent.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "identification/compatibility_check.h"
#include "identification/identify.h"
#include "runtime/parameter_set.h"
#include "tests/support/identification_support.h"
#include "tests/support/simulated_flight.h"

namespace heli {
namespace {

ident::CompatibilityResult Check(const std::string& name, const testing::SimulatedFlightOptions& options) {
  const std::string path = testing::TempPath(name);
  testing::WriteSimulatedHelicopterLog(path, LoadParameterSet(kDefaultParameterSet).values, options);
  ident::LogRequest request;
  request.log_path = path;
  request.mapping_path = testing::Mapping("heli_sim_log_sensors.yaml");
  const ident::PreparedLog log = ident::PrepareLog(request);
  return ident::CheckCompatibility(log.uniform, log.runs);
}

const ident::ChannelCheck& Channel(const ident::CompatibilityResult& r, const std::string& name) {
  for (const ident::ChannelCheck& c : r.channels) {
    if (c.name == name) return c;
  }
  ADD_FAILURE() << name;
  return r.channels.front();
}

testing::SimulatedFlightOptions Flight() {
  testing::SimulatedFlightOptions options;
  options.duration_s = 30.0;
  options.seed = 21;
  options.accelerations = true;
  options.lat_amplitude = options.lon_amplitude = 0.2;  // larger attitude excursions
  options.ped_amplitude = 0.2;
  return options;
}

TEST(IdentificationCompatibilityTest, InjectedSensorErrorsAreRecovered) {
  testing::SimulatedFlightOptions options = Flight();
  // measured = scale * true(t - lag) + bias + noise
  // MEMS-grade gyro and accelerometer noise and a filtered attitude estimate: the check
  // takes rates, accelerations (and, for the velocity, the attitude) as exact inputs, and
  // their low-frequency noise would bias the scale factors (compatibility_check.h).
  options.sensors = {{"roll_rate", {0.001, 0.02, 1.08, 0.0}},
                     {"pitch_rate", {0.001, -0.01, 1.0, 0.03}},
                     {"yaw_rate", {0.001, 0.004, 1.0, 0.0}},
                     {"roll", {0.0005, 0.0}},
                     {"pitch", {0.0005, 0.0}},
                     {"yaw", {0.0005, 0.0}},
                     {"accel_x", {0.005, 0.3, 1.0, 0.0}},
                     {"accel_y", {0.005, 0.0}},
                     {"accel_z", {0.005, 0.0, 0.85, 0.0}},
                     {"v_north", {0.02, 0.0}},
                     {"v_east", {0.02, 0.0}},
                     {"v_down", {0.02, 0.0}}};
  const ident::CompatibilityResult r = Check("compat_errors.csv", options);
  struct Expected {
    const char* name;
    double scale, bias, shift;
  };
  for (const Expected& x : {Expected{"roll_rate", 1.08, 0.02, 0.0}, Expected{"pitch_rate", 1.0, -0.01, 0.03},
                            Expected{"yaw_rate", 1.0, 0.004, 0.0}, Expected{"accel_x", 1.0, 0.3, 0.0},
                            Expected{"accel_z", 0.85, 0.0, 0.0}}) {
    const ident::ChannelCheck& c = Channel(r, x.name);
    ASSERT_TRUE(c.checked) << x.name << ": " << c.reason;
    std::printf("  %-10s scale %.4f +- %.4f (%.3g)  bias %+.4f +- %.4f (%+.3g)  shift %+.1f +- %.1f ms (%+.0f)\n",
                x.name, c.scale, c.scale_std, x.scale, c.bias, c.bias_std, x.bias, 1000 * c.time_shift_s,
                1000 * c.time_shift_s_std, 1000 * x.shift);
    // The reported std covers the output noise only; the input noise of the integrated
    // channels adds an error of about 2.5 std (compatibility_check.h): allow for it.
    EXPECT_LT(std::abs(c.scale - x.scale), std::max(3 * c.scale_std, 0.015)) << x.name;
    EXPECT_LT(std::abs(c.bias - x.bias), std::max(3 * c.bias_std, 0.002)) << x.name;
    EXPECT_LT(std::abs(c.time_shift_s - x.shift), std::max(3 * c.time_shift_s_std, 0.002)) << x.name;
  }
  EXPECT_FALSE(r.consistent);
  std::string all;
  for (const std::string& w : r.warnings) all += w + "\n";
  EXPECT_NE(all.find("roll_rate: scale factor"), std::string::npos) << all;
  EXPECT_NE(all.find("pitch_rate lags its integrated reference by"), std::string::npos) << all;
  EXPECT_NE(all.find("accel_z: scale factor"), std::string::npos) << all;
  // One gyro scaled, the other not: no time-base diagnosis.
  EXPECT_EQ(all.find("wrong time base"), std::string::npos) << all;
}

TEST(IdentificationCompatibilityTest, CleanLogIsConsistent) {
  testing::SimulatedFlightOptions options = Flight();
  // MEMS-grade noise (white, 0.001 rad/s and 0.005 m/s^2 at 100 Hz), a filtered attitude
  // estimate, gyro biases as usual.
  options.sensors = {{"roll_rate", {0.001, 0.01}}, {"pitch_rate", {0.001, -0.008}}, {"yaw_rate", {0.001, 0.005}},
                     {"roll", {0.0005, 0.0}},      {"pitch", {0.0005, 0.0}},        {"yaw", {0.0005, 0.0}},
                     {"v_north", {0.02, 0.0}},     {"v_east", {0.02, 0.0}},         {"v_down", {0.02, 0.0}},
                     {"accel_x", {0.005, 0.0}},    {"accel_y", {0.005, 0.0}},       {"accel_z", {0.005, 0.0}}};
  const ident::CompatibilityResult r = Check("compat_clean.csv", options);
  for (const ident::ChannelCheck& c : r.channels) EXPECT_TRUE(c.checked) << c.name << ": " << c.reason;
  std::string all;
  for (const std::string& w : r.warnings) all += w + "\n";
  EXPECT_TRUE(r.consistent) << all;
}

TEST(IdentificationCompatibilityTest, SignFlippedChannelIsNamed) {
  testing::SimulatedFlightOptions options = Flight();
  options.accelerations = false;
  options.sensors = {{"roll_rate", {0.001, 0.0, -1.0, 0.0}},
                     {"pitch_rate", {0.001, 0.0}},
                     {"yaw_rate", {0.001, 0.0}},
                     {"roll", {0.0005, 0.0}},
                     {"pitch", {0.0005, 0.0}},
                     {"yaw", {0.0005, 0.0}}};
  const ident::CompatibilityResult r = Check("compat_sign.csv", options);
  EXPECT_LT(std::abs(Channel(r, "roll_rate").scale + 1.0), std::max(3 * Channel(r, "roll_rate").scale_std, 0.015));
  std::string all;
  for (const std::string& w : r.warnings) all += w + "\n";
  EXPECT_NE(all.find("roll_rate has the opposite sign convention"), std::string::npos) << all;
}

}  // namespace
}  // namespace heli
