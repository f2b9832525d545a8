// `heli replay` (runtime/scenario/replay.h) against the loop it replays: a realistic
// simulated flight (servos, delays, sensors, the EKF) flown with `heli sim --log`, replayed
// from the log's sensor samples, gives the in-loop estimates and commands bit for bit in
// double (the log prints every value shortest round-trip, std::to_chars, so the parsed
// values are the flown ones exactly); and bad input is an input error with nothing written.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string>

#include "runtime/io/csv_table.h"
#include "tests/support/cli_runner.h"
#include "tests/support/source_paths.h"
#include "tests/support/test_files.h"

namespace heli {
namespace {

using testing::RunHeli;
using testing::SourcePath;
using testing::TestDirectory;

const CsvColumn& Column(const CsvTable& table, const std::string& name) {
  const int index = table.Find(name);
  if (index < 0) throw std::runtime_error(table.path + ": no column " + name);
  return table.columns[index];
}

CsvTable Read(const std::string& path) {
  CsvReadOptions options;
  options.allow_nan = true;
  return ReadCsvTable(path, options);
}

class ReplayTest : public ::testing::Test {
 protected:
  // One short realistic flight per test binary run (about a second).
  static void SetUpTestSuite() {
    directory_ = new TestDirectory("replay");
    log_ = *directory_ / "flight.csv";
    const int status =
        RunHeli("sim " + SourcePath("scenarios/simulation_1_realistic.yaml") + " --set duration_s=6 --log " + log_);
    ASSERT_EQ(status, 0);
  }
  static void TearDownTestSuite() {
    delete directory_;
    directory_ = nullptr;
  }
  static std::string Replay(const std::string& out, const std::string& extra = "", std::string* err = nullptr,
                            int* status = nullptr) {
    const int s =
        RunHeli("replay " + log_ + " --mapping " + SourcePath("identification/mappings/heli_sim_log_replay.yaml") +
                    " --config " + SourcePath("scenarios/simulation_1_realistic.yaml") + " --set duration_s=6 --out " +
                    out + " " + extra,
                err);
    if (status) *status = s;
    return out;
  }
  static TestDirectory* directory_;
  static std::string log_;
};
TestDirectory* ReplayTest::directory_ = nullptr;
std::string ReplayTest::log_;

TEST_F(ReplayTest, ReproducesTheLoopsEstimatesAndCommandsBitForBit) {
  int status = -1;
  std::string err;
  const std::string out =
      Replay(*directory_ / "replay.csv", "--summary " + (*directory_ / "replay.json"), &err, &status);
  ASSERT_EQ(status, 0) << err;
  const CsvTable flown = Read(log_), replayed = Read(out);
  ASSERT_EQ(flown.line_numbers.size(), replayed.line_numbers.size());
  ASSERT_EQ(flown.line_numbers.size(), 601u);
  int compared = 0;
  for (const CsvColumn& c : replayed.columns) {
    const bool estimate = c.name.rfind("est_", 0) == 0;
    const bool command = c.name.size() > 4 && c.name.compare(c.name.size() - 4, 4, "_cmd") == 0;
    if (!(estimate || command || c.name == "time")) continue;
    const CsvColumn& in_loop = Column(flown, c.name);
    EXPECT_EQ(in_loop.unit, c.unit) << c.name;
    for (size_t k = 0; k < c.values.size(); ++k) {
      ASSERT_EQ(std::memcmp(&in_loop.values[k], &c.values[k], sizeof(double)), 0)
          << c.name << " at row " << k << ": in the loop " << in_loop.values[k] << ", replayed " << c.values[k];
    }
    ++compared;
  }
  EXPECT_EQ(compared, 1 + 17 + 4) << "time, the estimated states, the commands";
  // The estimate moved (the comparison is not of two constants) and the filter did not
  // fail (its gate may reject a fix: flight/status.h kAidingRejected).
  const CsvColumn& north = Column(replayed, "est_north");
  EXPECT_NE(north.values.front(), north.values.back());
  for (double v : Column(replayed, "estimator_health").values) ASSERT_EQ(static_cast<int>(v) & 16, 0);
  const std::string summary = testing::ReadText(*directory_ / "replay.json");
  EXPECT_NE(summary.find("\"imu_samples\": 601"), std::string::npos) << summary;
}

// Runs `heli replay` of `log` with `mapping`; expects an input error naming `expected` and no output.
void ExpectInputError(const std::string& log, const std::string& mapping, const std::string& out,
                      const std::string& expected) {
  std::string err;
  const int status = RunHeli("replay " + log + " --mapping " + mapping + " --config " +
                                 SourcePath("scenarios/simulation_1_realistic.yaml") + " --out " + out,
                             &err);
  EXPECT_EQ(status, 2) << err;
  EXPECT_NE(err.find(expected), std::string::npos) << err;
  EXPECT_FALSE(testing::FileExists(out));
}

std::string Replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("no " + from);
  return text.replace(at, from.size(), to);
}

TEST_F(ReplayTest, AMissingColumnIsAnInputErrorNamingItAndWritesNothing) {
  const std::string mapping = testing::ReadText(SourcePath("identification/mappings/heli_sim_log_replay.yaml"));
  ExpectInputError(log_, directory_->Write("mapping.yaml", Replaced(mapping, "column: gyro_x,", "column: gyro_q,")),
                   *directory_ / "missing.csv", "gyro_q");
}

TEST_F(ReplayTest, TimeThatDoesNotIncreaseIsAnInputError) {
  // The rows at 0.02 s and 0.03 s swapped.
  const std::string text = testing::ReadText(log_);
  const size_t first = text.find("\n0.02,") + 1, second = text.find("\n0.03,") + 1;
  const size_t end = text.find('\n', second);
  const std::string swapped = text.substr(0, first) + text.substr(second, end - second) + "\n" +
                              text.substr(first, second - 1 - first) + text.substr(end);
  ExpectInputError(directory_->Write("swapped.csv", swapped),
                   SourcePath("identification/mappings/heli_sim_log_replay.yaml"), *directory_ / "swapped_out.csv",
                   "non-monotonic");
}

TEST_F(ReplayTest, AScenarioWithoutTheEkfIsAnInputError) {
  const std::string out = *directory_ / "no_ekf.csv";
  std::string err;
  int status = -1;
  Replay(out, "--set estimator.type=truth", &err, &status);
  EXPECT_EQ(status, 2) << err;
  EXPECT_NE(err.find("estimator.type"), std::string::npos) << err;
  EXPECT_FALSE(testing::FileExists(out));
}

// The real PX4 log (../shared/data/px4/sample.ulg, no GNSS, no barometer): the EKF from its
// IMU alone, aided by a held position, against PX4's own attitude (vehicle_attitude).  The
// bounds are the measured differences (docs/flight.md, "Replay") with a margin.
// Measured (docs/flight.md): roll / pitch RMS 0.11 / 0.16 deg, max 1.12 / 0.81 deg (in the
// hand-held motion of 2-6 s); yaw RMS 6.96 deg, a drift of about 0.17 deg/s that no heading
// aiding corrects (PX4 fuses its magnetometer).
constexpr double kRollPitchRmsBound_deg = 0.5;
constexpr double kRollPitchMaxBound_deg = 2.5;
constexpr double kYawRmsBound_deg = 12.0;

TEST(ReplayPx4Test, TheEkfsAttitudeFromTheLogsImuAgreesWithPx4s) {
  TestDirectory directory("replay_px4");
  const std::string summary = directory / "px4.json";
  std::string err;
  const int status = RunHeli("replay " + std::string(HELI_SHARED_DATA_DIR) + "/px4/sample.ulg --mapping " +
                                 SourcePath("identification/mappings/px4_sample_replay.yaml") + " --config " +
                                 SourcePath("scenarios/px4_sample_replay.yaml") +
                                 " --estimator-only --hold-position-hz 5 --align-s 1 --compare-after-s 1 --out " +
                                 (directory / "px4.csv") + " --summary " + summary,
                             &err);
  ASSERT_EQ(status, 0) << err;
  const nlohmann::json json = nlohmann::json::parse(testing::ReadText(summary));
  const nlohmann::json& d = json.at("attitude_minus_log");
  EXPECT_GT(d.at("rows").get<long>(), 15000);
  const double deg = M_PI / 180.0;
  EXPECT_LT(d.at("rms_roll_rad").get<double>(), kRollPitchRmsBound_deg * deg);
  EXPECT_LT(d.at("rms_pitch_rad").get<double>(), kRollPitchRmsBound_deg * deg);
  EXPECT_LT(d.at("max_roll_rad").get<double>(), kRollPitchMaxBound_deg * deg);
  EXPECT_LT(d.at("max_pitch_rad").get<double>(), kRollPitchMaxBound_deg * deg);
  EXPECT_LT(d.at("rms_yaw_rad").get<double>(), kYawRmsBound_deg * deg);
}

}  // namespace
}  // namespace heli
