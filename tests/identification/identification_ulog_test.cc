// PX4 ULog input (identification/logs/ulog_file.h, ulog_flight_log.h, issue 11 part 6): the
// reader against an independent reference on the two real logs in ../shared/data/px4/, the
// format's features and bad input on small logs written here byte by byte, truncated and
// corrupted copies of a real log (an InputError or a documented partial read, never a
// crash), the mapping path end to end, and `heli log-info`.
//
// The reference numbers of the real logs are those of PX4's own parser, pyulog
// (github.com/PX4/pyulog, commit 3cf17793f147, pyulog/core.py run with /usr/bin/python3 and
// Debian's numpy outside this repository): ULog(path).data_list gives each topic's
// (name, multi_id, len(data['timestamp'])); msg_info_dict, initial_parameters,
// changed_parameters, logged_messages, dropouts, _sync_seq_cnt the other counts, and
// get_dataset(name, instance).data[field][i] the values.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "identification/compatibility/compatibility_check.h"
#include "identification/logs/flight_log_reader.h"
#include "identification/logs/log_mapping.h"
#include "identification/logs/ulog_file.h"
#include "identification/pipeline/identify.h"
#include "tests/support/cli_runner.h"
#include "tests/support/identification_support.h"

namespace heli {
namespace {

using ident::ReadUlogFile;
using ident::UlogFile;
using ident::UlogTopic;
using testing::ErrorOf;
using testing::Mapping;
using testing::SharedData;
using testing::TempPath;

using TopicCount = std::tuple<const char*, int, size_t>;

// pyulog: [(d.name, d.multi_id, len(d.data['timestamp'])) for d in ULog(path).data_list]
const std::vector<TopicCount> kSampleTopics = {
    {"actuator_controls_0", 0, 3269},
    {"actuator_outputs", 0, 1311},
    {"commander_state", 0, 678},
    {"control_state", 0, 3268},
    {"cpuload", 0, 69},
    {"ekf2_innovations", 0, 3271},
    {"estimator_status", 0, 1311},
    {"sensor_combined", 0, 17070},
    {"sensor_preflight", 0, 17072},
    {"telemetry_status", 0, 70},
    {"vehicle_attitude", 0, 6461},
    {"vehicle_attitude_setpoint", 0, 3272},
    {"vehicle_local_position", 0, 678},
    {"vehicle_rates_setpoint", 0, 6448},
    {"vehicle_status", 0, 294},
};
const std::vector<TopicCount> kSmallLogTopics = {
    {"actuator_armed", 0, 14},
    {"actuator_controls_0", 0, 1812},
    {"actuator_controls_1", 0, 1812},
    {"actuator_outputs", 0, 65},
    {"actuator_outputs", 1, 65},
    {"airspeed", 0, 595},
    {"airspeed_validated", 0, 8},
    {"battery_status", 0, 21},
    {"battery_status", 1, 21},
    {"commander_state", 0, 14},
    {"cpuload", 0, 14},
    {"differential_pressure", 0, 6},
    {"differential_pressure", 1, 6},
    {"ekf2_timestamps", 0, 1297},
    {"ekf_gps_drift", 0, 28},
    {"estimator_innovation_test_ratios", 0, 33},
    {"estimator_innovation_variances", 0, 33},
    {"estimator_innovations", 0, 33},
    {"estimator_sensor_bias", 0, 7},
    {"estimator_status", 0, 636},
    {"input_rc", 0, 13},
    {"logger_status", 0, 7},
    {"manual_control_setpoint", 0, 33},
    {"mission", 0, 1},
    {"multirotor_motor_limits", 0, 7},
    {"position_setpoint_triplet", 0, 1},
    {"px4io_status", 0, 7},
    {"rate_ctrl_status", 0, 33},
    {"safety", 0, 8},
    {"sensor_accel", 0, 6},
    {"sensor_accel", 1, 6},
    {"sensor_accel", 2, 6},
    {"sensor_baro", 0, 6},
    {"sensor_baro", 1, 6},
    {"sensor_combined", 0, 1298},
    {"sensor_gyro", 0, 6},
    {"sensor_gyro", 1, 6},
    {"sensor_gyro", 2, 6},
    {"sensor_mag", 0, 6},
    {"sensor_mag", 1, 6},
    {"sensor_preflight", 0, 7},
    {"sensor_selection", 0, 1},
    {"system_power", 0, 13},
    {"telemetry_status", 0, 8},
    {"telemetry_status", 1, 8},
    {"test_motor", 0, 1},
    {"vehicle_air_data", 0, 120},
    {"vehicle_angular_acceleration", 0, 1811},
    {"vehicle_angular_velocity", 0, 1812},
    {"vehicle_attitude", 0, 1298},
    {"vehicle_attitude_setpoint", 0, 65},
    {"vehicle_command", 0, 1},
    {"vehicle_control_mode", 0, 14},
    {"vehicle_gps_position", 0, 32},
    {"vehicle_imu", 0, 12},
    {"vehicle_imu", 1, 12},
    {"vehicle_imu", 2, 12},
    {"vehicle_imu_status", 0, 6},
    {"vehicle_imu_status", 1, 7},
    {"vehicle_imu_status", 2, 6},
    {"vehicle_land_detected", 0, 11},
    {"vehicle_local_position", 0, 636},
    {"vehicle_magnetometer", 0, 319},
    {"vehicle_rates_setpoint", 0, 319},
    {"vehicle_status", 0, 14},
    {"vehicle_status_flags", 0, 14},
    {"vtol_vehicle_status", 0, 33},
    {"wind_estimate", 0, 8},
    {"wind_estimate", 1, 8},
    {"yaw_estimator_status", 0, 8},
};

void ExpectTopicCounts(const UlogFile& file, const std::vector<TopicCount>& expected) {
  std::vector<TopicCount> with_data;
  for (const UlogTopic& t : file.topics) {
    if (t.samples > 0) with_data.emplace_back(t.name.c_str(), t.multi_id, t.samples);
  }
  ASSERT_EQ(with_data.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_STREQ(std::get<0>(with_data[i]), std::get<0>(expected[i]));
    EXPECT_EQ(std::get<1>(with_data[i]), std::get<1>(expected[i])) << std::get<0>(expected[i]);
    EXPECT_EQ(std::get<2>(with_data[i]), std::get<2>(expected[i])) << std::get<0>(expected[i]);
  }
}

const UlogFile& Sample() {
  static const UlogFile file = ReadUlogFile(SharedData("px4/sample.ulg"));
  return file;
}

const UlogFile& SmallLog() {
  static const UlogFile file = ReadUlogFile(SharedData("px4/sample_log_small.ulg"));
  return file;
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string WriteBytes(const std::string& name, const std::string& bytes) {
  const std::string path = TempPath(name);
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

bool AnyContains(const std::vector<std::string>& lines, const std::string& part) {
  for (const std::string& l : lines) {
    if (Contains(l, part)) return true;
  }
  return false;
}

TEST(IdentificationUlogTest, SampleLogMatchesPyulog) {
  HELI_REQUIRE_SHARED_DATA("px4/sample.ulg");
  const UlogFile& f = Sample();
  EXPECT_EQ(f.version, 0);
  EXPECT_EQ(f.start_timestamp_us, 112500176u);
  EXPECT_EQ(f.last_timestamp_us, 181493506u);
  EXPECT_EQ(f.formats.size(), 103u);
  ExpectTopicCounts(f, kSampleTopics);
  ASSERT_EQ(f.info.size(), 4u);
  EXPECT_EQ(f.FindInfo("ver_hw")->text, "AUAV_X21");
  EXPECT_EQ(f.FindInfo("ver_sw")->text, "fd483321a5cf50ead91164356d15aa474643aa73");
  EXPECT_TRUE(f.multi_info.empty());
  EXPECT_EQ(f.parameters.size(), 493u);
  EXPECT_TRUE(f.default_parameters.empty());
  // pyulog changed_parameters: (158196367, 'COM_AUTOS_PAR', 0), (158196367, 'MPC_Z_VEL_MAX_DN', 1.0), ...
  ASSERT_EQ(f.parameter_changes.size(), 6u);
  EXPECT_EQ(f.parameter_changes[0].timestamp_us, 158196367u);
  EXPECT_EQ(f.parameter_changes[0].value.key, "COM_AUTOS_PAR");
  EXPECT_EQ(f.parameter_changes[5].timestamp_us, 176400452u);
  EXPECT_EQ(f.parameter_changes[5].value.number, 1.0);
  // Four "[sensors] no barometer found" errors (level byte '3').
  ASSERT_EQ(f.messages.size(), 4u);
  EXPECT_EQ(f.messages[0].level, 3);
  EXPECT_EQ(f.messages[0].tag, -1);
  EXPECT_EQ(f.messages[0].timestamp_us, 158215813u);
  EXPECT_EQ(f.messages[0].text, "[sensors] no barometer found on /dev/baro0 (2)");
  // pyulog dropouts: (112574774, 0), (112574774, 26), (112614307, 31), (153855108, 62).
  ASSERT_EQ(f.dropouts.size(), 4u);
  EXPECT_EQ(f.TotalDropoutMs(), 119);
  EXPECT_EQ(f.dropouts[1].timestamp_us, 112574774u);
  EXPECT_EQ(f.dropouts[3].timestamp_us, 153855108u);
  EXPECT_EQ(f.dropouts[3].duration_ms, 62);
  EXPECT_EQ(f.sync_messages, 0);
  EXPECT_TRUE(f.warnings.empty()) << f.warnings.front();
}

TEST(IdentificationUlogTest, SmallLogMatchesPyulog) {
  HELI_REQUIRE_SHARED_DATA("px4/sample_log_small.ulg");
  const UlogFile& f = SmallLog();
  EXPECT_EQ(f.version, 1);
  EXPECT_EQ(f.start_timestamp_us, 20309082u);
  EXPECT_EQ(f.formats.size(), 82u);
  ExpectTopicCounts(f, kSmallLogTopics);
  EXPECT_EQ(f.info.size(), 14u);
  EXPECT_EQ(f.FindInfo("ver_sw_release")->number, 17498624.0);
  EXPECT_EQ(f.FindInfo("sys_mcu")->text, "STM32H7[4|5]xxx, rev. V");
  // pyulog msg_info_multiple_dict: perf_counter_preflight [89], boot_console_output [11], perf_top_preflight [31].
  ASSERT_EQ(f.multi_info.size(), 3u);
  for (const auto& [key, n] : std::vector<std::pair<std::string, size_t>>{
           {"perf_counter_preflight", 89}, {"boot_console_output", 11}, {"perf_top_preflight", 31}}) {
    bool found = false;
    for (const ident::UlogMultiInfo& m : f.multi_info) {
      if (m.key != key) continue;
      found = true;
      ASSERT_EQ(m.values.size(), 1u) << key;
      EXPECT_EQ(m.values[0].size(), n) << key;
    }
    EXPECT_TRUE(found) << key;
  }
  EXPECT_EQ(f.parameters.size(), 980u);
  EXPECT_TRUE(f.parameter_changes.empty());
  ASSERT_EQ(f.messages.size(), 3u);
  EXPECT_EQ(f.messages[0].level, 6);  // INFO
  EXPECT_EQ(f.messages[0].text, "[commander] Takeoff detected");
  ASSERT_EQ(f.dropouts.size(), 1u);
  EXPECT_EQ(f.dropouts[0].duration_ms, 30);
  EXPECT_EQ(f.dropouts[0].timestamp_us, 1194367328u);
  EXPECT_EQ(f.sync_messages, 12);
  EXPECT_TRUE(f.warnings.empty()) << f.warnings.front();
}

TEST(IdentificationUlogTest, FieldValuesMatchPyulog) {
  HELI_REQUIRE_SHARED_DATA("px4/sample.ulg");
  const UlogTopic* imu = Sample().FindTopic("sensor_combined");
  ASSERT_NE(imu, nullptr);
  // Old type spellings; padding fields are not fields.
  EXPECT_EQ(imu->fields.size(), 17u);
  EXPECT_EQ(imu->fields[0].name, "timestamp");
  EXPECT_EQ(imu->fields[0].type, ident::UlogType::kUint64);
  const ident::UlogField* gyro_x = imu->Find("gyro_rad[0]");
  const ident::UlogField* accel_z = imu->Find("accelerometer_m_s2[2]");
  ASSERT_TRUE(gyro_x && accel_z);
  EXPECT_EQ(gyro_x->type, ident::UlogType::kFloat);
  // pyulog get_dataset('sensor_combined').data[field][0, 1000, -1] (float32 values, exact in double).
  EXPECT_EQ(imu->Value(0, *gyro_x), -0.001924943644553423);
  EXPECT_EQ(imu->Value(1000, *gyro_x), 1.5655105113983154);
  EXPECT_EQ(imu->Value(imu->samples - 1, *gyro_x), -0.0013746954500675201);
  EXPECT_EQ(imu->Value(1000, *accel_z), -9.98776912689209);
  double sum = 0.0;
  for (const double g : imu->Values(*gyro_x)) sum += g;
  EXPECT_NEAR(sum, -3.1584717029407443, 1e-9);  // numpy's sum in float64
  const UlogTopic* attitude = Sample().FindTopic("vehicle_attitude");
  ASSERT_NE(attitude, nullptr);
  EXPECT_EQ(attitude->Find("_padding0[0]"), nullptr);
  EXPECT_EQ(attitude->record_size, 36);  // 8 + 3 x 4 + 4 x 4; the 4 trailing padding bytes are not logged
  EXPECT_EQ(attitude->full_size, 40);
  EXPECT_EQ(attitude->Value(1000, *attitude->Find("q[0]")), 0.950203001499176);
  EXPECT_EQ(attitude->Value(0, *attitude->Find("q[3]")), -0.2910595238208771);
}

TEST(IdentificationUlogTest, MultiInstanceTopicsAreKeptApart) {
  HELI_REQUIRE_SHARED_DATA("px4/sample_log_small.ulg");
  // pyulog get_dataset('sensor_accel', i).data['x'][0] and ['device_id'][0].
  const std::vector<std::pair<double, double>> expected = {
      {0.6821298003196716, 2424842}, {0.35673606395721436, 3670050}, {0.6771600842475891, 2621474}};
  for (int i = 0; i < 3; ++i) {
    const UlogTopic* accel = SmallLog().FindTopic("sensor_accel", i);
    ASSERT_NE(accel, nullptr) << i;
    EXPECT_EQ(accel->multi_id, i);
    EXPECT_EQ(accel->samples, 6u);
    EXPECT_EQ(accel->Value(0, *accel->Find("x")), expected[i].first) << i;
    EXPECT_EQ(accel->Value(0, *accel->Find("device_id")), expected[i].second) << i;
  }
  EXPECT_EQ(SmallLog().FindTopic("sensor_accel", 3), nullptr);
}

TEST(IdentificationUlogTest, TopicFilterCountsButDoesNotStore) {
  HELI_REQUIRE_SHARED_DATA("px4/sample.ulg");
  ident::UlogReadOptions options;
  options.topics = {"vehicle_attitude"};
  const UlogFile f = ReadUlogFile(SharedData("px4/sample.ulg"), options);
  const UlogTopic* imu = f.FindTopic("sensor_combined");
  ASSERT_NE(imu, nullptr);
  EXPECT_FALSE(imu->loaded);
  EXPECT_EQ(imu->samples, 17070u);
  EXPECT_TRUE(imu->data.empty());
  EXPECT_EQ(f.FindTopic("vehicle_attitude")->data.size(), 6461u * 36u);
}

// ---------------------------------------------------------------------------------------
// Logs written here byte by byte.

class UlogWriter {
 public:
  explicit UlogWriter(int version = 1, std::uint64_t start_us = 1000) {
    bytes_ = std::string("\x55\x4c\x6f\x67\x01\x12\x35", 7);
    bytes_ += static_cast<char>(version);
    bytes_ += Le(start_us, 8);
  }
  static std::string Le(std::uint64_t v, int n) {
    std::string s;
    // Bytes past the 64 bits of `v` are 0 (a shift by 64 or more is undefined: UBSan).
    for (int i = 0; i < n; ++i) s += static_cast<char>(i < 8 ? (v >> (8 * i)) & 0xff : 0);
    return s;
  }
  static std::string F32(float f) {
    std::uint32_t b;
    std::memcpy(&b, &f, 4);
    return Le(b, 4);
  }
  UlogWriter& Message(char type, const std::string& payload) {
    bytes_ += Le(payload.size(), 2) + type + payload;
    return *this;
  }
  UlogWriter& FlagBits(std::uint8_t incompat0, std::uint64_t appended = 0, int incompat_byte = 0) {
    std::string incompat(8, '\0');
    incompat[incompat_byte] = static_cast<char>(incompat0);
    return Message('B', std::string(8, '\0') + incompat + Le(appended, 8) + Le(0, 16));
  }
  UlogWriter& Format(const std::string& text) { return Message('F', text); }
  UlogWriter& Info(const std::string& key, const std::string& value, char type = 'I') {
    return Message(type, static_cast<char>(key.size()) + key + value);
  }
  UlogWriter& MultiInfo(bool continued, const std::string& key, const std::string& value) {
    return Message('M', std::string(1, continued ? '\x01' : '\x00') + static_cast<char>(key.size()) + key + value);
  }
  UlogWriter& Subscribe(int multi_id, int msg_id, const std::string& name) {
    return Message('A', static_cast<char>(multi_id) + Le(msg_id, 2) + name);
  }
  UlogWriter& Data(int msg_id, const std::string& record) { return Message('D', Le(msg_id, 2) + record); }
  UlogWriter& Raw(const std::string& bytes) {
    bytes_ += bytes;
    return *this;
  }
  size_t size() const { return bytes_.size(); }
  const std::string& bytes() const { return bytes_; }
  std::string Write(const std::string& name) const { return WriteBytes(name, bytes_); }

 private:
  std::string bytes_;
};

// A record of format "att": timestamp, q[4] (w, x, y, z).
std::string AttitudeRecord(std::uint64_t t_us, const Eigen::Quaterniond& q) {
  return UlogWriter::Le(t_us, 8) + UlogWriter::F32(static_cast<float>(q.w())) +
         UlogWriter::F32(static_cast<float>(q.x())) + UlogWriter::F32(static_cast<float>(q.y())) +
         UlogWriter::F32(static_cast<float>(q.z()));
}

TEST(IdentificationUlogTest, NestedTypesArraysPaddingAndEveryMessageKind) {
  // A record of `outer`: in[0] = {a, b}, in[1] = {2, 0}, k, d = {0.25, d1}; packed, as ULog is.
  auto record = [](std::uint64_t t, float a, int8_t b, int16_t k, double d1, bool padded) {
    std::string r = UlogWriter::Le(t, 8) + UlogWriter::F32(a) + std::string(3, '\0') + static_cast<char>(b) +
                    UlogWriter::F32(2.0f) + std::string(4, '\0') + UlogWriter::Le(static_cast<std::uint16_t>(k), 2);
    for (const double x : {0.25, d1}) {
      std::uint64_t bits;
      std::memcpy(&bits, &x, 8);
      r += UlogWriter::Le(bits, 8);
    }
    return padded ? r + std::string(6, '\0') : r;
  };
  UlogWriter w;
  w.FlagBits(0)
      .Format("inner:float a;uint8_t[3] _padding0;int8_t b;")
      .Format("outer:uint64_t timestamp;inner[2] in;int16_t k;double[2] d;uint8_t[6] _padding0;")
      .Info("char[4] name", "heli")
      .Info("int32_t number", UlogWriter::Le(static_cast<std::uint32_t>(-7), 4))
      .MultiInfo(false, "char[3] perf", "abc")
      .MultiInfo(true, "char[3] perf", "def")
      .Info("float P_GAIN", UlogWriter::F32(0.5f), 'P')
      .Message('Q', std::string("\x03", 1) + static_cast<char>(13) + "int32_t P_INT" + UlogWriter::Le(4, 4))
      .Subscribe(1, 7, "outer")
      .Data(7, record(5000, 1.5f, -3, -300, 1e300, false))
      .Data(7, record(6000, -1.5f, 4, 12, -2.0, true))  // with the trailing padding: accepted
      .Message('L', std::string("4") + UlogWriter::Le(5500, 8) + "hello \xc0\x80\xed\xa0\x80\xe2\x82\xac")
      .Message('C', std::string("7") + UlogWriter::Le(9, 2) + UlogWriter::Le(5600, 8) + "tagged")
      .Message('O', UlogWriter::Le(25, 2))
      .Message('S', std::string("\x2f\x73\x13\x20\x25\x0c\xbb\x12", 8))
      .Info("float P_GAIN", UlogWriter::F32(0.75f), 'P');
  const std::string log = w.bytes();
  const UlogFile f = ReadUlogFile(WriteBytes("kinds.ulg", log));
  ASSERT_EQ(f.topics.size(), 1u);
  const UlogTopic& t = f.topics[0];
  EXPECT_EQ(t.multi_id, 1);
  std::vector<std::string> names;
  for (const ident::UlogField& field : t.fields) names.push_back(field.name);
  EXPECT_EQ(names,
            (std::vector<std::string>{"timestamp", "in[0].a", "in[0].b", "in[1].a", "in[1].b", "k", "d[0]", "d[1]"}));
  EXPECT_EQ(t.record_size, 8 + 2 * 8 + 2 + 16);
  EXPECT_EQ(t.full_size, t.record_size + 6);
  ASSERT_EQ(t.samples, 2u);
  EXPECT_EQ(t.timestamps_us, (std::vector<std::uint64_t>{5000, 6000}));
  EXPECT_EQ(t.Values(*t.Find("in[0].a")), (std::vector<double>{1.5, -1.5}));
  EXPECT_EQ(t.Values(*t.Find("in[1].a")), (std::vector<double>{2.0, 2.0}));
  EXPECT_EQ(t.Values(*t.Find("in[0].b")), (std::vector<double>{-3, 4}));
  EXPECT_EQ(t.Values(*t.Find("in[1].b")), (std::vector<double>{0, 0}));
  EXPECT_EQ(t.Values(*t.Find("k")), (std::vector<double>{-300, 12}));
  EXPECT_EQ(t.Values(*t.Find("d[1]")), (std::vector<double>{1e300, -2.0}));
  ASSERT_EQ(f.info.size(), 2u);
  EXPECT_EQ(f.FindInfo("name")->text, "heli");
  EXPECT_EQ(f.FindInfo("number")->number, -7.0);
  EXPECT_EQ(f.FindInfo("number")->text, "-7");
  ASSERT_EQ(f.multi_info.size(), 1u);
  ASSERT_EQ(f.multi_info[0].values.size(), 1u);
  ASSERT_EQ(f.multi_info[0].values[0].size(), 2u);
  EXPECT_EQ(f.multi_info[0].values[0][1].text, "def");
  ASSERT_EQ(f.parameters.size(), 1u);
  EXPECT_EQ(f.parameters[0].number, 0.5);
  ASSERT_EQ(f.parameter_changes.size(), 1u);
  EXPECT_EQ(f.parameter_changes[0].value.number, 0.75);
  EXPECT_EQ(f.parameter_changes[0].timestamp_us, 6000u);
  ASSERT_EQ(f.default_parameters.size(), 1u);
  EXPECT_EQ(f.default_parameters[0].default_types, 3);
  EXPECT_EQ(f.default_parameters[0].value.number, 4.0);
  ASSERT_EQ(f.messages.size(), 2u);
  EXPECT_EQ(f.messages[0].level, 4);
  EXPECT_EQ(f.messages[0].text, "hello ?????\xe2\x82\xac");  // overlong NUL and a surrogate: not UTF-8
  EXPECT_EQ(f.messages[1].tag, 9);
  EXPECT_EQ(f.messages[1].timestamp_us, 5600u);
  EXPECT_STREQ(ident::UlogLevelName(f.messages[1].level), "DEBUG");
  ASSERT_EQ(f.dropouts.size(), 1u);
  EXPECT_EQ(f.dropouts[0].duration_ms, 25);
  EXPECT_EQ(f.dropouts[0].timestamp_us, 6000u);
  EXPECT_EQ(f.sync_messages, 1);
  EXPECT_TRUE(f.warnings.empty());
}

TEST(IdentificationUlogTest, AppendedDataIsReadAndTheCutMessageDropped) {
  UlogWriter w;
  w.FlagBits(0x1, 0).Format("att:uint64_t timestamp;float[4] q;").Subscribe(0, 0, "att");
  const Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  w.Data(0, AttitudeRecord(1000, q)).Data(0, AttitudeRecord(2000, q));
  // The logger's view: the log was cut inside a third message, then data were appended.
  const std::string third = UlogWriter().Data(0, AttitudeRecord(3000, q)).bytes().substr(16);
  w.Raw(third.substr(0, 10));
  const size_t appended = w.size();
  w.Data(0, AttitudeRecord(4000, q));
  std::string bytes = w.bytes();
  const std::string offset = UlogWriter::Le(appended, 8);
  bytes.replace(16 + 3 + 16, 8, offset);
  const UlogFile f = ReadUlogFile(WriteBytes("appended.ulg", bytes));
  ASSERT_EQ(f.appended_offsets.size(), 1u);
  EXPECT_EQ(f.appended_offsets[0], appended);
  EXPECT_EQ(f.topics[0].timestamps_us, (std::vector<std::uint64_t>{1000, 2000, 4000}));
  EXPECT_TRUE(AnyContains(f.notes, "appended data at byte " + std::to_string(appended))) << f.notes.size();
  EXPECT_TRUE(f.warnings.empty());
  // An offset beyond the file: the appended data are missing, which is said.
  bytes.replace(16 + 3 + 16, 8, UlogWriter::Le(bytes.size() + 100, 8));
  const UlogFile g = ReadUlogFile(WriteBytes("appended_missing.ulg", bytes));
  EXPECT_TRUE(g.appended_offsets.empty());
  EXPECT_TRUE(AnyContains(g.warnings, "lies beyond the end of the file"));
  // An offset inside the definitions: an error.
  bytes.replace(16 + 3 + 16, 8, UlogWriter::Le(20, 8));
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadUlogFile(WriteBytes("appended_early.ulg", bytes)); }),
                       "byte 35: appended data offset 20: offsets must lie after this message"));
}

UlogWriter MinimalLog() {
  UlogWriter w;
  w.FlagBits(0).Format("att:uint64_t timestamp;float[4] q;").Subscribe(0, 3, "att");
  w.Data(3, AttitudeRecord(1000, Eigen::Quaterniond::Identity()));
  return w;
}

TEST(IdentificationUlogTest, BadFilesAreInputErrorsWithTheByteOffset) {
  const std::string not_ulog = WriteBytes("not.ulg", "t_s,roll[rad]\n0,1\n");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadUlogFile(not_ulog); }), "not a ULog file"));
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadUlogFile(WriteBytes("short.ulg", MinimalLog().bytes().substr(0, 9))); }),
                       "byte 0: the file has 9 bytes, fewer than the 16-byte ULog header"));
  // Unknown incompatibility bits: refused.
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadUlogFile(UlogWriter().FlagBits(0x2).Write("incompat.ulg")); }),
                       "incompatibility flag bits 0x02 in incompat_flags[0]"));
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadUlogFile(UlogWriter().FlagBits(0x1, 0, 3).Write("incompat3.ulg")); }),
                       "incompat_flags[3]"));
  // A data message longer than its format (a corrupt size field).
  {
    UlogWriter w = MinimalLog();
    const size_t at = w.size();
    w.Data(3, AttitudeRecord(2000, Eigen::Quaterniond::Identity()) + "xyz");
    EXPECT_TRUE(Contains(ErrorOf([&] { ReadUlogFile(w.Write("long.ulg")); }),
                         "byte " + std::to_string(at) +
                             ": data message of 'att' (msg_id 3) has 27 bytes; its "
                             "format has 24"));
  }
  {
    UlogWriter w = MinimalLog();
    const size_t at = w.size();
    w.Data(4, AttitudeRecord(2000, Eigen::Quaterniond::Identity()));
    EXPECT_TRUE(Contains(ErrorOf([&] { ReadUlogFile(w.Write("id.ulg")); }),
                         "byte " + std::to_string(at) + ": data message for msg_id 4, which no subscription"));
  }
  // Type 0 in the middle of the file: corruption.
  {
    UlogWriter w = MinimalLog();
    const size_t at = w.size();
    w.Raw(std::string("\x05\x00\x00", 3) + "abcde").Data(3, AttitudeRecord(2000, Eigen::Quaterniond::Identity()));
    EXPECT_TRUE(Contains(ErrorOf([&] { ReadUlogFile(w.Write("zero.ulg")); }),
                         "byte " + std::to_string(at) + ": message of type 0"));
  }
  // Bad format strings and nested types.
  const std::vector<std::pair<std::string, std::string>> formats = {
      {"no colon at all", "expected 'name:type field;"},
      {"att:uint64_t timestamp;float[0] q;", "field 'float[0] q'"},
      {"att:uint64_t timestamp;float[4 q;", "field 'float[4 q'"},
      {"att:uint64_t timestamp;float[x] q;", "field 'float[x] q'"},
      {"att:uint64_t timestamp;float;", "field 'float'"},
      {"att:uint64_t timestamp;float q r;", "field 'float q r'"},
      {"att:uint64_t timestamp;float[999999] q;", "N from 1 to 65535"},
  };
  for (const auto& [format, expected] : formats) {
    UlogWriter w;
    w.FlagBits(0);
    const size_t at = w.size();
    w.Format(format).Subscribe(0, 0, "att");
    const std::string error = ErrorOf([&] { ReadUlogFile(w.Write("format.ulg")); });
    EXPECT_TRUE(Contains(error, "byte " + std::to_string(at) + ": ") && Contains(error, expected))
        << format << ": " << error;
  }
  auto subscription_error = [](const std::vector<std::string>& formats) {
    UlogWriter w;
    w.FlagBits(0);
    for (const std::string& f : formats) w.Format(f);
    w.Subscribe(0, 0, "att");
    return ErrorOf([&] { ReadUlogFile(w.Write("nested.ulg")); });
  };
  EXPECT_TRUE(Contains(subscription_error({"att:uint64_t timestamp;vec3 v;"}),
                       "field 'v' has type 'vec3', which is neither a basic type nor a defined format"));
  EXPECT_TRUE(Contains(subscription_error({"att:uint64_t timestamp;att self;"}), "nested types deeper than 16"));
  EXPECT_TRUE(Contains(subscription_error({"big:double[8000] x;", "att:uint64_t timestamp;big[2] b;"}),
                       "larger than a data message can hold"));
  // An array of 65535 empty structs within 65535 ...: bounded work, not 65535^n steps.
  EXPECT_TRUE(Contains(subscription_error({"e:", "e2:e[65535] a;", "att:uint64_t timestamp;e2[65535] b;"}),
                       "too many elements"));
  EXPECT_TRUE(Contains(subscription_error({"other:uint64_t timestamp;"}), "no format definition"));
  EXPECT_TRUE(Contains(subscription_error({"att:uint8_t[4] _padding0;"}), "topic 'att' has no fields"));
}

// A name with a NUL or an escape byte is quoted whole, its control bytes escaped: the
// message is not cut at the NUL where it is printed (issue 26).
TEST(IdentificationUlogTest, ErrorsQuoteNamesWithControlBytesEscaped) {
  UlogWriter w;
  w.FlagBits(0);
  w.Format(std::string("att\0hidden\x1b[2J:uint64_t timestamp;float[0] q;", 45)).Subscribe(0, 0, "att");
  const std::string error = ErrorOf([&] { ReadUlogFile(w.Write("nul_name.ulg")); });
  EXPECT_TRUE(Contains(error, "att\\x00hidden\\x1b[2J")) << error;
  EXPECT_EQ(error.find('\0'), std::string::npos);
  EXPECT_EQ(error.find('\x1b'), std::string::npos);
  // heli log-info prints the whole message.
  std::string err;
  EXPECT_EQ(testing::RunHeli("log-info " + w.Write("nul_name_cli.ulg"), &err), 2);
  EXPECT_TRUE(Contains(err, "hidden\\x1b[2J")) << err;
}

TEST(IdentificationUlogTest, UnknownTypesZeroTailAndUnknownVersionAreWarnings) {
  UlogWriter w(2);
  w.FlagBits(0).Format("att:uint64_t timestamp;float[4] q;").Subscribe(0, 3, "att");
  const size_t unknown_at = w.size();
  w.Message('X', "future message").Message('X', "again");
  w.Data(3, AttitudeRecord(1000, Eigen::Quaterniond::Identity()));
  w.Raw(std::string(100, '\0'));
  const UlogFile f = ReadUlogFile(w.Write("warnings.ulg"));
  EXPECT_EQ(f.topics[0].samples, 1u);
  ASSERT_EQ(f.warnings.size(), 3u);
  EXPECT_TRUE(AnyContains(f.warnings, "version 2"));
  EXPECT_TRUE(AnyContains(f.warnings, "the last 100 bytes"));
  EXPECT_TRUE(AnyContains(
      f.warnings, "skipped 2 message(s) of unknown type 'X' (the first at byte " + std::to_string(unknown_at) + ")"));
}

// A real log cut at many offsets, through the header, the definitions and the data: an
// InputError only when the 16-byte header is incomplete; otherwise what came before the
// cut, with a warning when the cut falls inside a message.
TEST(IdentificationUlogTest, TruncatedLogsKeepWhatWasRead) {
  HELI_REQUIRE_SHARED_DATA("px4/sample_log_small.ulg");
  const std::string bytes = ReadBytes(SharedData("px4/sample_log_small.ulg"));
  std::vector<size_t> cuts;
  for (size_t c = 0; c < 200; ++c) cuts.push_back(c);                     // header, flag bits, first formats
  for (size_t c = 200; c < 60000; c += 331) cuts.push_back(c);            // formats, info, parameters
  for (size_t c = 60000; c < bytes.size(); c += 9973) cuts.push_back(c);  // data
  const std::string path = TempPath("cut.ulg");
  size_t previous_samples = 0, partial = 0;
  for (const size_t cut : cuts) {
    std::ofstream(path, std::ios::binary) << bytes.substr(0, cut);
    if (cut < 16) {
      EXPECT_TRUE(Contains(ErrorOf([&] { ReadUlogFile(path); }), "fewer than the 16-byte ULog header")) << cut;
      continue;
    }
    UlogFile f;
    const std::string error = ErrorOf([&] { f = ReadUlogFile(path); });
    ASSERT_EQ(error, "") << "cut at " << cut;
    size_t samples = 0;
    for (const UlogTopic& t : f.topics) samples += t.samples;
    EXPECT_GE(samples, previous_samples) << cut;
    previous_samples = samples;
    if (!f.warnings.empty()) {
      ++partial;
      EXPECT_TRUE(Contains(f.warnings.back(), "the file ends inside a message")) << cut << ": " << f.warnings.back();
    }
  }
  EXPECT_GT(partial, cuts.size() / 2);  // most cuts fall inside a message
  size_t all_samples = 0;
  for (const UlogTopic& t : SmallLog().topics) all_samples += t.samples;
  EXPECT_LE(previous_samples, all_samples);
}

// Bytes of a real log overwritten at many places: an InputError or a read, never a crash
// (run under AddressSanitizer too: docs/identification.md).
TEST(IdentificationUlogTest, CorruptedBytesAreInputErrorsOrReads) {
  HELI_REQUIRE_SHARED_DATA("px4/sample_log_small.ulg");
  const std::string bytes = ReadBytes(SharedData("px4/sample_log_small.ulg"));
  const std::string path = TempPath("corrupt.ulg");
  std::uint64_t state = 12345;
  auto next = [&state] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return state >> 33;
  };
  int errors = 0;
  for (int trial = 0; trial < 120; ++trial) {
    std::string copy = bytes;
    const size_t at = trial < 60 ? 16 + next() % 60000 : next() % bytes.size();  // definitions, then anywhere
    for (int k = 0; k < 4 && at + k < copy.size(); ++k) copy[at + k] = static_cast<char>(next() & 0xff);
    std::ofstream(path, std::ios::binary) << copy;
    try {
      ReadUlogFile(path);
    } catch (const InputError& e) {
      ++errors;
      EXPECT_EQ(std::string(e.what()).rfind(path + ": ", 0), 0u) << e.what();
    }
  }
  EXPECT_GT(errors, 10);
}

// ---------------------------------------------------------------------------------------
// Mapping files and FlightLog.

TEST(IdentificationUlogTest, QuaternionGivesZyxEulerAnglesAgainstAnIndependentFormula) {
  // A synthetic log: attitude at 50 Hz from known Z-Y-X angles, a time base at 200 Hz.
  UlogWriter w;
  w.FlagBits(0)
      .Format("att:uint64_t timestamp;float[4] q;")
      .Format("imu:uint64_t timestamp;float x;")
      .Subscribe(0, 0, "att")
      .Subscribe(0, 1, "imu");
  auto angles = [](double t) { return Eigen::Vector3d(0.6 * std::sin(2 * t), -0.4 * std::cos(3 * t), 3.0 * t - 2.5); };
  auto quaternion = [](const Eigen::Vector3d& e) {
    return Eigen::Quaterniond(Eigen::AngleAxisd(e(2), Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(e(1), Eigen::Vector3d::UnitY()) *
                              Eigen::AngleAxisd(e(0), Eigen::Vector3d::UnitX()));
  };
  std::vector<Eigen::Quaterniond> logged;
  for (int k = 0; k <= 100; ++k) {
    Eigen::Quaterniond q = quaternion(angles(0.02 * k));
    if (k % 3 == 1) q.coeffs() = -q.coeffs();  // the same rotation: interpolation takes the shorter arc
    logged.push_back(q);
    w.Data(0, AttitudeRecord(20000 * k, q));
  }
  for (int k = 0; k <= 401; ++k) w.Data(1, UlogWriter::Le(5000 * k, 8) + UlogWriter::F32(0.1f * k));
  const std::string log_path = w.Write("attitude.ulg");
  const std::string mapping = testing::WriteText("attitude.yaml", R"(name: synthetic
time: {topic: imu}
signals:
  roll: {topic: att, quaternion: q}
  pitch: {topic: att, quaternion: q}
  yaw: {topic: att, quaternion: q}
  delta_lat: {topic: imu, field: x, unit: "1"}
)");
  const ident::FlightLog log = ident::LoadFlightLog(log_path, ident::LoadLogMapping(mapping));
  // The attitude ends at 2.0 s, the time base at 2.005 s: the common range drops the last sample.
  ASSERT_EQ(log.time.size(), 401u);
  EXPECT_TRUE(AnyContains(log.notes, "1 of 402 samples dropped"));
  EXPECT_TRUE(AnyContains(log.notes, "roll (topic 'att' quaternion 'q', 50 Hz)"));
  const ident::LogSignal* roll = log.Find("roll");
  const ident::LogSignal* pitch = log.Find("pitch");
  const ident::LogSignal* yaw = log.Find("yaw");
  ASSERT_TRUE(roll && pitch && yaw && log.Find("delta_lat"));
  for (size_t i = 0; i < log.time.size(); ++i) {
    // Independent: spherical interpolation (Eigen's slerp) of the logged (float) quaternions,
    // the rotation matrix, and the Z-Y-X angles of R = Rz Ry Rx read off its entries.
    const double t = log.time[i];
    const size_t k = std::min<size_t>(static_cast<size_t>(t / 0.02), 99);
    const double s = (t - 0.02 * k) / 0.02;
    Eigen::Quaterniond a(logged[k].cast<float>().cast<double>()), b(logged[k + 1].cast<float>().cast<double>());
    const Eigen::Matrix3d r = a.normalized().slerp(s, b.normalized()).toRotationMatrix();
    // Normalised linear and spherical interpolation differ by less than 3e-5 rad over
    // these steps (at most 0.08 rad of rotation between samples).
    EXPECT_NEAR(roll->values[i], std::atan2(r(2, 1), r(2, 2)), 3e-5) << t;
    EXPECT_NEAR(pitch->values[i], -std::asin(r(2, 0)), 3e-5) << t;
    double expected_yaw = std::atan2(r(1, 0), r(0, 0));
    expected_yaw += 2 * M_PI * std::round((yaw->values[i] - expected_yaw) / (2 * M_PI));  // the log's yaw is unwrapped
    EXPECT_NEAR(yaw->values[i], expected_yaw, 3e-5) << t;
    if (i % 4 == 0) {
      // At the attitude's own stamps: the angles it was made from.
      EXPECT_NEAR(roll->values[i], angles(t)(0), 1e-6) << t;
      EXPECT_NEAR(pitch->values[i], angles(t)(1), 1e-6) << t;
      EXPECT_NEAR(std::remainder(yaw->values[i] - angles(t)(2), 2 * M_PI), 0.0, 1e-6) << t;
    }
    EXPECT_EQ(log.Find("delta_lat")->values[i], static_cast<float>(0.1f * static_cast<float>(i))) << t;
  }
  // Yaw ran through +-pi (3 rad/s for 2 s from -2.5 rad) and is unwrapped.
  EXPECT_GT(yaw->values.back(), M_PI);
}

TEST(IdentificationUlogTest, MappingErrorsNameTheFileLineAndKey) {
  auto mapping_error = [](const std::string& name, const std::string& text) {
    const std::string path = testing::WriteText(name, text);
    return ErrorOf([&] { ident::LoadLogMapping(path); });
  };
  const std::string head = "name: m\nformat: ulog\ntime: {topic: imu}\nsignals:\n";
  EXPECT_TRUE(
      Contains(mapping_error("q_rate.yaml", head + "  roll_rate: {topic: att, quaternion: q}\n"), "q_rate.yaml:5:"));
  EXPECT_TRUE(Contains(mapping_error("q_rate2.yaml", head + "  roll_rate: {topic: att, quaternion: q}\n"),
                       "only for roll, pitch and yaw"));
  EXPECT_TRUE(Contains(mapping_error("q_unit.yaml", head + "  roll: {topic: att, quaternion: q, unit: deg}\n"),
                       "does not apply to `quaternion`"));
  EXPECT_TRUE(Contains(mapping_error("both.yaml", head + "  roll: {topic: att, quaternion: q, field: x}\n"),
                       "both `field` and `quaternion`"));
  EXPECT_TRUE(Contains(mapping_error("nofield.yaml", head + "  roll_rate: {topic: imu}\n"), "needs `field`"));
  EXPECT_TRUE(Contains(mapping_error("mixed.yaml", head + "  roll_rate: {topic: imu, column: p}\n"),
                       "cannot be combined with `column`"));
  EXPECT_TRUE(
      Contains(mapping_error("inst.yaml", head + "  roll_rate: {topic: imu, field: x, instance: 300}\n"), "instance"));
  EXPECT_TRUE(Contains(
      mapping_error("csvfield.yaml", "name: m\ntime: {column: t, unit: s}\nsignals:\n  roll: {column: r, field: x}\n"),
      "applies to ULog `topic:` only"));
  EXPECT_TRUE(
      Contains(mapping_error("fmt.yaml", "name: m\nformat: bin\ntime: {column: t}\nsignals:\n  roll: {column: r}\n"),
               "expected csv, mat, ulog, got 'bin'"));

  HELI_REQUIRE_SHARED_DATA("px4/sample.ulg");
  auto log_error = [](const std::string& name, const std::string& text) {
    const std::string path = testing::WriteText(name, text);
    return ErrorOf([&] { ident::LoadFlightLog(SharedData("px4/sample.ulg"), ident::LoadLogMapping(path)); });
  };
  const std::string ulog = "name: m\ntime: {topic: sensor_combined}\nsignals:\n";
  EXPECT_TRUE(Contains(log_error("topic.yaml", ulog + "  roll_rate: {topic: sensor_gyro, field: x, unit: rad/s}\n"),
                       "no topic 'sensor_gyro' for signals.roll_rate (mapping "));
  EXPECT_TRUE(Contains(log_error("topic.yaml", ulog + "  roll_rate: {topic: sensor_gyro, field: x, unit: rad/s}\n"),
                       "sensor_combined, sensor_preflight"));
  EXPECT_TRUE(
      Contains(log_error("field.yaml", ulog + "  roll_rate: {topic: sensor_combined, field: gyro, unit: rad/s}\n"),
               "has no field 'gyro' for signals.roll_rate"));
  EXPECT_TRUE(
      Contains(log_error("field.yaml", ulog + "  roll_rate: {topic: sensor_combined, field: gyro, unit: rad/s}\n"),
               "gyro_rad[0], gyro_rad[1]"));
  EXPECT_TRUE(Contains(log_error("unit.yaml", ulog + "  roll_rate: {topic: sensor_combined, field: \"gyro_rad[0]\"}\n"),
                       "a ULog field carries no unit"));
  EXPECT_TRUE(Contains(log_error("column.yaml", ulog + "  roll_rate: {column: p, unit: rad/s}\n"),
                       "is read as a ULog log: give `topic:`"));
  // ekf2_innovations has time stamp 0 in every sample of this log.
  EXPECT_TRUE(
      Contains(log_error("stamps.yaml",
                         ulog + "  roll_rate: {topic: ekf2_innovations, field: \"vel_pos_innov[0]\", unit: rad/s}\n"),
               "sample 2: time stamp 0 s repeats the previous one"));
  EXPECT_EQ(log_error("opt.yaml", ulog + "  roll_rate: {topic: sensor_gyro, field: x, unit: rad/s, optional: true}\n" +
                                      "  pitch_rate: {topic: sensor_combined, field: \"gyro_rad[1]\", unit: rad/s}\n"),
            "");
  // A topic in a CSV log's mapping.
  const std::string csv = testing::WriteText("log.csv", "t[s],p[rad/s]\n0,1\n1,2\n");
  const std::string csv_mapping =
      testing::WriteText("csv.yaml", "name: m\ntime: {column: t}\nsignals:\n  roll_rate: {topic: imu, field: x}\n");
  EXPECT_TRUE(Contains(ErrorOf([&] { ident::LoadFlightLog(csv, ident::LoadLogMapping(csv_mapping)); }),
                       "`topic` is for ULog logs, but " + csv + " is read as csv"));
}

// sample.ulg through the shipped mapping, as check-log reads it.
TEST(IdentificationUlogTest, SampleLogThroughTheShippedMapping) {
  HELI_REQUIRE_SHARED_DATA("px4/sample.ulg");
  ident::LogRequest request;
  request.log_path = SharedData("px4/sample.ulg");
  request.mapping_path = Mapping("px4_sample.yaml");
  const ident::PreparedLog prepared = ident::PrepareLog(request);
  const ident::FlightLog& log = prepared.flight;
  // pyulog: the sensor_combined stamps within vehicle_attitude's range [112574307, 181488706] us:
  // 17069 of 17070, from 112614307 to 181488706.
  ASSERT_EQ(log.time.size(), 17069u);
  EXPECT_DOUBLE_EQ(log.time.front(), 112.614307);
  EXPECT_DOUBLE_EQ(log.time.back(), 181.488706);
  for (const char* name :
       {"roll", "pitch", "yaw", "roll_rate", "pitch_rate", "yaw_rate", "accel_x", "accel_y", "accel_z"}) {
    ASSERT_NE(log.Find(name), nullptr) << name;
    EXPECT_EQ(log.Find(name)->values.size(), 17069u) << name;
  }
  // Rates in rad/s are the gyro samples themselves (the time base's own topic).
  const UlogTopic* imu = Sample().FindTopic("sensor_combined");
  EXPECT_EQ(log.Find("roll_rate")->values[1000], imu->Value(1000, *imu->Find("gyro_rad[0]")));
  double max_rate = 0.0, max_roll = 0.0;
  for (const double p : log.Find("roll_rate")->values) max_rate = std::max(max_rate, std::abs(p));
  for (const double r : log.Find("roll")->values) max_roll = std::max(max_roll, std::abs(r));
  EXPECT_NEAR(max_rate, 2.7625182, 1e-6);  // pyulog: max |gyro_rad[0]|, over 150 deg/s
  EXPECT_GT(max_roll, 0.2);                // moved by hand: roll up to about 20 deg, in rad
  EXPECT_LT(max_roll, 0.6);
  EXPECT_NEAR(log.Find("accel_z")->values[0], -9.63039493560791, 1e-12);
  EXPECT_TRUE(AnyContains(log.notes, "4 dropout(s), 119 ms in total"));
  EXPECT_TRUE(AnyContains(log.notes, "1 of 17070 samples dropped"));
  // The dropouts are gaps of the time stamps: resampling at 250 Hz marks them.
  EXPECT_NEAR(1.0 / prepared.uniform.dt, 250.0, 1e-9);
  int invalid = 0;
  bool gap_at_dropout = false;
  for (int k = 0; k < prepared.uniform.size; ++k) {
    if (prepared.uniform.valid[k]) continue;
    ++invalid;
    gap_at_dropout = gap_at_dropout || std::abs(prepared.uniform.time(k) - 153.87) < 0.1;
  }
  EXPECT_GT(invalid, 0);
  EXPECT_TRUE(gap_at_dropout);
}

// check-log on the stretch where the vehicle is moved by hand (113-123 s): the gyro
// integrates to the attitude estimate with scale 1 and small biases, and the log is consistent.  The rates lead the
// attitude by about 5 ms, the estimator's latency between the IMU sample and the published
// attitude: pyulog's own numbers (outside this repository) give the same, the attitude's
// finite-difference Euler rates matching the Euler rates of the gyro taken 4-6 ms earlier
// best (RMS 0.033 rad/s against 0.076 at no shift).
TEST(IdentificationUlogTest, SampleLogGyroIntegratesToTheAttitude) {
  HELI_REQUIRE_SHARED_DATA("px4/sample.ulg");
  ident::LogRequest request;
  request.log_path = SharedData("px4/sample.ulg");
  request.mapping_path = Mapping("px4_sample.yaml");
  request.windows = {{113.0, 123.0}};
  const ident::PreparedLog log = ident::PrepareLog(request);
  const ident::CompatibilityResult check = ident::CheckCompatibility(log.uniform, log.runs);
  for (int c = 0; c < 3; ++c) {
    const ident::ChannelCheck& ch = check.channels[c];
    std::printf("  %-10s scale %.4f +- %.4f  bias %+.5f +- %.5f rad/s  time shift %+.1f +- %.1f ms\n", ch.name.c_str(),
                ch.scale, ch.scale_std, ch.bias, ch.bias_std, 1000 * ch.time_shift_s, 1000 * ch.time_shift_s_std);
    ASSERT_TRUE(ch.checked) << ch.name;
    EXPECT_NEAR(ch.scale, 1.0, 0.01) << ch.name;
    EXPECT_LT(std::abs(ch.bias), 0.005) << ch.name;
    EXPECT_GT(ch.time_shift_s, -0.008) << ch.name;
    EXPECT_LT(ch.time_shift_s, -0.003) << ch.name;
  }
  EXPECT_GT(check.fit.outputs[0].vaf_percent, 99.9);
  // A 5 ms attitude latency is within the check's tolerance (the larger of one sample and
  // 10 ms): the real vehicle's gyro and attitude are consistent.
  std::string warnings;
  for (const std::string& w : check.warnings) warnings += w + "\n";
  EXPECT_TRUE(check.consistent) << warnings;
}

TEST(IdentificationUlogTest, LogInfoCommandWritesItsJson) {
  HELI_REQUIRE_SHARED_DATA("px4/sample_log_small.ulg");
  const std::string json_path = TempPath("info.json");
  std::remove(json_path.c_str());
  std::string out, err;
  ASSERT_EQ(testing::RunHeli("log-info " + SharedData("px4/sample_log_small.ulg") + " --json " + json_path, &err, &out),
            0)
      << err;
  EXPECT_TRUE(Contains(out, "sensor_accel")) << out;
  EXPECT_TRUE(Contains(out, "[commander] Takeoff detected")) << out;
  const nlohmann::json j = nlohmann::json::parse(testing::ReadText(json_path));
  for (const char* key : {"file", "file_size_bytes", "version", "start_time_s", "last_time_s", "compat_flags",
                          "incompat_flags", "appended_offsets", "info", "multi_info", "parameters", "topics",
                          "messages", "dropouts", "sync_messages", "warnings", "notes"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["parameters"]["count"], 980);
  EXPECT_EQ(j["dropouts"]["count"], 1);
  EXPECT_EQ(j["dropouts"]["total_ms"], 30);
  EXPECT_EQ(j["messages"].size(), 3u);
  EXPECT_EQ(j["messages"][0]["level"], "INFO");
  EXPECT_EQ(j["info"]["ver_hw"], "CUBEPILOT_CUBEORANGE");
  int accel = 0;
  for (const auto& t : j["topics"]) {
    for (const char* key : {"name", "multi_id", "samples", "rate_hz", "first_time_s", "last_time_s", "fields"}) {
      EXPECT_TRUE(t.contains(key)) << key;
    }
    if (t["name"] == "sensor_accel") {
      EXPECT_EQ(t["multi_id"], accel++);
      EXPECT_EQ(t["samples"], 6);
      EXPECT_EQ(t["fields"][3]["name"], "x");
      EXPECT_EQ(t["fields"][3]["type"], "float");
      EXPECT_NEAR(t["rate_hz"].get<double>(), 1.0, 0.01);
    }
  }
  EXPECT_EQ(accel, 3);
  // Not a ULog file: exit 2, a clear message, no JSON.
  std::remove(json_path.c_str());
  const std::string csv = testing::WriteText("log.csv", "t[s],p[rad/s]\n0,1\n1,2\n");
  EXPECT_EQ(testing::RunHeli("log-info " + csv + " --json " + json_path, &err), 2);
  EXPECT_TRUE(Contains(err, "not a ULog file")) << err;
  EXPECT_FALSE(testing::FileExists(json_path));
}

}  // namespace
}  // namespace heli
