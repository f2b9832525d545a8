// `heli check-log` and `heli identify` end to end: the files they write and their keys,
// bit-for-bit reproducibility, and the exit status and message for each kind of bad
// input, with no half-written output left behind.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "runtime/io/atomic_file.h"
#include "runtime/io/csv_table.h"
#include "runtime/model/parameter_set.h"
#include "tests/support/cli_runner.h"
#include "tests/support/identification_support.h"
#include "tests/support/simulated_flight.h"

namespace heli {
namespace {

using testing::Mapping;
using testing::ReadText;
using testing::RunHeli;
using testing::TempPath;

const std::string& SimLog() {
  static const std::string path = [] {
    testing::SimulatedFlightOptions options;
    options.duration_s = 16.0;
    options.sensors = testing::TypicalSensors();
    const std::string p = TempPath("cli_flight.csv");
    testing::WriteSimulatedHelicopterLog(p, LoadParameterSet(kDefaultParameterSet).values, options);
    return p;
  }();
  return path;
}

const std::string kFlapping = " --mapping " + Mapping("heli_sim_log_sensors.yaml") +
                              " --params rotor_time_constant,lat_linkage_gain,hub_stiffness --simulate rates_flapping"
                              " --output-bias roll_rate,pitch_rate --set rotor_time_constant=0.06"
                              // The test's simulated flight applies the cubic spline through its inputs.
                              " --input-interpolation cubic";

TEST(IdentificationCliTest, CheckLogWritesPerChannelScaleBiasAndTimeShift) {
  HELI_REQUIRE_SHARED_DATA("trex550_hover.mat");
  const std::string json_path = TempPath("check.json");
  std::remove(json_path.c_str());
  std::string out;
  ASSERT_EQ(
      RunHeli("check-log " + SimLog() + " --mapping " + Mapping("heli_sim_log_sensors.yaml") + " --json " + json_path,
              nullptr, &out),
      0);
  EXPECT_NE(out.find("roll_rate"), std::string::npos) << out;
  const nlohmann::json j = nlohmann::json::parse(ReadText(json_path));
  for (const char* channel : {"roll_rate", "pitch_rate", "yaw_rate"}) {
    const auto& c = j["channels"][channel];
    EXPECT_TRUE(c["checked"].get<bool>()) << channel;
    for (const char* key : {"scale", "scale_std", "bias", "bias_std", "time_shift_s", "time_shift_s_std"}) {
      EXPECT_TRUE(c[key].is_number()) << channel << "." << key;
    }
  }
  EXPECT_FALSE(j["channels"]["accel_x"]["checked"].get<bool>());
  EXPECT_TRUE(j["consistent"].is_boolean());
  // The simulated gyro bias of roll_rate (0.01 rad/s) is found.
  EXPECT_NEAR(j["channels"]["roll_rate"]["bias"].get<double>(), 0.01, 0.001);
  // Both forms of the real flight run through the command line.
  EXPECT_EQ(RunHeli("check-log " + testing::SharedData("trex550_hover.mat") + " --mapping " +
                    Mapping("trex550_hover_mat.yaml") + " --window 0:30"),
            0);
}

TEST(IdentificationCliTest, IdentifyWritesFitJsonParameterFileAndReport) {
  const std::string fit = TempPath("fit.json"), params = TempPath("fit_params.yaml"), report = TempPath("report");
  std::string err, out;
  ASSERT_EQ(
      RunHeli("identify " + SimLog() + kFlapping + " --out " + fit + " --params-out " + params + " --report " + report,
              &err, &out),
      0)
      << err;
  const nlohmann::json j = nlohmann::json::parse(ReadText(fit));
  for (const char* p : {"rotor_time_constant", "lat_linkage_gain", "hub_stiffness"}) {
    const auto& e = j["parameters"][p];
    for (const char* key : {"estimate", "std", "cr_percent"}) EXPECT_TRUE(e[key].is_number()) << p << "." << key;
    EXPECT_FALSE(e["at_bound"].get<bool>()) << p;
  }
  EXPECT_NEAR(j["parameters"]["rotor_time_constant"]["estimate"].get<double>(), 0.05,
              3 * j["parameters"]["rotor_time_constant"]["std"].get<double>());
  EXPECT_EQ(j["correlation"]["names"].size(), 5u);  // 3 parameters + 2 output biases
  EXPECT_EQ(j["correlation"]["matrix"].size(), 5u);
  EXPECT_DOUBLE_EQ(j["correlation"]["matrix"][0][0].get<double>(), 1.0);
  for (const char* o : {"roll_rate", "pitch_rate"}) {
    EXPECT_TRUE(j["outputs"][o]["rms"].is_number());
    EXPECT_GT(j["outputs"][o]["vaf_percent"].get<double>(), 50.0);
  }
  EXPECT_TRUE(j["warnings"].is_array());
  EXPECT_TRUE(j["compatibility"]["channels"]["roll_rate"]["scale"].is_number());

  // The parameter file loads as a helicopter set and trims.
  const ParameterSet set = LoadParameterSet(params);
  EXPECT_NEAR(set.values(FindParameter("rotor_time_constant")),
              j["parameters"]["rotor_time_constant"]["estimate"].get<double>(), 1e-15);
  EXPECT_NE(set.sources[FindParameter("rotor_time_constant")].find("identified by heli identify"), std::string::npos);
  EXPECT_EQ(RunHeli("trim --params " + params), 0);

  for (const char* file : {"fit.csv", "fit.json", "summary.md", "outputs.png", "residuals.png", "correlation.png"}) {
    EXPECT_TRUE(testing::FileExists(report + "/" + file)) << file;
  }
  const CsvTable trace = ReadCsvTable(report + "/fit.csv");
  EXPECT_GE(trace.Find("roll_rate_residual"), 0);
  EXPECT_EQ(trace.columns[trace.Find("roll_rate_residual")].unit, "rad/s");
}

TEST(IdentificationCliTest, SameInputsGiveTheSameBytes) {
  const std::string a = TempPath("det_a.json"), b = TempPath("det_b.json");
  const std::string pa = TempPath("det_a.yaml"), pb = TempPath("det_b.yaml");
  ASSERT_EQ(RunHeli("identify " + SimLog() + kFlapping + " --out " + a + " --params-out " + pa), 0);
  ASSERT_EQ(RunHeli("identify " + SimLog() + kFlapping + " --out " + b + " --params-out " + pb + " --threads 2"), 0);
  EXPECT_EQ(ReadText(a), ReadText(b));
  // The parameter file names itself after the file; otherwise identical.
  std::string ya = ReadText(pa), yb = ReadText(pb);
  ya.replace(ya.find("det_a"), 5, "det_x");
  yb.replace(yb.find("det_b"), 5, "det_x");
  EXPECT_EQ(ya, yb);
}

// Writes a copy of the simulated log with column `name` replaced by `value` on every row.
std::string WithConstantColumn(const std::string& name, double value) {
  CsvTable table = ReadCsvTable(SimLog());
  const std::string path = TempPath("constant_" + name + ".csv");
  AtomicFileWriter out(path);
  out.stream().precision(17);
  for (size_t c = 0; c < table.columns.size(); ++c) {
    out.stream() << (c ? "," : "") << CsvHeaderField(table.columns[c].name, table.columns[c].unit);
  }
  out.stream() << "\n";
  for (size_t r = 0; r < table.rows(); ++r) {
    for (size_t c = 0; c < table.columns.size(); ++c) {
      out.stream() << (c ? "," : "") << (table.columns[c].name == name ? value : table.columns[c].values[r]);
    }
    out.stream() << "\n";
  }
  out.Commit();
  return path;
}

TEST(IdentificationCliTest, BadInputExitsWithStatusTwoAndAClearMessage) {
  const std::string fit = TempPath("never.json");
  std::remove(fit.c_str());
  std::string err;
  // An unknown parameter name.
  EXPECT_EQ(RunHeli("identify " + SimLog() + " --mapping " + Mapping("heli_sim_log_sensors.yaml") +
                        " --params rotor_time_konstant --out " + fit,
                    &err),
            2);
  EXPECT_NE(err.find("'rotor_time_konstant' is not a parameter of model helicopter"), std::string::npos) << err;
  // A mapping naming an unknown signal.
  const std::string bad_mapping = testing::WriteText(
      "cli_bad_mapping.yaml", "name: m\ntime: {column: time}\nsignals:\n  roll_speed: {column: roll_rate}\n");
  EXPECT_EQ(RunHeli("check-log " + SimLog() + " --mapping " + bad_mapping, &err), 2);
  EXPECT_NE(err.find(bad_mapping + ":4:3: signals.roll_speed: unknown signal"), std::string::npos) << err;
  // A missing column, a NaN, time going backwards.
  const std::string no_column = testing::WriteText("cli_no_column.csv", "time[s],roll[rad]\n0,0\n0.01,0\n");
  EXPECT_EQ(RunHeli("check-log " + no_column + " --mapping " + Mapping("heli_sim_log.yaml"), &err), 2);
  EXPECT_NE(err.find("no column 'north' for signal north"), std::string::npos) << err;
  const std::string mapping = testing::WriteText("cli_mapping.yaml",
                                                 "name: m\ntime: {column: time}\nsignals:\n  roll_rate: {column: p}\n"
                                                 "  pitch_rate: {column: q}\n  yaw_rate: {column: r}\n"
                                                 "  roll: {column: phi}\n  pitch: {column: theta}\n");
  const std::string nan = testing::WriteText(
      "cli_nan.csv", "time[s],p[rad/s],q[rad/s],r[rad/s],phi[rad],theta[rad]\n0,0,0,0,0,0\n0.01,nan,0,0,0,0\n");
  EXPECT_EQ(RunHeli("check-log " + nan + " --mapping " + mapping, &err), 2);
  EXPECT_NE(err.find(nan + ":3: column 'p' (signal roll_rate): value is NaN"), std::string::npos) << err;
  const std::string backwards =
      testing::WriteText("cli_backwards.csv",
                         "time[s],p[rad/s],q[rad/s],r[rad/s],phi[rad],theta[rad]\n0,0,0,0,0,0\n0.02,0,0,0,0,0\n"
                         "0.01,0,0,0,0,0\n");
  EXPECT_EQ(RunHeli("check-log " + backwards + " --mapping " + mapping, &err), 2);
  EXPECT_NE(err.find(backwards + ":4: time 0.01 s is before 0.02 s"), std::string::npos) << err;
  // A log too short for its segments.
  EXPECT_EQ(RunHeli("identify " + SimLog() + kFlapping + " --window 0:0.3 --out " + fit, &err), 2);
  EXPECT_NE(err.find("too short"), std::string::npos) << err;
  // No excitation: a constant lateral stick tells nothing about the lateral linkage gain.
  const std::string still = WithConstantColumn("delta_lat", 0.0);
  EXPECT_EQ(RunHeli("identify " + still + kFlapping + " --no-check --out " + fit, &err), 2);
  EXPECT_NE(err.find("no excitation for lat_linkage_gain"), std::string::npos) << err;
  // Nothing was written by any failed run.
  EXPECT_FALSE(testing::FileExists(fit));
}

// Option values are checked by the command line before anything is read (exit status 1,
// a usage error, with a message naming the option and the value), and --help shows the
// defaults of the library's option structs.
TEST(IdentificationCliTest, OptionValuesAreValidatedAndDefaultsComeFromTheOptionStructs) {
  const std::string identify = "identify never_read.csv --mapping never_read.yaml --params rotor_time_constant ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {identify + "--derivatives numeric", "--derivatives: numeric not in {analytic,autodiff}"},
      {identify + "--loss hubr", "--loss: 'hubr': expected none, huber, cauchy, soft_l1 (optionally :scale)"},
      {identify + "--loss huber:-1", "--loss: 'huber:-1': the scale after ':' must be a positive number"},
      {identify + "--segment 0", "--segment: '0' is not a number > 0"},
      {identify + "--continuity -1", "--continuity: '-1' is not a number >= 0"},
      {identify + "--remove-trim maybe", "--remove-trim: maybe not in {auto,on,off}"},
      {identify + "--model helicopterx", "--model: helicopterx not in {helicopter,mettler_r50,kinematics}"},
      {"check-log never_read.csv --mapping never_read.yaml --threads 0", "--threads: '0' is not a number > 0"}};
  for (const auto& [args, message] : cases) {
    std::string err;
    EXPECT_EQ(RunHeli(args, &err), 1) << args;
    EXPECT_NE(err.find(message), std::string::npos) << args << "\n" << err;
  }
  auto shown = [](double value) {
    std::ostringstream s;
    s << value;
    return s.str();
  };
  const ident::OutputErrorOptions fit;
  std::string help;
  ASSERT_EQ(RunHeli("identify --help", nullptr, &help), 0);
  EXPECT_NE(help.find("--segment FLOAT:POSITIVE=" + shown(fit.segment_s)), std::string::npos) << help;
  EXPECT_NE(help.find("--delay-max FLOAT=" + shown(fit.delay_upper_s)), std::string::npos) << help;
  EXPECT_NE(help.find("--derivatives TEXT:{analytic,autodiff}=analytic"), std::string::npos) << help;
  ASSERT_EQ(RunHeli("check-log --help", nullptr, &help), 0);
  EXPECT_NE(help.find("--segment FLOAT:POSITIVE=" + shown(ident::CompatibilityOptions().segment_s)), std::string::npos)
      << help;
}

TEST(IdentificationCliTest, FailedRunLeavesAnExistingOutputUntouched) {
  const std::string fit = TempPath("kept.json");
  WriteFileAtomically(fit, "previous\n");
  std::string err;
  EXPECT_EQ(RunHeli("identify " + SimLog() + kFlapping + " --window 0:0.3 --out " + fit, &err), 2);
  EXPECT_EQ(ReadText(fit), "previous\n");
}

// A command with several outputs writes all or none: a bad second output is found before
// the work, so the first is not written either; an output that is an input, or given twice,
// is refused (issue 13).
TEST(IdentificationCliTest, SeveralOutputsAreWrittenAllOrNone) {
  const std::string params = TempPath("all_or_none.yaml"), fit = TempPath("all_or_none.json");
  const std::string a_file = testing::WriteText("all_or_none_file.txt", "a file, not a directory\n");
  std::remove(params.c_str());
  std::remove(fit.c_str());
  std::string err;
  EXPECT_EQ(RunHeli("identify " + SimLog() + kFlapping + " --params-out " + params + " --out /nonexistent_dir/fit.json",
                    &err),
            2);
  EXPECT_NE(err.find("--out /nonexistent_dir/fit.json: cannot create a file in /nonexistent_dir"), std::string::npos)
      << err;
  EXPECT_EQ(err.find("iterations"), std::string::npos) << "the fit ran before the outputs were checked:\n" << err;
  EXPECT_FALSE(testing::FileExists(params));
  EXPECT_EQ(RunHeli("check-log " + SimLog() + " --mapping " + Mapping("heli_sim_log_sensors.yaml") + " --json " + fit +
                        " --report " + a_file + "/report",
                    &err),
            2);
  EXPECT_NE(err.find("--report " + a_file + "/report: " + a_file + " is not a directory"), std::string::npos) << err;
  EXPECT_FALSE(testing::FileExists(fit));
  EXPECT_EQ(RunHeli("identify " + SimLog() + kFlapping + " --out " + SimLog(), &err), 2);
  EXPECT_NE(err.find("--out " + SimLog() + ": is an input of this command"), std::string::npos) << err;
  EXPECT_EQ(RunHeli("identify " + SimLog() + kFlapping + " --out " + fit + " --params-out " + fit, &err), 2);
  EXPECT_NE(err.find("--out " + fit + ": given already as --params-out"), std::string::npos) << err;
  EXPECT_FALSE(testing::FileExists(fit));
}

// Values that would have given a misleading message or a plausible wrong result.
TEST(IdentificationCliTest, OutOfDomainValuesAreNamed) {
  std::string err;
  // A cutoff far below the data's lowest frequency (it read as "no excitation").
  EXPECT_EQ(RunHeli("identify " + SimLog() + kFlapping + " --lowpass 1e-7", &err), 2);
  EXPECT_NE(err.find("--lowpass 1e-07 Hz: below 0.06246 Hz, one cycle over the longest selected run (16.01 s)"),
            std::string::npos)
      << err;
  // A segment longer than the data (1e308 overflowed into tiny segments: "too short for
  // the unknowns").
  EXPECT_EQ(RunHeli("identify " + SimLog() + kFlapping + " --segment 1e308", &err), 2);
  EXPECT_NE(err.find("are too short for segments of 1e+308 s"), std::string::npos) << err;
  // Delay bounds the wrong way round.
  EXPECT_EQ(RunHeli("identify " + SimLog() + kFlapping + " --delays delta_lat --delay-min 1 --delay-max 0", &err), 2);
  EXPECT_NE(err.find("must lie in the bounds [1, 0] s, lower below upper"), std::string::npos) << err;
  // A YAML mapping that is not UTF-8, and a directory given as a mapping.
  const std::string latin1 = testing::WriteText("latin1_mapping.yaml", "name: m\xe9\ntime: {column: time}\n");
  EXPECT_EQ(RunHeli("check-log " + SimLog() + " --mapping " + latin1, &err), 2);
  EXPECT_NE(err.find(latin1 + ":1:8: byte 7 is not UTF-8 text"), std::string::npos) << err;
  EXPECT_EQ(RunHeli("check-log " + SimLog() + " --mapping /tmp", &err), 2);
  EXPECT_NE(err.find("/tmp: is a directory, not a YAML file"), std::string::npos) << err;
  EXPECT_EQ(RunHeli("check-log /tmp --mapping " + Mapping("heli_sim_log.yaml"), &err), 2);
  EXPECT_NE(err.find("/tmp: is a directory, not a CSV file"), std::string::npos) << err;
  EXPECT_EQ(RunHeli("log-info /tmp", &err), 2);
  EXPECT_NE(err.find("/tmp: is a directory, not a ULog file"), std::string::npos) << err;
  EXPECT_EQ(RunHeli("freq-fit /tmp --params rotor_time_constant", &err), 2);
  EXPECT_NE(err.find("/tmp: is a directory, not a JSON file"), std::string::npos) << err;
  const std::string wrong_type = testing::WriteText("fr_wrong_type.json", "{\"format\": 5}\n");
  EXPECT_EQ(RunHeli("freq-fit " + wrong_type + " --params rotor_time_constant", &err), 2);
  EXPECT_NE(err.find(wrong_type + ": format: expected \"heli-frequency-responses-1\""), std::string::npos) << err;
}

// Reproducers of issue 26 through the command line: exit 2, the message naming the file and
// the key or option, no output written.
TEST(IdentificationCliTest, ResamplingBeyondTheMemoryBoundIsRefusedBeforeAllocating) {
  testing::TestDirectory dir;
  std::string err;
  // trex550_hover.csv (86 s at 100 Hz) at 1e5 Hz: 8.6e6 samples, about 1 GiB a copy.
  EXPECT_EQ(RunHeli("check-log " + testing::SharedData("trex550_hover.csv") + " --mapping " +
                        Mapping("trex550_hover_csv.yaml") + " --sample-rate 100000 --json " + (dir / "out.json"),
                    &err),
            2);
  EXPECT_NE(err.find("trex550_hover.csv: resampling"), std::string::npos) << err;
  EXPECT_NE(err.find("(--sample-rate"), std::string::npos) << err;
  EXPECT_NE(err.find("at most 512 MiB"), std::string::npos) << err;
  EXPECT_FALSE(testing::FileExists(dir / "out.json"));
}

TEST(IdentificationCliTest, FrequencyResponseFilesWithImpossibleValuesExitTwoNamingTheKey) {
  testing::TestDirectory dir;
  const std::string good =
      "{\"format\": \"heli-frequency-responses-1\", \"log\": \"f.csv\", \"mapping\": \"m.yaml\", "
      "\"sample_rate_hz\": 100, \"conditioning\": \"siso\", \"inputs\": [\"delta_lat\"], \"outputs\": "
      "[\"roll_rate\"], \"pairs\": [{\"input\": \"delta_lat\", \"output\": \"roll_rate\", "
      "\"input_unit\": \"1\", \"output_unit\": \"rad/s\", \"frequency_rad_s\": [1, 2, 4], "
      "\"magnitude_db\": [10, 8, MAG], \"phase_deg\": [-10, -20, -40], \"coherence\": [0.9, 0.9, 0.9], "
      "\"random_error\": [0.1, 0.1, 0.1]}]}";
  auto with = [&](const std::string& name, const std::string& from, const std::string& to) {
    std::string text = good;
    text.replace(text.find(from), from.size(), to);
    if (text.find("MAG") != std::string::npos) text.replace(text.find("MAG"), 3, "6");
    return dir.Write(name, text);
  };
  struct Case {
    std::string file, message;
  };
  const std::string huge = with("huge.json", "MAG", "1e308");
  const std::string duplicate = with("duplicate.json", "\"log\":", "\"sample_rate_hz\": 5, \"log\":");
  const std::string nyquist = with("nyquist.json", "[1, 2, 4]", "[1, 2, 400]");
  for (const Case& c : std::vector<Case>{
           {huge, huge + ": pairs[0].magnitude_db[2]: 1e+308 dB: expected within +-400 dB"},
           {duplicate, duplicate + ": sample_rate_hz: not a frequency-response file: duplicate key"},
           {nyquist, nyquist + ": pairs[0].frequency_rad_s[2]: 400 rad/s is above the Nyquist frequency"},
       }) {
    std::string err;
    EXPECT_EQ(RunHeli("freq-fit " + c.file + " --model mettler_r50 --params l_b --json " + (dir / "fit.json"), &err), 2)
        << c.file;
    EXPECT_NE(err.find(c.message), std::string::npos) << err;
    EXPECT_EQ(err.find("Logging before InitGoogleLogging"), std::string::npos) << err;
    EXPECT_FALSE(testing::FileExists(dir / "fit.json"));
  }
}

TEST(IdentificationCliTest, AMatLogThatIsADirectoryIsNamedAsSuch) {
  testing::TestDirectory dir;
  std::filesystem::create_directories(dir / "flight.mat");
  std::string err;
  EXPECT_EQ(RunHeli("check-log " + (dir / "flight.mat") + " --mapping " + Mapping("trex550_hover_mat.yaml"), &err), 2);
  EXPECT_NE(err.find(dir / "flight.mat" + ": is a directory, not a MATLAB .mat file"), std::string::npos) << err;
}

}  // namespace
}  // namespace heli
