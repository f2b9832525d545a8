// `heli sim` and `heli gust-sweep` end to end: the log has one row per control step with
// names and units, the summary has the documented keys, and the sweep is the same on one
// core as on two.  (`heli tune`: tests/controller_tuning_test.cc.)
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "runtime/csv_table.h"
#include "runtime/scenario.h"
#include "tests/support/source_paths.h"
#include "tests/support/test_files.h"

#ifndef HELI_CLI_PATH
#error "HELI_CLI_PATH must name the heli executable"
#endif

namespace heli {
namespace {

using testing::RunHeli;
using testing::SourcePath;
using testing::TempPath;

nlohmann::json ReadJson(const std::string& path) { return nlohmann::json::parse(testing::ReadText(path)); }

TEST(CliSimulationTest, SimWritesLogAndSummary) {
  const std::string log = TempPath("sim.csv"), summary = TempPath("sim.json");
  ASSERT_EQ(RunHeli("sim " + SourcePath("scenarios/simulation_1.yaml") + " --controller pid --log " + log +
                    " --summary " + summary + " --set duration_s=10"),
            0);
  const CsvTable table = ReadCsvTable(log);
  EXPECT_EQ(table.rows(), 1001u);  // 0..10 s at 100 Hz
  for (const auto& [name, unit] : std::vector<std::pair<std::string, std::string>>{{"time", "s"},
                                                                                   {"north", "m"},
                                                                                   {"yaw_rate", "rad/s"},
                                                                                   {"ref_north", "m"},
                                                                                   {"ref_yaw", "rad"},
                                                                                   {"delta_col", "1"},
                                                                                   {"delta_col_cmd", "1"},
                                                                                   {"mass", "kg"},
                                                                                   {"wind_body_x", "m/s"},
                                                                                   {"thrust", "N"},
                                                                                   {"position_error", "m"},
                                                                                   {"pid_int_z", "m*s"}}) {
    const int c = table.Find(name);
    ASSERT_GE(c, 0) << name;
    EXPECT_EQ(table.columns[c].unit, unit) << name;
  }
  EXPECT_DOUBLE_EQ(table.columns[table.Find("time")].values[1000], 10.0);
  const nlohmann::json j = ReadJson(summary);
  for (const char* key : {"scenario", "controller", "duration_s", "diverged", "divergence_time_s",
                          "rms_position_error_m", "max_position_error_m", "rms_altitude_error_m", "rms_yaw_error_rad",
                          "max_yaw_error_rad", "wall_time_s", "metrics_window"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["scenario"], "simulation_1");
  EXPECT_EQ(j["controller"], "pid");
  EXPECT_EQ(j["diverged"], false);
  EXPECT_TRUE(j["divergence_time_s"].is_null());
  EXPECT_EQ(j["metrics_window"]["start_s"], 5.0);
  EXPECT_EQ(j["metrics_window"]["end_s"], 10.0);

  // Deterministic: the same run writes the same log, byte for byte.
  const std::string again = TempPath("sim_again.csv");
  ASSERT_EQ(RunHeli("sim " + SourcePath("scenarios/simulation_1.yaml") + " --log " + again + " --set duration_s=10"),
            0);
  std::ifstream a(log), b(again);
  std::stringstream sa, sb;
  sa << a.rdbuf();
  sb << b.rdbuf();
  EXPECT_EQ(sa.str(), sb.str());
}

TEST(CliSimulationTest, DivergedRunStillWritesItsRecordAndExitsThree) {
  const std::string summary = TempPath("diverged.json");
  std::remove(summary.c_str());
  // No heave loop and the collective far below trim: it falls out of the envelope.
  EXPECT_EQ(RunHeli("sim " + SourcePath("scenarios/hover.yaml") + " --summary " + summary +
                    " --set controller.gains.pid.collective_trim=-1 --set controller.gains.pid.kp_z_per_m=0"
                    " --set controller.gains.pid.ki_z_per_m_s=0 --set controller.gains.pid.kd_z_s_per_m=0"
                    " --set envelope.max_position_error_m=5"),
            3);
  const nlohmann::json j = ReadJson(summary);
  EXPECT_EQ(j["diverged"], true);
  EXPECT_GT(j["divergence_time_s"].get<double>(), 0.0);
  EXPECT_NE(j["divergence_cause"].get<std::string>().find("position error"), std::string::npos);
}

TEST(CliSimulationTest, GustSweepIsTheSameOnOneCoreAndOnTwo) {
  const std::string one = TempPath("sweep_1.json"), two = TempPath("sweep_2.json");
  const std::string common = "gust-sweep " + SourcePath("scenarios/simulation_2.yaml") +
                             " --controller pid --from 8 --to 12 --step 2 --set duration_s=40";
  ASSERT_EQ(RunHeli(common + " --jobs 1 --json " + one), 0);
  ASSERT_EQ(RunHeli(common + " --jobs 2 --json " + two), 0);
  nlohmann::json a = ReadJson(one), b = ReadJson(two);
  ASSERT_EQ(a["runs"].size(), 3u);
  for (auto* j : {&a, &b}) {
    for (auto& run : (*j)["runs"]) {
      run.erase("wall_time_s");
      run.erase("real_time_factor");
    }
  }
  EXPECT_EQ(a, b);
  EXPECT_EQ(a["runs"][0]["gust_magnitude_mps"], 8.0);
  EXPECT_EQ(a["runs"][2]["gust_magnitude_mps"], 12.0);
  EXPECT_TRUE(a.contains("largest_magnitude_meeting_criterion_mps"));
  EXPECT_TRUE(a["criterion"].contains("max_position_error_m"));
  // Errors grow with the gust.
  EXPECT_LT(a["runs"][0]["max_position_error_m"].get<double>(), a["runs"][1]["max_position_error_m"].get<double>());
}

TEST(CliSimulationTest, SimWritesBothOutputsOrNeitherAndNeverItsInput) {
  const std::string log = TempPath("both_or_neither.csv");
  std::remove(log.c_str());
  // The summary cannot be written: the log must not be left behind.
  EXPECT_EQ(RunHeli("sim " + SourcePath("scenarios/hover.yaml") + " --set duration_s=1 --log " + log +
                    " --summary /nonexistent_directory/summary.json"),
            2);
  EXPECT_FALSE(std::ifstream(log).good());
  // An output that is the scenario itself is refused, the scenario untouched.
  std::string text = testing::ReadText(SourcePath("scenarios/hover.yaml"));
  const std::string gains = SourcePath("scenarios/gains/");  // the gains files, from the temporary copy
  for (size_t at = text.find("gains/"); at != std::string::npos; at = text.find("gains/", at + gains.size())) {
    text.replace(at, 6, gains);
  }
  const std::string scenario = testing::WriteText("own_output.yaml", text);
  ASSERT_EQ(RunHeli("sim " + scenario + " --set duration_s=0.1"), 0) << "test setup: the copy loads";
  const std::string before = testing::ReadText(scenario);
  EXPECT_EQ(RunHeli("sim " + scenario + " --set duration_s=1 --log " + scenario), 2);
  EXPECT_EQ(testing::ReadText(scenario), before);
}

TEST(CliSimulationTest, GustSweepRefusesAbsurdJobCounts) {
  // 100000 threads used to abort ("terminate called without an active exception").
  const std::string out = TempPath("sweep_jobs.json");
  std::remove(out.c_str());
  EXPECT_EQ(RunHeli("gust-sweep " + SourcePath("scenarios/simulation_2.yaml") +
                    " --from 0 --to 1 --step 1 --jobs 100000 --json " + out),
            1);  // a usage error (CLI11 validator)
  EXPECT_FALSE(std::ifstream(out).good());
}

// A run ended by SIGINT or SIGTERM while it writes its log leaves neither the log nor a
// temporary file behind, and ends as the signal ends a process.
TEST(CliSimulationTest, AnInterruptedRunLeavesNoTemporaryFile) {
  for (const int signal_number : {SIGINT, SIGTERM}) {
    const std::filesystem::path dir = TempPath("interrupted_" + std::to_string(signal_number));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const std::string log = (dir / "flight.csv").string();
    const std::string scenario = SourcePath("scenarios/simulation_1.yaml");
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      std::signal(signal_number, SIG_DFL);  // whatever the test runner's disposition
      std::freopen("/dev/null", "w", stdout);
      execl(HELI_CLI_PATH, HELI_CLI_PATH, "sim", scenario.c_str(), "--controller", "backstepping", "--set",
            "duration_s=20000", "--log", log.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    // Wait for the temporary file to exist (the run is writing), then interrupt it.
    bool writing = false;
    for (int i = 0; i < 500 && !writing; ++i) {
      for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        writing = writing || entry.path().filename().string().rfind(".flight.csv.tmp-", 0) == 0;
      }
      if (!writing) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ASSERT_TRUE(writing);
    kill(child, signal_number);
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == signal_number) << status;
    EXPECT_TRUE(std::filesystem::is_empty(dir)) << "left behind in " << dir;
    std::filesystem::remove_all(dir);
  }
}

}  // namespace
}  // namespace heli
