// Faults a flight computer meets (issue 22 part 7), injected into the simulated sensors
// (sensors.faults, runtime/estimation/sensor_options.h) of simulation_1_realistic and
// handled by the flight library's estimator (flight/estimation/state_estimator.h): every run keeps
// flying with finite commands inside their limits, flags what it met in the log's
// est_health_flags and the summary's counts, and keeps its estimate bounded.  The bounds
// are the measured numbers of docs/flight.md ("Faults") with a margin.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "flight/status.h"
#include "runtime/scenario/scenario.h"
#include "runtime/simulation/simulator.h"
#include "tests/support/memory_recorder.h"
#include "tests/support/source_paths.h"

namespace heli {
namespace {

using testing::MemoryRecorder;
using testing::SourcePath;

struct Flight {
  SimulationResult result;
  MemoryRecorder log;
};

// simulation_1_realistic flown by the PID for `duration` seconds with `faults` set.
std::unique_ptr<Flight> Fly(const std::string& duration, std::vector<std::string> faults) {
  faults.push_back("duration_s=" + duration);
  const Scenario s = LoadScenario(SourcePath("scenarios/simulation_1_realistic.yaml"), faults);
  const std::unique_ptr<Controller> controller = MakeScenarioController(s, "pid");
  auto flight = std::unique_ptr<Flight>(new Flight{SimulationResult{}, MemoryRecorder(*controller, s.simulation)});
  flight->result = SimulateScenario(s, *controller, &flight->log);
  return flight;
}

long Flagged(const Flight& f, flight::HealthFlag flag) {
  int bit = 0;
  while ((1u << bit) != static_cast<std::uint32_t>(flag)) ++bit;
  return f.result.estimation->flag_samples[static_cast<size_t>(bit)];
}

// The run did not diverge; every applied input is finite and inside the unit limits, every
// estimate finite.
void ExpectFlewSafely(const Flight& f) {
  ASSERT_FALSE(f.result.diverged) << f.result.divergence_cause;
  ASSERT_TRUE(f.result.estimation.has_value());
  for (const char* input : {"delta_lat", "delta_lon", "delta_col", "delta_ped"}) {
    for (double u : f.log.Column(input)) {
      ASSERT_TRUE(std::isfinite(u)) << input;
      ASSERT_LE(std::abs(u), 1.0) << input;
    }
  }
  for (const char* estimate :
       {"est_north", "est_east", "est_down", "est_std_north", "est_std_v_north", "est_std_yaw"}) {
    for (double v : f.log.Column(estimate)) ASSERT_TRUE(std::isfinite(v)) << estimate;
  }
}

// Largest |estimated - true| horizontal and vertical position in [from, to) [m].
double MaxPositionError(const Flight& f, double from, double to) {
  const std::vector<double> t = f.log.Column("time");
  const int n[3] = {f.log.Index("north"), f.log.Index("east"), f.log.Index("down")};
  const int e[3] = {f.log.Index("est_north"), f.log.Index("est_east"), f.log.Index("est_down")};
  double worst = 0.0;
  for (size_t k = 0; k < t.size(); ++k) {
    if (t[k] < from || t[k] >= to) continue;
    double squared = 0.0;
    for (int i = 0; i < 3; ++i) squared += std::pow(f.log.rows[k][e[i]] - f.log.rows[k][n[i]], 2);
    worst = std::max(worst, std::sqrt(squared));
  }
  return worst;
}

bool FlagAt(const Flight& f, size_t row, flight::HealthFlag flag) {
  return (static_cast<std::uint32_t>(f.log.rows[row][f.log.Index("est_health_flags")]) & flag) != 0;
}

TEST(FaultsTest, NonFiniteSamplesNeverReachTheServos) {
  const auto f = Fly("6", {"sensors.faults.imu_not_finite_start_s=2", "sensors.faults.imu_not_finite_samples=3",
                           "sensors.faults.gnss_not_finite_start_s=3", "sensors.faults.gnss_not_finite_fixes=2"});
  ExpectFlewSafely(*f);
  EXPECT_GE(Flagged(*f, flight::kSensorNotFinite), 5);  // 3 IMU samples, 2 fixes
  EXPECT_EQ(f->result.estimation->resets, 0);
  EXPECT_LT(MaxPositionError(*f, 0.0, 6.0), 1.5);
}

TEST(FaultsTest, GnssOutageDeadReckonsWithGrowingCovarianceAndRecovers) {
  const auto f = Fly("22", {"sensors.faults.gnss_outage_start_s=5", "sensors.faults.gnss_outage_duration_s=10"});
  ExpectFlewSafely(*f);
  const std::vector<double> t = f->log.Column("time");
  const std::vector<double> north = f->log.Column("est_std_north"), east = f->log.Column("est_std_east");
  // The horizontal 1 sigma grows every 0.5 s of the outage (a heading update may take
  // 0.02 m off it between two samples: the yaw and position errors are correlated).
  double previous = 0.0, next_check_s = 6.5;
  double sigma_start = 0.0, sigma_end = 0.0;
  for (size_t k = 0; k < t.size(); ++k) {
    const double sigma = std::hypot(north[k], east[k]);
    // A fix is 1 s old at 6 s plus the latency: dead reckoning from then to the outage's end.
    if (t[k] > 6.5 && t[k] < 15.0) {
      EXPECT_TRUE(FlagAt(*f, k, flight::kDeadReckoning)) << t[k];
      if (t[k] >= next_check_s) {
        EXPECT_GT(sigma, previous) << "the position's standard deviation grows at t = " << t[k];
        previous = sigma;
        next_check_s += 0.5;
      }
      if (sigma_start == 0.0) sigma_start = sigma;
      sigma_end = sigma;
    }
    if (t[k] < 5.5 || t[k] > 17.0) {
      EXPECT_FALSE(FlagAt(*f, k, flight::kDeadReckoning)) << t[k];
    }
  }
  // Measured: 0.50 m at 6.5 s to 3.9 m at 15.1 s.
  EXPECT_GT(sigma_end, 5.0 * sigma_start);
  EXPECT_GT(Flagged(*f, flight::kDeadReckoning), 800);
  EXPECT_EQ(f->result.estimation->resets, 0);
  // Measured: 1.2 m at most (the IMU's calibrated biases, baro and heading still aiding).
  const double outage_error = MaxPositionError(*f, 5.0, 15.5);
  EXPECT_LT(outage_error, 3.0);
  EXPECT_LE(f->result.estimation->max_dead_reckoning_position_m, outage_error);
  EXPECT_GT(f->result.estimation->max_dead_reckoning_position_m, 0.5 * outage_error);
  EXPECT_LT(MaxPositionError(*f, 20.0, 22.0), 1.0) << "recovered on GNSS (measured 0.51 m)";
}

TEST(FaultsTest, ImuDropoutIsPredictedOverAndFlagged) {
  const auto f = Fly("6", {"sensors.faults.imu_dropout_start_s=3", "sensors.faults.imu_dropout_samples=5"});
  ExpectFlewSafely(*f);
  EXPECT_GE(Flagged(*f, flight::kImuGap), 1);
  EXPECT_EQ(f->result.estimation->resets, 0);
  EXPECT_LT(MaxPositionError(*f, 0.0, 6.0), 1.5);
}

TEST(FaultsTest, GnssJumpFailsTheGateAndResetsTheFilter) {
  const auto f = Fly("10", {"sensors.faults.gnss_jump_start_s=4", "sensors.faults.gnss_jump_duration_s=100",
                            "sensors.faults.gnss_jump_m=[20, 0, 0]"});
  ExpectFlewSafely(*f);
  EXPECT_GE(Flagged(*f, flight::kAidingRejected), 10);
  EXPECT_EQ(f->result.estimation->resets, 1);
  EXPECT_EQ(Flagged(*f, flight::kEstimatorReset), 1);
  const std::vector<double> ratio = f->log.Column("test_ratio_gnss_position");
  EXPECT_GT(*std::max_element(ratio.begin(), ratio.end()), 1.0);
  // After the reset the filter follows the (wrong) fixes again: their test ratios pass.
  EXPECT_LT(ratio.back(), 1.0);
  const std::vector<double> north = f->log.Column("north"), est_north = f->log.Column("est_north");
  EXPECT_NEAR(est_north.back() - north.back(), 20.0, 3.0);
}

}  // namespace
}  // namespace heli
