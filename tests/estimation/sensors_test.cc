// The simulated sensors against independent references: sample statistics against the
// stated densities and rates, the specific force against a rotation built from Eigen's
// angle-axis products, clocks and latency against the call schedule, and the YAML loader
// against known-bad files.
#include "runtime/estimation/sensors.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "runtime/common/errors.h"
#include "runtime/common/option_table.h"
#include "runtime/io/data_directory.h"
#include "runtime/scenario/sensor_files.h"
#include "runtime/simulation/reference_trajectory.h"
#include "tests/support/manoeuvre_truth.h"
#include "tests/support/test_files.h"

namespace heli {
namespace {

namespace s = plant::state;
constexpr double kGravity = 9.80665;

template <typename T>
std::vector<T> Only(const std::vector<Measurement>& all) {
  std::vector<T> out;
  for (const Measurement& m : all) {
    if (const T* p = std::get_if<T>(&m)) out.push_back(*p);
  }
  return out;
}

// Runs `suite` on the manoeuvre at `call_hz` for `duration_s`; returns every measurement
// and, per call, the truth.
std::vector<Measurement> Fly(SensorSuite* suite, double call_hz, double duration_s,
                             std::vector<testing::TruthSample>* truth = nullptr) {
  const testing::ManoeuvreTruth flight;
  std::vector<Measurement> out;
  const int steps = static_cast<int>(std::lround(duration_s * call_hz));
  for (int k = 0; k <= steps; ++k) {
    const double t = k / call_hz;
    const testing::TruthSample sample = flight.At(t);
    suite->Sample(t, sample.x, sample.x_dot, &out);
    if (truth != nullptr) truth->push_back(sample);
  }
  return out;
}

double Mean(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  return sum / v.size();
}
double StdDev(const std::vector<double>& v) {
  const double m = Mean(v);
  double sum = 0.0;
  for (double x : v) sum += (x - m) * (x - m);
  return std::sqrt(sum / (v.size() - 1));
}

Eigen::Matrix3d ReferenceRotation(const StateVector& x) {
  return (Eigen::AngleAxisd(x(s::kYaw), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(x(s::kPitch), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(x(s::kRoll), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

TEST(SensorsTest, IdealImuReadsBodyRatesAndSpecificForce) {
  SensorOptions o;
  o.imu.enabled = true;
  SensorSuite suite(o, kGravity);
  std::vector<testing::TruthSample> truth;
  const std::vector<ImuMeasurement> imu = Only<ImuMeasurement>(Fly(&suite, 100.0, 20.0, &truth));
  ASSERT_EQ(imu.size(), truth.size());
  for (size_t k = 0; k < imu.size(); ++k) {
    const StateVector& x = truth[k].x;
    const Eigen::Vector3d a = truth[k].x_dot.segment<3>(s::kVNorth);
    const Eigen::Vector3d f = ReferenceRotation(x).transpose() * (a - Eigen::Vector3d(0, 0, kGravity));
    EXPECT_LT((imu[k].accel_mps2 - f).norm(), 1e-12) << "t = " << imu[k].time_s;
    EXPECT_LT((imu[k].gyro_rad_s - x.segment<3>(s::kRollRate)).norm(), 1e-15);
  }
  // Level and at rest: (0, 0, -g).
  const StateVector rest = StateVector::Zero();
  EXPECT_LT((SpecificForce(rest, rest, kGravity) - Eigen::Vector3d(0, 0, -kGravity)).norm(), 1e-15);
}

TEST(SensorsTest, WhiteNoiseMatchesDensityAndRate) {
  SensorOptions o;
  o.imu.enabled = true;
  o.imu.rate_hz = 200.0;
  o.imu.gyro_noise_density_rad_s_sqrt_hz = 1e-3;
  o.imu.accel_noise_density_mps2_sqrt_hz = 2e-2;
  o.imu.gyro_bias_rad_s = {0.01, -0.02, 0.03};
  o.gnss.enabled = true;
  o.gnss.rate_hz = 20.0;
  o.gnss.position_std_horizontal_m = 1.5;
  o.gnss.position_std_vertical_m = 3.0;
  o.gnss.velocity_std_horizontal_mps = 0.1;
  o.gnss.velocity_std_vertical_mps = 0.2;
  o.baro.enabled = true;
  o.baro.rate_hz = 200.0;
  o.baro.noise_std_m = 0.3;
  o.baro.bias_m = 1.0;
  o.heading.enabled = true;
  o.heading.rate_hz = 200.0;
  o.heading.noise_std_rad = 0.02;
  SensorSuite suite(o, kGravity);
  std::vector<testing::TruthSample> truth;
  const std::vector<Measurement> all = Fly(&suite, 200.0, 100.0, &truth);  // 20001 calls

  std::vector<double> gyro_x, accel_z, baro, heading;
  for (const ImuMeasurement& m : Only<ImuMeasurement>(all)) {
    const testing::TruthSample& tr = truth[std::lround(m.time_s * 200.0)];
    gyro_x.push_back(m.gyro_rad_s(0) - tr.x(s::kRollRate));
    accel_z.push_back(m.accel_mps2(2) - SpecificForce(tr.x, tr.x_dot, kGravity)(2));
  }
  for (const BaroMeasurement& m : Only<BaroMeasurement>(all)) {
    baro.push_back(m.altitude_m + truth[std::lround(m.time_s * 200.0)].x(s::kDown));
  }
  for (const HeadingMeasurement& m : Only<HeadingMeasurement>(all)) {
    heading.push_back(WrapAngle(m.heading_rad - truth[std::lround(m.time_s * 200.0)].x(s::kYaw)));
  }
  std::vector<double> north, down, v_east, v_down;
  for (const GnssMeasurement& m : Only<GnssMeasurement>(all)) {
    const StateVector& x = truth[std::lround(m.time_s * 200.0)].x;
    north.push_back(m.position_ned_m(0) - x(s::kNorth));
    down.push_back(m.position_ned_m(2) - x(s::kDown));
    v_east.push_back(m.velocity_ned_mps(1) - x(s::kVEast));
    v_down.push_back(m.velocity_ned_mps(2) - x(s::kVDown));
  }
  ASSERT_EQ(gyro_x.size(), 20001u);
  ASSERT_EQ(north.size(), 2001u);
  // Standard errors of a sample standard deviation: 1 / sqrt(2 n) = 0.5 % (n = 20001),
  // 1.6 % (n = 2001); bounds at about four of them.
  const double root_rate = std::sqrt(200.0);
  EXPECT_NEAR(StdDev(gyro_x) / (1e-3 * root_rate), 1.0, 0.02);
  EXPECT_NEAR(StdDev(accel_z) / (2e-2 * root_rate), 1.0, 0.02);
  EXPECT_NEAR(StdDev(baro) / 0.3, 1.0, 0.02);
  EXPECT_NEAR(StdDev(heading) / 0.02, 1.0, 0.02);
  EXPECT_NEAR(StdDev(north) / 1.5, 1.0, 0.065);
  EXPECT_NEAR(StdDev(down) / 3.0, 1.0, 0.065);
  EXPECT_NEAR(StdDev(v_east) / 0.1, 1.0, 0.065);
  EXPECT_NEAR(StdDev(v_down) / 0.2, 1.0, 0.065);
  // Means: the constant biases, within four standard errors.
  EXPECT_NEAR(Mean(gyro_x), 0.01, 4.0 * 1e-3 * root_rate / std::sqrt(20001.0));
  EXPECT_NEAR(Mean(accel_z), 0.0, 4.0 * 2e-2 * root_rate / std::sqrt(20001.0));
  EXPECT_NEAR(Mean(baro), 1.0, 4.0 * 0.3 / std::sqrt(20001.0));
}

TEST(SensorsTest, BiasRandomWalkGrowsAsSquareRootOfTime) {
  // 1000 suites, white noise off: the bias error at t is a sum of t * rate independent
  // increments, variance K^2 t.  Standard error of a variance from 1000 samples: 4.5 %.
  constexpr int kSuites = 1000;
  const double K_gyro = 1e-3, K_accel = 1e-2;
  const std::vector<double> times = {1.0, 4.0, 16.0};
  std::vector<std::vector<double>> gyro(times.size()), accel(times.size());
  const StateVector rest = StateVector::Zero();
  for (int k = 0; k < kSuites; ++k) {
    SensorOptions o;
    o.seed = 1000 + k;
    o.imu.enabled = true;
    o.imu.gyro_bias_random_walk_rad_s2_sqrt_hz = K_gyro;
    o.imu.accel_bias_random_walk_mps3_sqrt_hz = K_accel;
    SensorSuite suite(o, kGravity);
    std::vector<Measurement> out;
    size_t next = 0;
    for (int step = 0; step <= 1600; ++step) {
      out.clear();
      suite.Sample(step / 100.0, rest, rest, &out);
      if (next < times.size() && step == std::lround(times[next] * 100.0)) {
        const ImuMeasurement& m = std::get<ImuMeasurement>(out[0]);
        gyro[next].push_back(m.gyro_rad_s(1));
        accel[next].push_back(m.accel_mps2(0));
        ++next;
      }
    }
  }
  for (size_t i = 0; i < times.size(); ++i) {
    const double g = StdDev(gyro[i]), a = StdDev(accel[i]);
    EXPECT_NEAR(g * g / (K_gyro * K_gyro * times[i]), 1.0, 0.15) << "t = " << times[i];
    EXPECT_NEAR(a * a / (K_accel * K_accel * times[i]), 1.0, 0.15) << "t = " << times[i];
  }
  // sqrt(t): the standard deviation doubles from 1 s to 4 s and from 4 s to 16 s.
  EXPECT_NEAR(StdDev(gyro[2]) / StdDev(gyro[1]), 2.0, 0.2);
  EXPECT_NEAR(StdDev(accel[1]) / StdDev(accel[0]), 2.0, 0.2);
}

TEST(SensorsTest, RatesAndLatencyAreHonoured) {
  SensorOptions o;
  o.imu.enabled = true;
  o.gnss.enabled = true;
  o.gnss.rate_hz = 5.0;
  o.gnss.latency_s = 0.115;  // between two calls
  o.baro.enabled = true;
  o.baro.rate_hz = 30.0;  // not a divisor of the call rate
  o.heading.enabled = true;
  o.heading.rate_hz = 10.0;
  SensorSuite suite(o, kGravity);
  const testing::ManoeuvreTruth flight;
  std::vector<Measurement> all;
  std::vector<double> delivery;  // call time of each measurement
  for (int k = 0; k <= 1000; ++k) {
    const double t = k / 100.0;
    const testing::TruthSample sample = flight.At(t);
    const size_t before = all.size();
    suite.Sample(t, sample.x, sample.x_dot, &all);
    delivery.resize(all.size(), t);
    // Order within a call: the IMU sample first, GNSS fixes last.
    for (size_t i = before; i < all.size(); ++i) {
      if (i > before) {
        EXPECT_FALSE(std::holds_alternative<ImuMeasurement>(all[i]));
      }
      if (std::holds_alternative<GnssMeasurement>(all[i]) && i + 1 < all.size()) {
        EXPECT_TRUE(std::holds_alternative<GnssMeasurement>(all[i + 1]));
      }
    }
  }
  EXPECT_EQ(Only<ImuMeasurement>(all).size(), 1001u);
  EXPECT_EQ(Only<HeadingMeasurement>(all).size(), 101u);
  const std::vector<BaroMeasurement> baro = Only<BaroMeasurement>(all);
  EXPECT_NEAR(static_cast<double>(baro.size()), 301.0, 1.0);
  for (size_t i = 1; i < baro.size(); ++i) {
    const double interval = baro[i].time_s - baro[i - 1].time_s;
    EXPECT_TRUE(std::abs(interval - 0.03) < 1e-9 || std::abs(interval - 0.04) < 1e-9) << interval;
  }
  // GNSS: taken every 0.2 s, delivered at the first call at or after t + 0.115 s
  // (t + 0.12 s), carrying the truth at t.
  int gnss = 0;
  for (size_t i = 0; i < all.size(); ++i) {
    const GnssMeasurement* m = std::get_if<GnssMeasurement>(&all[i]);
    if (m == nullptr) continue;
    EXPECT_NEAR(m->time_s, 0.2 * gnss, 1e-12);
    EXPECT_NEAR(m->delivery_time_s, m->time_s + 0.12, 1e-9);
    EXPECT_DOUBLE_EQ(delivery[i], m->delivery_time_s);
    const StateVector truth = flight.At(m->time_s).x;
    EXPECT_EQ(m->position_ned_m, truth.segment<3>(s::kNorth));
    EXPECT_EQ(m->velocity_ned_mps, truth.segment<3>(s::kVNorth));
    ++gnss;
  }
  EXPECT_EQ(gnss, 50);  // valid at 0, 0.2, ..., 9.8; the one at 10.0 s is not yet delivered
}

TEST(SensorsTest, RateFasterThanTheCallsIsAnInputError) {
  SensorOptions o;
  o.imu.enabled = true;
  o.imu.rate_hz = 200.0;
  SensorSuite suite(o, kGravity);
  std::vector<Measurement> out;
  const StateVector rest = StateVector::Zero();
  suite.Sample(0.0, rest, rest, &out);
  try {
    suite.Sample(0.01, rest, rest, &out);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sensors.imu.rate_hz"), std::string::npos) << e.what();
  }
  EXPECT_THROW(suite.Sample(0.01, rest, rest, &out), InputError);  // time must increase
}

// Every number of a measurement list, for bitwise comparison.
std::vector<double> Flatten(const std::vector<Measurement>& all) {
  std::vector<double> v;
  auto put = [&](const Eigen::Vector3d& x) { v.insert(v.end(), x.data(), x.data() + 3); };
  for (const Measurement& m : all) {
    v.push_back(TimeOfValidity(m));
    if (const auto* imu = std::get_if<ImuMeasurement>(&m)) {
      put(imu->gyro_rad_s);
      put(imu->accel_mps2);
    } else if (const auto* gnss = std::get_if<GnssMeasurement>(&m)) {
      v.push_back(gnss->delivery_time_s);
      put(gnss->position_ned_m);
      put(gnss->velocity_ned_mps);
    } else if (const auto* baro = std::get_if<BaroMeasurement>(&m)) {
      v.push_back(baro->altitude_m);
    } else if (const auto* heading = std::get_if<HeadingMeasurement>(&m)) {
      v.push_back(heading->heading_rad);
    }
  }
  return v;
}

template <typename T>
std::vector<Measurement> Of(const std::vector<Measurement>& all) {
  std::vector<Measurement> out;
  for (const T& m : Only<T>(all)) out.push_back(m);
  return out;
}

SensorOptions Noisy(std::uint32_t seed) {
  SensorOptions o = LoadSensorOptionsFile(TypicalSensorSetPath());
  o.seed = seed;
  return o;
}

TEST(SensorsTest, SeedsReproduceBitForBit) {
  SensorSuite a(Noisy(7), kGravity), b(Noisy(7), kGravity), c(Noisy(8), kGravity);
  const std::vector<double> va = Flatten(Fly(&a, 100.0, 5.0));
  const std::vector<double> vb = Flatten(Fly(&b, 100.0, 5.0));
  const std::vector<double> vc = Flatten(Fly(&c, 100.0, 5.0));
  ASSERT_EQ(va.size(), vb.size());
  EXPECT_EQ(std::memcmp(va.data(), vb.data(), va.size() * sizeof(double)), 0);
  ASSERT_EQ(va.size(), vc.size());
  EXPECT_NE(va, vc);
}

TEST(SensorsTest, StreamsAreIndependentPerSensor) {
  // The IMU's samples do not change when the other sensors are enabled, and the baro's do
  // not change when the GNSS noise is retuned.
  SensorOptions imu_only = Noisy(3);
  imu_only.gnss.enabled = imu_only.baro.enabled = imu_only.heading.enabled = false;
  SensorOptions retuned = Noisy(3);
  retuned.gnss.position_std_horizontal_m *= 3.0;
  retuned.heading.enabled = false;
  SensorSuite all(Noisy(3), kGravity), imu(imu_only, kGravity), other(retuned, kGravity);
  const std::vector<Measurement> m_all = Fly(&all, 100.0, 5.0);
  const std::vector<Measurement> m_imu = Fly(&imu, 100.0, 5.0);
  const std::vector<Measurement> m_other = Fly(&other, 100.0, 5.0);
  EXPECT_EQ(Flatten(Of<ImuMeasurement>(m_all)), Flatten(Of<ImuMeasurement>(m_imu)));
  EXPECT_EQ(Flatten(Of<BaroMeasurement>(m_all)), Flatten(Of<BaroMeasurement>(m_other)));
  EXPECT_FALSE(Of<BaroMeasurement>(m_all).empty());
  // ... while the GNSS noise itself did change.
  EXPECT_NE(Flatten(Of<GnssMeasurement>(m_all)), Flatten(Of<GnssMeasurement>(m_other)));
}

TEST(SensorsTest, LogColumnsNameTheMeasuredSignals) {
  SensorSuite suite(Noisy(1), kGravity);
  std::vector<std::string> names, units;
  for (const LogChannel& c : suite.LogColumns()) {
    names.push_back(c.name);
    units.push_back(c.unit);
  }
  const std::vector<std::string> expected = {
      "gyro_x",     "gyro_y",        "gyro_z",    "accel_x",          "accel_y",          "accel_z",
      "gnss_north", "gnss_east",     "gnss_down", "gnss_v_north",     "gnss_v_east",      "gnss_v_down",
      "gnss_time",  "baro_altitude", "heading",   "specific_force_x", "specific_force_y", "specific_force_z"};
  EXPECT_EQ(names, expected);
  EXPECT_EQ(units[0], "rad/s");
  EXPECT_EQ(units[3], "m/s^2");
  EXPECT_EQ(units[6], "m");
  EXPECT_EQ(units[9], "m/s");
  EXPECT_EQ(units[12], "s");
  EXPECT_EQ(units[14], "rad");
  // Before the first GNSS delivery its columns are NaN; the true specific force is there.
  std::vector<double> values(names.size());
  std::vector<Measurement> out;
  const testing::TruthSample first = testing::ManoeuvreTruth().At(0.0);
  suite.Sample(0.0, first.x, first.x_dot, &out);
  suite.LogValues(values.data());
  EXPECT_TRUE(std::isnan(values[6]));
  EXPECT_TRUE(std::isnan(values[12]));
  EXPECT_TRUE(std::isfinite(values[0]));
  EXPECT_EQ(values[15], SpecificForce(first.x, first.x_dot, kGravity)(0));
}

// GNSS fixes at 5 Hz of a receiver at rest at the origin, `fixes` of them: the position errors.
std::vector<Eigen::Vector3d> GnssErrors(const GnssOptions& gnss, std::uint32_t seed, int fixes,
                                        std::vector<Eigen::Vector3d>* correlated = nullptr) {
  SensorOptions o;
  o.seed = seed;
  o.gnss = gnss;
  o.gnss.enabled = true;
  o.gnss.rate_hz = 5.0;
  SensorSuite suite(o, kGravity);
  const StateVector rest = StateVector::Zero();
  std::vector<Eigen::Vector3d> errors;
  std::vector<Measurement> out;
  for (int k = 0; k < fixes; ++k) {
    out.clear();
    suite.Sample(0.2 * k, rest, rest, &out);
    errors.push_back(std::get<GnssMeasurement>(out.at(0)).position_ned_m);
    if (correlated != nullptr) correlated->push_back(suite.gnss_correlated_error_m());
  }
  return errors;
}

// The correlated GNSS error is a first-order Gauss-Markov process from 0 at the first fix:
// over 1000 seeded receivers its variance at t is sigma^2 (1 - exp(-2 t / tau)) (standard error
// of a variance from 1000 samples: 4.5 %), and over one receiver's 20 000 s (1000 tau) its
// autocorrelation at lag L is exp(-L / tau) and its variance sigma^2.
TEST(SensorsTest, GnssCorrelatedErrorIsAGaussMarkovProcess) {
  GnssOptions gnss;
  gnss.correlated_position_std_horizontal_m = 2.0;
  gnss.correlation_time_horizontal_s = 20.0;
  gnss.correlated_position_std_vertical_m = 3.0;
  gnss.correlation_time_vertical_s = 50.0;
  const std::vector<int> at = {10, 50, 200};  // fixes: 2, 10 and 40 s
  std::vector<std::vector<double>> north(at.size()), down(at.size());
  for (int k = 0; k < 1000; ++k) {
    const std::vector<Eigen::Vector3d> e = GnssErrors(gnss, 5000 + k, at.back() + 1);
    EXPECT_EQ(e[0], Eigen::Vector3d::Zero());  // the first fix sets the origin
    for (size_t i = 0; i < at.size(); ++i) {
      north[i].push_back(e[at[i]](0));
      down[i].push_back(e[at[i]](2));
    }
  }
  for (size_t i = 0; i < at.size(); ++i) {
    const double t = 0.2 * at[i];
    const double n = StdDev(north[i]), d = StdDev(down[i]);
    EXPECT_NEAR(n * n / (4.0 * (1.0 - std::exp(-2.0 * t / 20.0))), 1.0, 0.15) << "t = " << t;
    EXPECT_NEAR(d * d / (9.0 * (1.0 - std::exp(-2.0 * t / 50.0))), 1.0, 0.15) << "t = " << t;
  }

  const std::vector<Eigen::Vector3d> e = GnssErrors(gnss, 7, 100001);
  std::vector<double> east;
  for (size_t k = 500; k < e.size(); ++k) east.push_back(e[k](1));  // stationary after 5 tau
  const double mean = Mean(east), variance = StdDev(east) * StdDev(east);
  EXPECT_NEAR(variance / 4.0, 1.0, 0.1);
  for (const int lag : {25, 100, 200}) {  // 5, 20 and 40 s
    double sum = 0.0;
    for (size_t k = 0; k + lag < east.size(); ++k) sum += (east[k] - mean) * (east[k + lag] - mean);
    const double rho = sum / (east.size() - lag) / variance;
    const double tau = -0.2 * lag / std::log(rho);
    EXPECT_NEAR(tau / 20.0, 1.0, 0.1) << "lag " << 0.2 * lag << " s: rho " << rho;
  }
}

// White and correlated parts add, each from its own stream: a fix less its correlated part is
// the fix of the white model alone (to rounding).
TEST(SensorsTest, GnssWhiteAndCorrelatedPartsAreIndependent) {
  GnssOptions white;
  white.position_std_horizontal_m = 0.3;
  white.position_std_vertical_m = 0.6;
  GnssOptions both = white;
  both.correlated_position_std_horizontal_m = 2.1;
  both.correlation_time_horizontal_s = 1800.0;
  both.correlated_position_std_vertical_m = 4.0;
  both.correlation_time_vertical_s = 1800.0;
  std::vector<Eigen::Vector3d> correlated;
  const std::vector<Eigen::Vector3d> alone = GnssErrors(white, 3, 500);
  const std::vector<Eigen::Vector3d> sum = GnssErrors(both, 3, 500, &correlated);
  for (size_t k = 0; k < alone.size(); ++k) {
    EXPECT_LT((sum[k] - correlated[k] - alone[k]).norm(), 1e-12) << k;
  }
  EXPECT_GT(correlated.back().head<2>().norm(), 0.0);
}

// ---------------------------------------------------------------------------------------
// Options and the YAML loader
// ---------------------------------------------------------------------------------------

TEST(SensorsTest, TypicalSetLoads) {
  const SensorOptions o = LoadSensorOptionsFile(TypicalSensorSetPath());
  EXPECT_TRUE(o.imu.enabled && o.gnss.enabled && o.baro.enabled && o.heading.enabled);
  EXPECT_DOUBLE_EQ(o.imu.rate_hz, 100.0);
  EXPECT_DOUBLE_EQ(o.imu.gyro_noise_density_rad_s_sqrt_hz, 2.44e-4);
  EXPECT_DOUBLE_EQ(o.imu.accel_bias_mps2(2), 0.08);
  EXPECT_DOUBLE_EQ(o.gnss.latency_s, 0.11);
  EXPECT_DOUBLE_EQ(o.baro.bias_m, 2.0);
}

// The three suites differ in their receiver alone, and each receiver's white and correlated
// parts add up to its data sheet's accuracy: u-blox NEO-M8 2.5 m CEP, ZED-F9P RTK
// 0.01 m + 1 ppm CEP at 1 km (sigma per axis = CEP / 1.1774).
TEST(SensorsTest, TheSensorPresetsDifferInTheirReceiverAlone) {
  const SensorOptions white = LoadSensorOptionsFile(TypicalSensorSetPath());
  const SensorOptions standalone =
      LoadSensorOptionsFile(DataPath("params/sensors/typical_small_helicopter_standalone.yaml"));
  const SensorOptions rtk = LoadSensorOptionsFile(DataPath("params/sensors/typical_small_helicopter_rtk.yaml"));
  // Every option of the two suites as a file writes it, sections walked.
  std::function<void(const OptionTable&, const void*, const void*, const std::string&)> expect_equal =
      [&](const OptionTable& table, const void* a, const void* b, const std::string& key) {
        for (const OptionField& f : table.fields()) {
          if (f.kind() == OptionField::Kind::kSection) {
            expect_equal(f.section(), f.Section(a), f.Section(b), key + "." + f.key());
          } else if (f.kind() != OptionField::Kind::kCustom) {
            EXPECT_EQ(FormatOptionValue(f, a), FormatOptionValue(f, b)) << key << "." << f.key();
          }
        }
      };
  for (const SensorOptions* o : {&standalone, &rtk}) {
    SensorOptions same_receiver = *o;
    same_receiver.gnss = white.gnss;
    expect_equal(SensorOptionTable(), &same_receiver, &white, "sensors");
  }
  EXPECT_FALSE(white.gnss.correlated());
  const GnssOptions& m8 = standalone.gnss;
  EXPECT_NEAR(std::hypot(m8.position_std_horizontal_m, m8.correlated_position_std_horizontal_m), 2.5 / 1.1774, 0.01);
  EXPECT_EQ(m8.rate_hz, white.gnss.rate_hz);
  EXPECT_EQ(m8.velocity_std_horizontal_mps, white.gnss.velocity_std_horizontal_mps);
  const GnssOptions& f9p = rtk.gnss;
  EXPECT_NEAR(std::hypot(f9p.position_std_horizontal_m, f9p.correlated_position_std_horizontal_m), 0.011 / 1.1774,
              0.0005);
  EXPECT_GT(m8.correlation_time_horizontal_s, 0.0);
  EXPECT_GT(f9p.correlation_time_horizontal_s, 0.0);
}

// The RTK variants of the realistic scenarios are the realistic scenarios with the RTK
// receiver: their YAML differs in the name, the comments, the description and the preset.
TEST(SensorsTest, TheRtkScenariosDifferFromTheRealisticOnesInTheirReceiverAlone) {
  auto settings = [](const std::string& file) {
    std::istringstream in(testing::ReadText(DataPath("scenarios/" + file)));
    std::string line, kept;
    bool description = false;
    while (std::getline(in, line)) {
      const size_t first = line.find_first_not_of(' ');
      if (first == std::string::npos || line[first] == '#') continue;
      if (line.rfind("description:", 0) == 0) description = true;
      if (description && (line.rfind("description:", 0) == 0 || line[0] == ' ')) continue;
      description = false;
      if (line.rfind("name:", 0) == 0 || line.find("preset: typical_small_helicopter") != std::string::npos) continue;
      kept += line.substr(0, line.find(" #")) + "\n";
    }
    return kept;
  };
  for (const char* n : {"1", "2"}) {
    const std::string base = std::string("simulation_") + n + "_realistic";
    EXPECT_EQ(settings(base + ".yaml"), settings(base + "_rtk.yaml")) << base;
    EXPECT_NE(
        testing::ReadText(DataPath("scenarios/" + base + "_rtk.yaml")).find("preset: typical_small_helicopter_rtk"),
        std::string::npos);
    EXPECT_NE(
        testing::ReadText(DataPath("scenarios/" + base + ".yaml")).find("preset: typical_small_helicopter_standalone"),
        std::string::npos);
  }
}

// The InputError message of loading `text` as a `sensors:` node.
std::string LoadError(const std::string& text) {
  const std::string path = testing::WriteText("sensors.yaml", text);
  try {
    LoadSensorOptionsFile(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SensorsTest, BadInputNamesFileLineAndKey) {
  const std::string head = "name: x\nsensors:\n";
  std::string e = LoadError(head + "  imu:\n    enabled: true\n    gyro:\n      noise_densty: 1\n");
  EXPECT_NE(e.find("sensors.yaml:6:7: sensors.imu.gyro.noise_densty: unknown key"), std::string::npos) << e;
  e = LoadError(head + "  imu:\n    enabled: true\n    gyro:\n      noise_density_rad_s_sqrt_hz: loud\n");
  EXPECT_NE(e.find(":6:36: sensors.imu.gyro.noise_density_rad_s_sqrt_hz: expected a number, got 'loud'"),
            std::string::npos)
      << e;
  e = LoadError(head + "  baro:\n    enabled: true\n    noise_std_m: -0.1\n");
  EXPECT_NE(e.find(":5:18: sensors.baro.noise_std_m: must be >= 0"), std::string::npos) << e;
  e = LoadError(head + "  gnss:\n    enabled: true\n    rate_hz: 0\n");
  EXPECT_NE(e.find(":5:14: sensors.gnss.rate_hz: must be > 0"), std::string::npos) << e;
  e = LoadError(head + "  heading:\n    rate_hz: 10\n");
  EXPECT_NE(e.find("sensors.heading.enabled: missing"), std::string::npos) << e;
  e = LoadError(head + "  imu:\n    enabled: yes please\n");
  EXPECT_NE(e.find("sensors.imu.enabled: expected true or false"), std::string::npos) << e;
  e = LoadError(head + "  imu:\n    enabled: true\n    accel:\n      bias_mps2: [1, 2]\n");
  EXPECT_NE(e.find("sensors.imu.accel.bias_mps2: expected a list of 3 numbers"), std::string::npos) << e;
  e = LoadError(head + "  imu:\n    enabled: true\n    accel:\n      scale_factor_error: [0, -1, 0]\n");
  EXPECT_NE(e.find("sensors.imu.accel.scale_factor_error[1]: must be > -1"), std::string::npos) << e;
  e = LoadError(head + "  gnss:\n    enabled: true\n    correlated_position_std_horizontal_m: 2\n");
  EXPECT_NE(e.find("sensors.gnss.correlation_time_horizontal_s: must be > 0 with correlated_position_std_horizontal_m"),
            std::string::npos)
      << e;
  e = LoadError(head + "  gnss:\n    enabled: true\n    correlation_time_vertical_s: 0\n");
  EXPECT_NE(e.find(":5:34: sensors.gnss.correlation_time_vertical_s: must be > 0"), std::string::npos) << e;
  e = LoadError(head + "  lidar: {}\n");
  EXPECT_NE(e.find("sensors.lidar: unknown key"), std::string::npos) << e;
}

TEST(SensorsTest, InvalidOptionsInCodeNameTheField) {
  SensorOptions o;
  o.gnss.latency_s = -0.1;
  try {
    SensorSuite suite(o, kGravity);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sensors.gnss.latency_s: must be >= 0"), std::string::npos) << e.what();
  }
  o = SensorOptions();
  o.imu.rate_hz = 0.0;
  EXPECT_THROW(ValidateSensorOptions(o), InputError);
  o = SensorOptions();
  o.imu.gyro_noise_density_rad_s_sqrt_hz = -1.0;
  EXPECT_THROW(ValidateSensorOptions(o), InputError);
}

}  // namespace
}  // namespace heli
