// `heli sim` and `heli gust-sweep` end to end: the log has one row per control step with
// names and units, the summary has the documented keys, and the sweep is the same on one
// core as on two.  (`heli tune`: tests/tuning/controller_tuning_test.cc.)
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

#include "runtime/io/atomic_file.h"
#include "runtime/io/csv_table.h"
#include "runtime/scenario/scenario.h"
#include "tests/support/cli_runner.h"
#include "tests/support/source_paths.h"
#include "tests/support/test_files.h"

namespace heli {
namespace {

using testing::ReadText;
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

// Every file a command reads, not only the scenario, is kept from its outputs: the gains
// files, a sensor-set file the scenario names, the excitation spec; written as it is read,
// through "./" or through a symbolic link (issue 26).
TEST(CliSimulationTest, OutputsNeverReplaceAnyFileTheCommandReads) {
  testing::TestDirectory dir;
  std::filesystem::copy(SourcePath("scenarios/gains"), dir / "gains");
  std::filesystem::copy(SourcePath("params/sensors/typical_small_helicopter.yaml"), dir / "sensors.yaml");
  std::string text = ReadText(SourcePath("scenarios/hover.yaml"));
  text += "sensors: {file: sensors.yaml, seed: 1}\nestimator: {type: ekf}\n";
  const std::string scenario = dir.Write("hover.yaml", text);
  const std::string run = "sim " + scenario + " --set duration_s=0.2";
  ASSERT_EQ(RunHeli(run), 0) << "test setup: the scenario loads";
  std::filesystem::create_symlink(dir / "gains/pid.yaml", dir / "link_to_gains.yaml");
  const std::vector<std::string> inputs = {dir / "gains/pid.yaml", dir.path() + "/./gains/pid.yaml",
                                           dir / "link_to_gains.yaml", dir / "sensors.yaml"};
  const std::string gains_before = ReadText(dir / "gains/pid.yaml");
  const std::string sensors_before = ReadText(dir / "sensors.yaml");
  for (const std::string& input : inputs) {
    for (const char* option : {"--summary", "--log"}) {
      std::string err;
      const std::string other =
          std::string(option) == "--log" ? " --summary " + (dir / "other.json") : " --log " + (dir / "other.csv");
      EXPECT_EQ(RunHeli(run + " " + option + " " + input + other, &err), 2) << input;
      EXPECT_NE(err.find(std::string(option) + " " + input + ": is an input of this command"), std::string::npos)
          << err;
    }
    std::string err;
    EXPECT_EQ(RunHeli("derivatives " + scenario + " --set duration_s=0.2 --series " + input, &err), 2) << err;
  }
  EXPECT_EQ(ReadText(dir / "gains/pid.yaml"), gains_before);
  EXPECT_EQ(ReadText(dir / "sensors.yaml"), sensors_before);
  EXPECT_FALSE(testing::FileExists(dir / "other.csv"));  // all or none
  EXPECT_FALSE(testing::FileExists(dir / "other.json"));
  // The excitation spec, through a link.
  std::filesystem::create_symlink(SourcePath("scenarios/sysid_hover_multisine.yaml"), dir / "spec_link.yaml");
  std::string err;
  EXPECT_EQ(
      RunHeli("excitation " + SourcePath("scenarios/sysid_hover_multisine.yaml") + " --out " + (dir / "spec_link.yaml"),
              &err),
      2);
  EXPECT_NE(err.find("is an input of this command"), std::string::npos) << err;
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
    const pid_t child = testing::StartHeli(
        {"sim", scenario, "--controller", "backstepping", "--set", "duration_s=20000", "--log", log}, signal_number);
    ASSERT_GE(child, 0);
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

// `heli excitation` writes the library's signal, bit for bit, at the simulator's sample
// times, for a scenario and for a file holding only an excitation section.
TEST(CliSimulationTest, ExcitationTableIsTheLibrarySignalBitForBit) {
  const std::string spec_only = testing::WriteText("spec_only.yaml", R"(# only the excitation
excitation:
  mode: open_loop
  delta_col:
    - {type: "3211", start_s: 0.5, pulse_s: 0.3, amplitude: 0.05}
  delta_ped:
    - {type: sweep, start_s: 1, duration_s: 8, start_frequency_rad_s: 1, end_frequency_rad_s: 20, amplitude: 0.1,
       fade_in_s: 1, fade_out_s: 1}
)");
  for (const auto& [spec, rate] :
       {std::pair<std::string, double>{SourcePath("scenarios/sysid_hover_multisine.yaml"), 100},
        {SourcePath("scenarios/sysid_hover_sweeps.yaml"), 100},
        {spec_only, 50}}) {
    const std::string table = TempPath("inputs.csv");
    std::remove(table.c_str());
    std::string out;
    ASSERT_EQ(
        RunHeli("excitation " + spec + " --out " + table + " --sample-rate-hz " + std::to_string(rate), nullptr, &out),
        0)
        << out;
    const ExcitationOptions excitation = LoadExcitationFile(spec);
    const CsvTable t = ReadCsvTable(table);
    ASSERT_EQ(t.columns.size(), 5u);
    EXPECT_EQ(t.columns[0].name, "time");
    EXPECT_EQ(t.columns[0].unit, "s");
    for (int i = 0; i < kNumInputs; ++i) {
      EXPECT_EQ(t.columns[1 + i].name, plant::input::kInfo[i].name);
      EXPECT_EQ(t.columns[1 + i].unit, "1");
    }
    EXPECT_EQ(t.rows(), static_cast<size_t>(std::lround(excitation.end_s() * rate)) + 1);
    for (size_t r = 0; r < t.rows(); ++r) {
      const double time = t.columns[0].values[r];
      ASSERT_EQ(time, r * (1.0 / rate));
      const InputVector u = excitation.Value(time);
      for (int i = 0; i < kNumInputs; ++i) ASSERT_EQ(t.columns[1 + i].values[r], u(i)) << "row " << r << " input " << i;
    }
    EXPECT_NE(out.find("relative peak factor"), std::string::npos) << out;
  }
}

TEST(CliSimulationTest, ExcitationRejectsBadSpecsAndRatesWithoutWriting) {
  const std::string table = TempPath("bad_inputs.csv");
  std::remove(table.c_str());
  const std::string spec = SourcePath("scenarios/sysid_hover_sweeps.yaml");
  std::string err;
  EXPECT_EQ(
      RunHeli("excitation " + spec + " --out " + table + " --set excitation.delta_lat.0.end_frequency_hz=0.05", &err),
      2);
  EXPECT_NE(err.find("excitation.delta_lat.0.end_frequency_hz: must be above the start frequency"), std::string::npos)
      << err;
  EXPECT_EQ(RunHeli("excitation " + spec + " --out " + table + " --sample-rate-hz 6", &err), 2);
  EXPECT_NE(err.find("Nyquist"), std::string::npos) << err;
  EXPECT_EQ(RunHeli("excitation " + SourcePath("scenarios/hover.yaml") + " --out " + table, &err), 2);
  EXPECT_NE(err.find("excitation: missing"), std::string::npos) << err;
  EXPECT_FALSE(testing::FileExists(table));
}

// An excited run's log: excitation columns for the excited inputs only, the applied input
// the sum, and the simulator-log mapping of the identification reads it.
TEST(CliSimulationTest, ExcitedRunLogsTheExcitationAndTheSimLogMappingReadsIt) {
  const std::string log = TempPath("excited.csv"), summary = TempPath("excited.json");
  std::string out;
  // The shipped sweeps, shortened to 10 s each.
  std::string shorter = " --set duration_s=25";
  for (const std::string sweep : {"excitation.delta_lat.0.", "excitation.delta_lon.0."}) {
    shorter += " --set " + sweep + "duration_s=10 --set " + sweep + "start_periods=0";
  }
  shorter += " --set excitation.delta_lat.0.start_s=2 --set excitation.delta_lon.0.start_s=13";
  ASSERT_EQ(RunHeli("sim " + SourcePath("scenarios/sysid_hover_sweeps.yaml") + " --log " + log + " --summary " +
                        summary + shorter,
                    nullptr, &out),
            0);
  EXPECT_NE(out.find("excitation closed_loop on delta_lat, delta_lon"), std::string::npos) << out;
  const CsvTable t = ReadCsvTable(log);
  for (const char* input : {"delta_lat", "delta_lon"}) {
    ASSERT_GE(t.Find(std::string("excitation_") + input), 0) << input;
    EXPECT_EQ(t.columns[t.Find(std::string("excitation_") + input)].unit, "1");
  }
  EXPECT_LT(t.Find("excitation_delta_col"), 0);
  EXPECT_LT(t.Find("excitation_delta_ped"), 0);
  const nlohmann::json j = ReadJson(summary);
  EXPECT_EQ(j["excitation"]["mode"], "closed_loop");
  EXPECT_EQ(j["excitation"]["inputs"], nlohmann::json::array({"delta_lat", "delta_lon"}));
  EXPECT_EQ(j["saturated_fraction"], 0.0);
  EXPECT_NE(testing::ReadText(log).find("# excitation: closed_loop on delta_lat, delta_lon"), std::string::npos);
  std::string err;
  EXPECT_EQ(
      RunHeli("check-log " + log + " --mapping " + SourcePath("identification/mappings/heli_sim_log.yaml"), &err, &out),
      0)
      << err << out;
}

// `heli sim --params SET` is `--set parameters=SET`, with a file relative to the current
// directory.
TEST(CliSimulationTest, SimParamsLoadsAParameterSetLikeTheOverride) {
  std::string set = testing::ReadText(SourcePath("params/zhou2017_reconstructed.yaml"));
  set.replace(set.find("name: zhou2017_reconstructed"), 28, "name: fitted_test_set");
  set.replace(set.find("value: 7.495"), 12, "value: 7.9");
  const std::string file = testing::WriteText("fitted.yaml", set);
  const std::string by_option = TempPath("params_option.json"), by_set = TempPath("params_set.json");
  const std::string hover = "sim " + SourcePath("scenarios/hover.yaml") + " --set duration_s=5 ";
  ASSERT_EQ(RunHeli(hover + "--params " + file + " --summary " + by_option), 0);
  ASSERT_EQ(RunHeli(hover + "--set parameters=" + file + " --summary " + by_set), 0);
  nlohmann::json a = ReadJson(by_option), b = ReadJson(by_set);
  EXPECT_EQ(a["parameter_set"], "fitted_test_set");
  for (const char* key : {"rms_position_error_m", "max_position_error_m", "rms_yaw_error_rad"}) {
    EXPECT_EQ(a[key], b[key]) << key;
  }
  // A relative path is relative to the current directory, not to the scenario.
  const std::string relative = std::filesystem::relative(file).string();
  ASSERT_EQ(RunHeli(hover + "--params " + relative + " --summary " + by_option), 0);
  EXPECT_EQ(ReadJson(by_option)["parameter_set"], "fitted_test_set");
  // The heavier plant flies differently from the shipped set.
  ASSERT_EQ(RunHeli(hover + "--params zhou2017_reconstructed --summary " + by_set), 0);
  EXPECT_NE(ReadJson(by_set)["max_position_error_m"], a["max_position_error_m"]);
  std::string err;
  EXPECT_EQ(RunHeli(hover + "--params " + file + " --set parameters=xcell60", &err), 2);
  EXPECT_NE(err.find("--params"), std::string::npos) << err;
  EXPECT_EQ(RunHeli(hover + "--params /nonexistent/set.yaml", &err), 2);
  EXPECT_NE(err.find("parameters"), std::string::npos) << err;
}

// Every command checks all its outputs before it works (issue 13): a directory, a path
// given twice, an input as an output; a scenario file name that is not UTF-8 still gives a
// valid JSON summary (the bytes replaced), not an exception after the run.
TEST(CliSimulationTest, OutputsAreCheckedBeforeTheRunAndJsonIsAlwaysUtf8) {
  const std::string scenario = SourcePath("scenarios/hover.yaml");
  const std::string summary = TempPath("checked_summary.json"), log = TempPath("checked_log.csv");
  std::remove(summary.c_str());
  std::remove(log.c_str());
  std::string err;
  EXPECT_EQ(RunHeli("sim " + scenario + " --log /tmp --summary " + summary, &err), 2);
  EXPECT_NE(err.find("--log /tmp: is a directory; expected a file name"), std::string::npos) << err;
  EXPECT_EQ(RunHeli("sim " + scenario + " --log " + log + " --summary " + log, &err), 2);
  EXPECT_NE(err.find("--summary " + log + ": given already as --log"), std::string::npos) << err;
  const std::string gains = SourcePath("scenarios/gains/pid.yaml");
  EXPECT_EQ(RunHeli("tune " + scenario + " --controller pid --out " + gains, &err), 2);
  EXPECT_NE(err.find("--out " + gains + ": is an input of this command"), std::string::npos) << err;
  EXPECT_EQ(RunHeli("derivatives " + scenario + " --summary " + summary + " --series /nonexistent_dir/s.csv", &err), 2);
  EXPECT_NE(err.find("--series /nonexistent_dir/s.csv: cannot create a file"), std::string::npos) << err;
  EXPECT_FALSE(testing::FileExists(summary));
  EXPECT_FALSE(testing::FileExists(log));
  // Numbers outside their domain are usage errors naming the value (NaN passed CLI11's own checks).
  EXPECT_EQ(RunHeli("trim --yaw nan", &err), 1);
  EXPECT_NE(err.find("--yaw: 'nan' is not a number in [-100, 100]"), std::string::npos) << err;
  EXPECT_EQ(RunHeli("gust-sweep " + scenario + " --max-position-error nan", &err), 1);
  EXPECT_NE(err.find("--max-position-error: 'nan' is not a number > 0"), std::string::npos) << err;

  const std::string odd_name = TempPath("scenario_\xff\xfe.yaml");
  std::string text = ReadText(scenario);
  for (std::size_t at = text.find("gains/"); at != std::string::npos; at = text.find("gains/", at + 1)) {
    const std::string absolute = SourcePath("scenarios/gains/");
    text.replace(at, 6, absolute);
    at += absolute.size() - 1;
  }
  text.replace(text.find("duration_s: 30"), 14, "duration_s: 1");
  WriteFileAtomically(odd_name, text);
  ASSERT_EQ(RunHeli("sim '" + odd_name + "' --summary " + summary, &err), 0) << err;
  const nlohmann::json json = nlohmann::json::parse(ReadText(summary));
  EXPECT_NE(json["scenario_file"].get<std::string>().find("scenario_\xef\xbf\xbd\xef\xbf\xbd.yaml"), std::string::npos);
}

}  // namespace
}  // namespace heli
