// Log input of identification: mapping files, CSV and MAT logs (the real TREX 550 flight
// in both forms), units and axis conventions, resampling, filtering, and every kind of bad
// input named in issue 5 with the message it must give.
#include <gtest/gtest.h>
#include <matio.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "generated/helicopter/model_info.h"
#include "identification/logs/flight_log_reader.h"
#include "identification/logs/log_mapping.h"
#include "identification/logs/mat_file.h"
#include "identification/logs/signals.h"
#include "identification/logs/uniform_log.h"
#include "identification/time_domain/ident_model.h"
#include "runtime/model/parameter_set.h"
#include "tests/support/identification_support.h"
#include "tests/support/simulated_flight.h"

namespace heli {
namespace {

using ident::FlightLog;
using ident::LoadFlightLog;
using ident::LoadLogMapping;
using testing::ErrorOf;
using testing::WriteText;

constexpr const char* kSimpleMapping =
    "name: simple\n"
    "time: {column: t, unit: ms}\n"
    "signals:\n"
    "  roll_rate: {column: p, unit: deg/s}\n"
    "  pitch_rate: {column: q, unit: rad/s, frame: flu}\n"
    "  v_down: {column: vz, unit: ft/s, frame: enu}\n"
    "  delta_lon: {column: stick, unit: \"1\", sign: -1, scale: 0.002, offset: 3}\n"
    "  yaw: {column: psi, unit: deg, frame: flu_enu}\n"
    "  mass: {column: m, unit: kg, optional: true}\n";

TEST(IdentificationLogTest, ConvertsUnitsAndAxisConventionsToSiFrdNed) {
  const std::string mapping = WriteText("simple_mapping.yaml", kSimpleMapping);
  const std::string log = WriteText("simple.csv",
                                    "# a foreign log\nt,p,q,vz,stick,psi,unused\n"
                                    "0,90,0.5,10,1500,90,nan\n"
                                    "20,-45,-0.25,-10,2000,-170,1\n"
                                    "40,0,0,0,1000,170,2\n");
  const FlightLog flight = LoadFlightLog(log, LoadLogMapping(mapping));
  ASSERT_EQ(flight.time.size(), 3u);
  EXPECT_DOUBLE_EQ(flight.time[1], 0.02);   // ms -> s
  EXPECT_EQ(flight.Find("mass"), nullptr);  // optional and absent
  EXPECT_NEAR(flight.Find("roll_rate")->values[0], M_PI / 2, 1e-15);
  EXPECT_DOUBLE_EQ(flight.Find("pitch_rate")->values[0], -0.5);      // FLU: pitch rate flips
  EXPECT_DOUBLE_EQ(flight.Find("v_down")->values[0], -10 * 0.3048);  // ENU up -> down, ft -> m
  EXPECT_DOUBLE_EQ(flight.Find("delta_lon")->values[0], 0.0);        // -(1500 * 0.002) + 3
  EXPECT_DOUBLE_EQ(flight.Find("delta_lon")->values[1], -1.0);
  // ENU yaw from east counter-clockwise: psi_NED = pi/2 - psi_ENU (0, 260, -80 deg), then
  // unwrapped so that it is continuous: 0, -100, -80 deg.
  const std::vector<double>& yaw = flight.Find("yaw")->values;
  EXPECT_NEAR(yaw[0], 0.0, 1e-15);
  EXPECT_NEAR(yaw[1], -100 * M_PI / 180, 1e-12);
  EXPECT_NEAR(yaw[2], -80 * M_PI / 180, 1e-12);
}

TEST(IdentificationLogTest, SimulatorLogsLoadWithTheShippedMapping) {
  testing::SimulatedFlightOptions options;
  options.duration_s = 1.0;
  const std::string path = testing::TempPath("sim_format.csv");
  testing::WriteSimulatedHelicopterLog(path, LoadParameterSet(kDefaultParameterSet).values, options);
  const FlightLog log = LoadFlightLog(path, LoadLogMapping(testing::Mapping("heli_sim_log.yaml")));
  EXPECT_EQ(log.time.size(), 101u);
  for (int i = 0; i < plant::state::kSize; ++i) EXPECT_NE(log.Find(plant::state::kInfo[i].name), nullptr);
  for (int j = 0; j < plant::input::kSize; ++j) EXPECT_NE(log.Find(plant::input::kInfo[j].name), nullptr);
  EXPECT_NE(log.Find("mass"), nullptr);
  EXPECT_NE(log.Find("wind_body_z"), nullptr);
  // The sensors-only mapping leaves the simulator's true flapping out.
  const FlightLog sensors = LoadFlightLog(path, LoadLogMapping(testing::Mapping("heli_sim_log_sensors.yaml")));
  EXPECT_EQ(sensors.Find("flap_lat"), nullptr);
  EXPECT_NE(sensors.Find("roll_rate"), nullptr);
}

TEST(IdentificationLogTest, EveryModelVariableIsAKnownSignalWithTheSameUnit) {
  for (const std::string& name : ident::IdentModelNames()) {
    const auto model = ident::MakeIdentModel(name);
    for (int i = 0; i < model->num_states(); ++i) {
      const ident::SignalInfo* s = ident::FindSignal(model->state(i).name);
      ASSERT_NE(s, nullptr) << name << " state " << model->state(i).name;
      EXPECT_EQ(std::string(s->unit), model->state(i).unit) << model->state(i).name;
    }
    for (int j = 0; j < model->num_inputs(); ++j) {
      const ident::SignalInfo* s = ident::FindSignal(model->input(j).name);
      ASSERT_NE(s, nullptr) << name << " input " << model->input(j).name;
      EXPECT_EQ(std::string(s->unit), model->input(j).unit);
    }
    for (int e = 0; e < model->num_exogenous(); ++e) EXPECT_NE(ident::FindSignal(model->exogenous_name(e)), nullptr);
  }
}

TEST(IdentificationLogTest, Trex550CsvAndMatLoadAlike) {
  HELI_REQUIRE_SHARED_DATA("trex550_hover.csv");
  HELI_REQUIRE_SHARED_DATA("trex550_hover.mat");
  const FlightLog csv = LoadFlightLog(testing::SharedData("trex550_hover.csv"),
                                      LoadLogMapping(testing::Mapping("trex550_hover_csv.yaml")));
  const FlightLog mat = LoadFlightLog(testing::SharedData("trex550_hover.mat"),
                                      LoadLogMapping(testing::Mapping("trex550_hover_mat.yaml")));
  ASSERT_EQ(csv.time.size(), 8590u);
  ASSERT_EQ(mat.time.size(), 8590u);
  EXPECT_NEAR(mat.time.back(), 85.89, 1e-9);
  ASSERT_EQ(csv.signals.size(), mat.signals.size());
  for (const ident::LogSignal& s : csv.signals) {
    const ident::LogSignal* m = mat.Find(s.name);
    ASSERT_NE(m, nullptr) << s.name;
    double worst = 0.0;
    for (size_t k = 0; k < s.values.size(); ++k) {
      // The CSV holds six significant digits of the MAT file's doubles.
      worst = std::max(worst, std::abs(s.values[k] - m->values[k]) / (1e-5 + std::abs(m->values[k])));
    }
    EXPECT_LT(worst, 1e-5) << s.name;
  }
  // y2_v is LPOS.VX: the north velocity.
  EXPECT_NEAR(csv.Find("v_north")->values[0], 0.400037, 1e-12);
}

TEST(IdentificationLogTest, ResamplesOnTheLogsOwnTimeStampsAndMarksGaps) {
  const std::string mapping = WriteText("ramp_mapping.yaml",
                                        "name: ramp\ntime: {column: t, unit: s}\nsignals:\n"
                                        "  roll: {column: x, unit: rad}\n");
  // Non-uniform stamps and a 1 s gap; x = 2 t + 1 is linear, so interpolation is exact.
  std::string text = "t,x\n";
  std::vector<double> t = {0.0, 0.013, 0.019, 0.031, 0.04, 0.052, 1.052, 1.06, 1.071, 1.08};
  for (const double v : t) text += std::to_string(v) + "," + std::to_string(2 * v + 1) + "\n";
  const FlightLog flight = LoadFlightLog(WriteText("ramp.csv", text), LoadLogMapping(mapping));
  ident::ResampleOptions options;
  options.sample_rate_hz = 100.0;
  const ident::UniformLog log = ident::Resample(flight, options);
  EXPECT_DOUBLE_EQ(log.dt, 0.01);
  ASSERT_EQ(log.size, 109);
  const std::vector<double>& x = *log.Find("roll");
  for (int k = 0; k < log.size; ++k) EXPECT_NEAR(x[k], 2 * log.time(k) + 1, 1e-12) << k;
  EXPECT_TRUE(log.valid[5]);    // 0.05 s, inside a normal step
  EXPECT_FALSE(log.valid[50]);  // 0.5 s, inside the gap
  const auto runs = ident::SelectRuns(log, {});
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].first, 0);
  EXPECT_EQ(runs[1].first + runs[1].second, log.size);
  const auto windowed = ident::SelectRuns(log, {{1.0, 2.0}});
  ASSERT_EQ(windowed.size(), 1u);
  EXPECT_GE(log.time(windowed[0].first), 1.0);
}

TEST(IdentificationLogTest, ZeroPhaseLowPassKeepsPhaseAndRemovesVibration) {
  const double dt = 0.01;
  std::vector<double> slow(2000), fast(2000), both(2000);
  for (int k = 0; k < 2000; ++k) {
    slow[k] = std::sin(2 * M_PI * 0.5 * k * dt);
    fast[k] = 0.5 * std::sin(2 * M_PI * 30.0 * k * dt);
    both[k] = slow[k] + fast[k];
  }
  ident::ZeroPhaseLowPass(dt, 5.0, &both, {{0, 2000}});
  double worst = 0.0;
  for (int k = 200; k < 1800; ++k) worst = std::max(worst, std::abs(both[k] - slow[k]));
  EXPECT_LT(worst, 0.01);  // 0.5 Hz kept without delay, 30 Hz gone
  EXPECT_NE(ErrorOf([&] { ident::ZeroPhaseLowPass(dt, 60.0, &both, {{0, 2000}}); }).find("Nyquist"), std::string::npos);
  // A cutoff far below the sample rate: the edge padding (3 cutoff periods, more samples
  // than an int holds) is capped by the run's length instead of overflowing.
  std::vector<double> constant(2000, 1.25);
  ident::ZeroPhaseLowPass(dt, 1e-9, &constant, {{0, 2000}});
  for (const double v : constant) EXPECT_NEAR(v, 1.25, 1e-9);
}

// ---- bad input ---------------------------------------------------------------------------

TEST(IdentificationLogTest, StrayTimeStampIsNamedNotResampled) {
  // 50 s at 100 Hz, then one stamp at 1e6 s: resampling would allocate 1e8 samples per
  // signal; it is refused before allocating, naming the step.
  ident::FlightLog log;
  log.path = "stray.csv";
  for (int k = 0; k < 5000; ++k) log.time.push_back(0.01 * k);
  log.time.push_back(1e6);
  ident::LogSignal signal;
  signal.name = "roll_rate";
  signal.values.assign(log.time.size(), 0.0);
  log.signals.push_back(signal);
  const std::string e = ErrorOf([&] { ident::Resample(log); });
  EXPECT_NE(e.find("stray.csv: resampling"), std::string::npos) << e;
  EXPECT_NE(e.find("samples 5000 and 5001 (time 49.99 s to 1e+06 s)"), std::string::npos) << e;
  EXPECT_NE(e.find("a stray time stamp"), std::string::npos) << e;
  // A sample rate absurd for the log, the same.
  log.time.back() = 50.0;
  ident::ResampleOptions options;
  options.sample_rate_hz = 1e9;
  EXPECT_NE(ErrorOf([&] { ident::Resample(log, options); }).find("would make"), std::string::npos);
}

std::string LoadError(const std::string& mapping_text, const std::string& log_text, std::string* log_path = nullptr) {
  const std::string mapping = WriteText("bad_mapping.yaml", mapping_text);
  const std::string log = WriteText("bad_log.csv", log_text);
  if (log_path) *log_path = log;
  return ErrorOf([&] { LoadFlightLog(log, LoadLogMapping(mapping)); });
}

const char* kMapping = "name: m\ntime: {column: time}\nsignals:\n  roll_rate: {column: p}\n";

TEST(IdentificationLogTest, MappingErrorsNameFileLineAndKey) {
  const std::string unknown =
      WriteText("unknown_signal.yaml", "name: m\ntime: {column: t, unit: s}\nsignals:\n  rol_rate: {column: p}\n");
  std::string e = ErrorOf([&] { LoadLogMapping(unknown); });
  EXPECT_NE(e.find(unknown + ":4:3: signals.rol_rate: unknown signal"), std::string::npos) << e;
  EXPECT_NE(e.find("roll_rate"), std::string::npos) << e;  // the known ones are listed
  const std::string unit = WriteText(
      "unknown_unit.yaml", "name: m\ntime: {column: t, unit: s}\nsignals:\n  roll_rate: {column: p, unit: dps}\n");
  e = ErrorOf([&] { LoadLogMapping(unit); });
  EXPECT_NE(e.find("signals.roll_rate.unit: unknown unit 'dps'"), std::string::npos) << e;
  const std::string dimension = WriteText(
      "wrong_dimension.yaml", "name: m\ntime: {column: t, unit: s}\nsignals:\n  roll_rate: {column: p, unit: m/s}\n");
  e = ErrorOf([&] { LoadLogMapping(dimension); });
  EXPECT_NE(e.find("'m/s' cannot be converted to rad/s"), std::string::npos) << e;
  const std::string frame = WriteText(
      "wrong_frame.yaml", "name: m\ntime: {column: t, unit: s}\nsignals:\n  delta_lat: {column: d, frame: flu}\n");
  e = ErrorOf([&] { LoadLogMapping(frame); });
  EXPECT_NE(e.find("does not apply to this signal"), std::string::npos) << e;
  const std::string unknown_frame = WriteText(
      "unknown_frame.yaml", "name: m\ntime: {column: t, unit: s}\nsignals:\n  roll_rate: {column: p, frame: fru}\n");
  e = ErrorOf([&] { LoadLogMapping(unknown_frame); });
  EXPECT_NE(e.find(unknown_frame + ":4:14: signals.roll_rate.frame: 'fru' does not apply to this signal; expected "
                                   "frd or flu (body axes)"),
            std::string::npos)
      << e;
  const std::string time_frame =
      WriteText("time_frame.yaml", "name: m\ntime: {column: t, frame: frd}\nsignals:\n  roll: {column: a}\n");
  e = ErrorOf([&] { LoadLogMapping(time_frame); });
  EXPECT_NE(e.find("time.frame: time has no frame"), std::string::npos) << e;
  const std::string twice =
      WriteText("twice.yaml", "name: m\ntime: {column: t}\nsignals:\n  roll: {column: a}\n  roll: {column: b}\n");
  e = ErrorOf([&] { LoadLogMapping(twice); });
  EXPECT_NE(e.find("signals.roll"), std::string::npos) << e;
  const std::string key =
      WriteText("unknown_key.yaml", "name: m\ntime: {column: t}\nsignals:\n  roll: {column: a, units: rad}\n");
  e = ErrorOf([&] { LoadLogMapping(key); });
  EXPECT_NE(e.find("signals.roll.units: unknown key"), std::string::npos) << e;
  const std::string no_time = WriteText("no_time.yaml", "name: m\nsignals:\n  roll: {column: a}\n");
  EXPECT_NE(ErrorOf([&] { LoadLogMapping(no_time); }).find("time: missing"), std::string::npos);
}

TEST(IdentificationLogTest, MissingColumnNamesTheLogTheColumnAndTheMappingEntry) {
  std::string log;
  const std::string e = LoadError(kMapping, "time[s],q[rad/s]\n0,1\n0.01,2\n", &log);
  EXPECT_NE(e.find(log + ": no column 'p' for signal roll_rate"), std::string::npos) << e;
  EXPECT_NE(e.find("bad_mapping.yaml:4:"), std::string::npos) << e;
  EXPECT_NE(e.find("the log's columns are: time, q"), std::string::npos) << e;
}

TEST(IdentificationLogTest, NonNumericNanAndUnitsAreRejectedWithTheLine) {
  std::string log;
  std::string e = LoadError(kMapping, "time[s],p[rad/s]\n0,1\n0.01,fast\n", &log);
  EXPECT_NE(e.find(log + ":3: column 'p': expected a number, got 'fast'"), std::string::npos) << e;
  e = LoadError(kMapping, "time[s],p[rad/s]\n0,1\n# comment\n0.01,nan\n", &log);
  EXPECT_NE(e.find(log + ":4: column 'p' (signal roll_rate): value is NaN"), std::string::npos) << e;
  e = LoadError(kMapping, "time[s],p[rad/s]\n0,1\n0.01,inf\n", &log);
  EXPECT_NE(e.find("value is infinite"), std::string::npos) << e;
  e = LoadError(kMapping, "time[s],p\n0,1\n0.01,2\n", &log);
  EXPECT_NE(e.find("column 'p' (roll_rate) has no unit in its header, and the mapping"), std::string::npos) << e;
  e = LoadError("name: m\ntime: {column: time}\nsignals:\n  roll_rate: {column: p, unit: rad/s}\n",
                "time[s],p[deg/s]\n0,1\n0.01,2\n", &log);
  EXPECT_NE(e.find("has unit [deg/s] in its header but the mapping"), std::string::npos) << e;
}

// A header's unit of another quantity than the signal's, with no unit in the mapping, is an
// error naming the mapping key and the column (issue 26): metres read as rad/s otherwise.
TEST(IdentificationLogTest, HeaderUnitOfAnotherQuantityIsAnErrorNamingTheKeyAndTheColumn) {
  std::string log;
  const std::string e = LoadError(kMapping, "time[s],p[m]\n0,1\n0.01,2\n", &log);
  EXPECT_NE(e.find(log + ": column 'p' has unit [m] in its header, which cannot be converted to rad/s for " +
                   "signals.roll_rate (mapping "),
            std::string::npos)
      << e;
  EXPECT_EQ(LoadError(kMapping, "time[ms],p[deg/s]\n0,1\n10,2\n"), "");
  EXPECT_NE(LoadError(kMapping, "time[m],p[rad/s]\n0,1\n0.01,2\n").find("cannot be converted to s for time"),
            std::string::npos);
}

// The resampled log is bounded by what it takes in memory, samples x signals (issue 26):
// 1e7 samples of 30 signals (a 100 s log at --sample-rate 1e5) would be 2.4 GiB a copy.
TEST(IdentificationLogTest, ResamplingBeyondTheMemoryBoundNamesTheRateAndTheBound) {
  ident::FlightLog log;
  log.path = "wide.csv";
  for (int k = 0; k < 10001; ++k) log.time.push_back(0.01 * k);
  for (int c = 0; c < 30; ++c) {
    ident::LogSignal signal;
    signal.name = "s" + std::to_string(c);
    signal.values.assign(log.time.size(), 0.0);
    log.signals.push_back(signal);
  }
  ident::ResampleOptions options;
  options.sample_rate_hz = 1e5;  // 1e7 samples: within 2e7 and 1000 per stamp
  const std::string e = ErrorOf([&] { ident::Resample(log, options); });
  EXPECT_NE(e.find("wide.csv: resampling 100 s at 100000 Hz (--sample-rate"), std::string::npos) << e;
  EXPECT_NE(e.find("samples of 30 signals: 2451 MiB"), std::string::npos) << e;
  EXPECT_NE(e.find("at most 512 MiB"), std::string::npos) << e;
  EXPECT_LE(ident::kMaxResampledLogBytes * ident::kResampledLogCopies, 2e9);
  options.sample_rate_hz = 1e4;  // 1e6 samples: 0.25 GiB
  EXPECT_NO_THROW(ident::Resample(log, options));
}

TEST(IdentificationLogTest, NonMonotonicDuplicatedAndTooShortTimeAreRejected) {
  std::string log;
  std::string e = LoadError(kMapping, "time[s],p[rad/s]\n0,1\n0.02,1\n0.01,1\n", &log);
  EXPECT_NE(e.find(log + ":4: time 0.01 s is before 0.02 s on the previous row (non-monotonic)"), std::string::npos)
      << e;
  e = LoadError(kMapping, "time[s],p[rad/s]\n0,1\n0.01,1\n0.01,2\n", &log);
  EXPECT_NE(e.find(log + ":4: time 0.01 s repeats the previous time stamp (duplicated sample)"), std::string::npos)
      << e;
  e = LoadError(kMapping, "time[s],p[rad/s]\n0,1\n", &log);
  EXPECT_NE(e.find("1 sample(s); a log needs at least two"), std::string::npos) << e;
}

TEST(IdentificationLogTest, MatErrorsNameTheFileAndTheVariable) {
  HELI_REQUIRE_SHARED_DATA("trex550_hover.csv");
  HELI_REQUIRE_SHARED_DATA("trex550_hover.mat");
  const std::string trex = testing::SharedData("trex550_hover.mat");
  const std::string missing = WriteText("mat_missing.yaml",
                                        "name: m\ntime: {variable: t, unit: s}\nsignals:\n"
                                        "  roll_rate: {variable: rates, column: 1, unit: rad/s}\n");
  std::string e = ErrorOf([&] { LoadFlightLog(trex, LoadLogMapping(missing)); });
  EXPECT_NE(e.find(trex + ": variable 'rates' not found (the file holds: "), std::string::npos) << e;
  EXPECT_NE(e.find("outr"), std::string::npos) << e;
  const std::string column = WriteText("mat_column.yaml",
                                       "name: m\ntime: {variable: t, unit: s}\nsignals:\n"
                                       "  roll_rate: {variable: outr, column: 11, unit: rad/s}\n");
  e = ErrorOf([&] { LoadFlightLog(trex, LoadLogMapping(column)); });
  EXPECT_NE(e.find("variable 'outr' has 10 columns, the mapping"), std::string::npos) << e;
  // A column number too large for a long (it used to wrap to -1 and read out of bounds).
  const std::string huge = WriteText("mat_column_huge.yaml",
                                     "name: m\ntime: {variable: t, unit: s}\nsignals:\n"
                                     "  roll_rate: {variable: outr, column: 99999999999999999999, unit: rad/s}\n");
  e = ErrorOf([&] { LoadFlightLog(trex, LoadLogMapping(huge)); });
  EXPECT_NE(e.find("expected a column number (1, 2, ...) of variable 'outr', got '99999999999999999999'"),
            std::string::npos)
      << e;
  const std::string large = WriteText("mat_column_large.yaml",
                                      "name: m\ntime: {variable: t, unit: s}\nsignals:\n"
                                      "  roll_rate: {variable: outr, column: 4294967297, unit: rad/s}\n");
  e = ErrorOf([&] { LoadFlightLog(trex, LoadLogMapping(large)); });
  EXPECT_NE(e.find("variable 'outr' has 10 columns, the mapping"), std::string::npos) << e;
  const std::string not_mat = WriteText("not_a_mat.mat", "this is text\n");
  e = ErrorOf([&] { LoadFlightLog(not_mat, LoadLogMapping(missing)); });
  EXPECT_NE(e.find(not_mat + ": cannot open as a MATLAB .mat file"), std::string::npos) << e;
  e = ErrorOf([&] { LoadFlightLog(testing::TempPath("log.bin"), LoadLogMapping(missing)); });
  EXPECT_NE(e.find("cannot tell the log format"), std::string::npos) << e;
}

// A compressed variable whose zlib stream is damaged: libmatio reports the failure
// ("inflate returned data error") through its log and hands back what it could; those
// values must not be used as a log's.
TEST(IdentificationLogTest, CorruptCompressedMatIsRefusedWithLibmatiosMessage) {
  const std::string path = testing::TempPath("compressed.mat");
  std::vector<double> t(5000);
  for (size_t i = 0; i < t.size(); ++i) t[i] = std::sin(0.01 * i) + 1e-3 * std::cos(0.37 * i * i);
  {
    mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
    ASSERT_NE(mat, nullptr);
    size_t dims[2] = {t.size(), 1};
    matvar_t* var = Mat_VarCreate("t", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, t.data(), MAT_F_DONT_COPY_DATA);
    ASSERT_EQ(Mat_VarWrite(mat, var, MAT_COMPRESSION_ZLIB), 0);
    Mat_VarFree(var);
    Mat_Close(mat);
  }
  ASSERT_EQ(ident::ReadMatVariable(path, "t").data, t);
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  for (size_t i = bytes.size() / 2; i < bytes.size() / 2 + 64; ++i) bytes[i] = static_cast<char>(bytes[i] ^ 0x5a);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  const std::string e = ErrorOf([&] { ident::ReadMatVariable(path, "t"); });
  EXPECT_NE(e.find(path + ": variable 't'"), std::string::npos) << e;
  EXPECT_NE(e.find("libmatio"), std::string::npos) << e;
}

// A MAT file's declared sizes are checked against the file before libmatio allocates them
// (fuzz/mat_log_fuzz.cc found a 448-byte file asking libmatio for a 3 GB variable name).
std::string MatLevel5(const std::vector<std::uint32_t>& words) {
  std::string bytes = std::string("MATLAB 5.0 MAT-file").append(116 - 19, ' ') + std::string(8, '\0');
  bytes += std::string("\x00\x01IM", 4);
  for (const std::uint32_t w : words) {
    for (int k = 0; k < 4; ++k) bytes += static_cast<char>((w >> (8 * k)) & 0xff);
  }
  return bytes;
}

TEST(IdentificationLogTest, MatDeclaredSizesAreBoundedBeforeReading) {
  const std::string mapping = WriteText("mat_bounds.yaml",
                                        "name: m\ntime: {variable: t, unit: s}\nsignals:\n"
                                        "  roll_rate: {variable: t, unit: rad/s}\n");
  // miMATRIX of 48 bytes: flags (double), dimensions 1 x 1, then a name of 3157476097 bytes.
  const std::string name =
      WriteText("mat_huge_name.mat", MatLevel5({14, 48, 6, 8, 6, 0, 5, 8, 1, 1, 1, 3157476097u, 0, 0}));
  std::string e = ErrorOf([&] { LoadFlightLog(name, LoadLogMapping(mapping)); });
  EXPECT_NE(e.find(name + ": byte 168: a data element declares 3157476097 bytes, only 8 follow"), std::string::npos)
      << e;
  EXPECT_NE(ErrorOf([&] { ident::MatVariableNames(name); }).find("byte 168"), std::string::npos);
  // 100000 x 100000 doubles declared in a 64-byte matrix.
  const std::string elements =
      WriteText("mat_huge_dims.mat", MatLevel5({14, 64, 6, 8, 6, 0, 5, 8, 100000, 100000, 1, 1, 't', 0, 9, 8, 0, 0}));
  e = ErrorOf([&] { LoadFlightLog(elements, LoadLogMapping(mapping)); });
  EXPECT_NE(e.find(elements + ": byte 136: a variable declares more than 134217728 elements in 64 bytes (limit "
                              "134217728 elements)"),
            std::string::npos)
      << e;
}

}  // namespace
}  // namespace heli
