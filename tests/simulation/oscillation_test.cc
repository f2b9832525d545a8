// The oscillation figures (runtime/simulation/oscillation.h) against signals of known frequency,
// amplitude and damping: sinusoids, free decays, sums, second-order responses to white noise
// (an AR(2) process, whose autocorrelation is a damped cosine in closed form), noise,
// turbulence-like low-pass responses and a random walk; then in closed loop, the robust PID's
// cyclic swing in the realistic loop flagged and the backstepping following turbulence not.
#include "runtime/simulation/oscillation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "runtime/scenario/scenario.h"
#include "tests/support/source_paths.h"

namespace heli {
namespace {

constexpr double kDt = 0.01;  // the control period

std::vector<double> Sampled(double duration_s, const std::function<double(double)>& f) {
  std::vector<double> x;
  for (int k = 0; k * kDt <= duration_s + 1e-9; ++k) x.push_back(f(k * kDt));
  return x;
}

// The stationary response of a second-order mode of damping ratio zeta and damped frequency
// f_hz to white noise, sampled at kDt: the AR(2) process x_k = 2 r cos(theta) x_{k-1} - r^2 x_{k-2}
// + e_k with r = exp(-sigma dt), theta = omega_d dt, whose autocorrelation is
// r^k (cos(theta k) + c sin(theta k)) (Box and Jenkins): the mode's free decay.  Scaled to
// the amplitude sqrt(2) x RMS.
std::vector<double> NoiseDrivenMode(double f_hz, double zeta, double duration_s, double amplitude,
                                    std::mt19937_64* rng) {
  const double omega_d = 2 * M_PI * f_hz;
  const double sigma = zeta * omega_d / std::sqrt(1 - zeta * zeta);
  const double r = std::exp(-sigma * kDt), theta = omega_d * kDt;
  std::normal_distribution<double> normal;
  const int settle = static_cast<int>(10.0 / sigma / kDt) + 100;
  const int n = static_cast<int>(duration_s / kDt) + 1;
  std::vector<double> x;
  double x1 = 0.0, x2 = 0.0;
  for (int k = 0; k < settle + n; ++k) {
    const double x0 = 2 * r * std::cos(theta) * x1 - r * r * x2 + normal(*rng);
    x2 = x1;
    x1 = x0;
    if (k >= settle) x.push_back(x0);
  }
  double sum2 = 0.0;
  for (const double v : x) sum2 += v * v;
  const double scale = amplitude / std::sqrt(2.0 * sum2 / n);
  for (double& v : x) v *= scale;
  return x;
}

// White noise through a first-order lag of time constant tau (Dryden's longitudinal form;
// tau = 0: white), or (tau < 0) a random walk, scaled to the standard deviation `std`.
std::vector<double> Broadband(double tau_s, double duration_s, double std, std::mt19937_64* rng) {
  std::normal_distribution<double> normal;
  const int n = static_cast<int>(duration_s / kDt) + 1;
  const int settle = tau_s > 0 ? static_cast<int>(10 * tau_s / kDt) : 0;
  const double a = tau_s > 0 ? std::exp(-kDt / tau_s) : 0.0;
  std::vector<double> x;
  double y = 0.0;
  for (int k = 0; k < settle + n; ++k) {
    y = tau_s < 0 ? y + normal(*rng) : a * y + (1 - a) * normal(*rng);
    if (k >= settle) x.push_back(y);
  }
  double mean = 0.0, sum2 = 0.0;
  for (const double v : x) mean += v / n;
  for (const double v : x) sum2 += (v - mean) * (v - mean);
  const double scale = std / std::sqrt(sum2 / n);
  for (double& v : x) v *= scale;
  return x;
}

OscillationFigures OneWindow(const std::vector<double>& x) {
  OscillationAnalyzer analyzer;
  return analyzer.Analyze(x.data(), static_cast<int>(x.size()), kDt);
}

// The input's figures over sliding windows, as the simulator takes them.
OscillationFigures Detected(const std::vector<double>& x) {
  OscillationDetector detector(kDt);
  for (size_t k = 0; k < x.size(); ++k) detector.Add(k * kDt, x[k]);
  return detector.Finish();
}

TEST(OscillationTest, ASinusoidsFrequencyAndAmplitudeAreMeasuredAndItDoesNotDecay) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> noise(0.0, 0.02);
  for (const auto& case_ : std::vector<std::pair<double, double>>{{0.37, 0.5}, {3.3, 0.8}, {10.0, 0.2}}) {
    // Plain copies: clang 14 (the sanitizer build) does not capture structured bindings.
    const double f_hz = case_.first, amplitude = case_.second;
    const OscillationFigures f = OneWindow(Sampled(20.0, [&](double t) {
      return 0.1 + 0.01 * t + amplitude * std::sin(2 * M_PI * f_hz * t + 0.3) + noise(rng);  // on a trend
    }));
    EXPECT_NEAR(f.frequency_hz, f_hz, 0.01 * f_hz) << f_hz;
    EXPECT_NEAR(f.amplitude, amplitude, 0.03 * amplitude) << f_hz;
    EXPECT_LT(f.damping_ratio, 0.01) << f_hz;
    EXPECT_GT(f.variance_share, 0.95) << f_hz;
    EXPECT_TRUE(f.oscillatory) << f_hz;
  }
  // Bang-bang between the limits: half its range, at its frequency.
  const OscillationFigures square =
      OneWindow(Sampled(20.0, [](double t) { return std::sin(2 * M_PI * 4.7 * t) >= 0.0 ? 1.0 : -1.0; }));
  EXPECT_NEAR(square.frequency_hz, 4.7, 0.05);
  EXPECT_NEAR(square.amplitude, 1.0, 0.02);  // half the range with the trend out
  EXPECT_TRUE(square.oscillatory);
  // Below the amplitude threshold: measured, not flagged.
  const OscillationFigures small = OneWindow(Sampled(20.0, [](double t) { return 0.05 * std::sin(2 * M_PI * t); }));
  EXPECT_NEAR(small.amplitude, 0.05, 0.002);
  EXPECT_NEAR(small.frequency_hz, 1.0, 0.01);
  EXPECT_FALSE(small.oscillatory);
  EXPECT_EQ(small.excess, 0.0);
}

TEST(OscillationTest, TheDominantOfTwoOscillationsIsTheLarger) {
  const OscillationFigures f = OneWindow(Sampled(
      20.0, [](double t) { return 0.5 * std::sin(2 * M_PI * 0.6 * t) + 0.2 * std::sin(2 * M_PI * 2.3 * t + 1.0); }));
  EXPECT_NEAR(f.frequency_hz, 0.6, 0.02);
  EXPECT_NEAR(f.amplitude, 0.5, 0.05);
  EXPECT_LT(f.damping_ratio, 0.02);
  EXPECT_TRUE(f.oscillatory);
}

// The damping of a noise-driven mode is its autocorrelation's decay: over 400 s (one record)
// the estimate is within 30 % of the mode's up to the criterion's 0.1 (averaged over 5
// seeds), and above it for the better damped ones.
TEST(OscillationTest, TheDampingOfANoiseDrivenModeIsMeasured) {
  for (const double f_hz : {1.0, 3.0}) {
    for (const double zeta : {0.02, 0.05, 0.1, 0.2, 0.3}) {
      std::mt19937_64 rng(7);
      double mean_zeta = 0.0, mean_f = 0.0;
      for (int seed = 0; seed < 5; ++seed) {
        const OscillationFigures f = OneWindow(NoiseDrivenMode(f_hz, zeta, 400.0, 0.3, &rng));
        mean_zeta += f.damping_ratio / 5;
        mean_f += f.frequency_hz / 5;
      }
      if (zeta <= 0.1) {
        EXPECT_NEAR(mean_zeta, zeta, 0.3 * zeta) << f_hz << " Hz, zeta " << zeta;
        EXPECT_NEAR(mean_f, f_hz, 0.02 * f_hz) << f_hz << " Hz, zeta " << zeta;
      } else {
        EXPECT_GT(mean_zeta, 0.12) << f_hz << " Hz, zeta " << zeta;
      }
    }
  }
}

// A free decay is flagged while it rings, with its damping read from the window (a little
// low: the unbiased autocorrelation weights the decay's late lags as much as its early ones).
TEST(OscillationTest, AFreeDecayIsMeasuredWhileItRings) {
  for (const double zeta : {0.05, 0.1, 0.3}) {
    const double omega_d = 2 * M_PI, sigma = zeta * omega_d / std::sqrt(1 - zeta * zeta);
    const OscillationFigures f =
        OneWindow(Sampled(20.0, [&](double t) { return 0.8 * std::exp(-sigma * t) * std::cos(omega_d * t); }));
    if (zeta < 0.2) {
      EXPECT_NEAR(f.frequency_hz, 1.0, 0.01) << zeta;
      EXPECT_GT(f.damping_ratio, 0.7 * zeta) << zeta;
      EXPECT_LT(f.damping_ratio, 1.05 * zeta) << zeta;
      EXPECT_TRUE(f.oscillatory) << zeta;
    } else {
      EXPECT_FALSE(f.oscillatory) << zeta;  // gone within two periods
    }
  }
}

// In 45 s flights (six windows of 20 s): lightly damped modes oscillate (20 seeds each);
// a well-damped mode (zeta 0.5, 40 seeds) and broadband inputs (white noise, turbulence-like
// lags, a random walk; 100 seeds each) hardly ever do (measured: docs/simulator.md).
TEST(OscillationTest, LightlyDampedModesOscillateAndBroadbandInputsDoNot) {
  std::mt19937_64 rng(11);
  for (const double f_hz : {0.4, 1.0, 3.0}) {
    for (const double zeta : {0.02, 0.05}) {
      int oscillating = 0;
      for (int seed = 0; seed < 20; ++seed) {
        oscillating += Detected(NoiseDrivenMode(f_hz, zeta, 45.0, 0.3, &rng)).oscillating;
      }
      EXPECT_GE(oscillating, 19) << f_hz << " Hz, zeta " << zeta;
    }
    int damped = 0;
    for (int seed = 0; seed < 40; ++seed) damped += Detected(NoiseDrivenMode(f_hz, 0.5, 45.0, 0.8, &rng)).oscillating;
    EXPECT_LE(damped, 2) << f_hz << " Hz, zeta 0.5";
  }
  for (const double tau_s : {0.0, 0.1, 0.5, 2.0, -1.0}) {
    int oscillating = 0;
    for (int seed = 0; seed < 100; ++seed) oscillating += Detected(Broadband(tau_s, 45.0, 0.3, &rng)).oscillating;
    EXPECT_LE(oscillating, 1) << "tau " << tau_s << " s";
  }
}

TEST(OscillationTest, AShortBurstIsFoundAndShown) {
  const OscillationFigures f = Detected(
      Sampled(45.0, [](double t) { return t >= 20.0 && t < 26.0 ? 0.6 * std::sin(2 * M_PI * 3.0 * t) : 0.0; }));
  EXPECT_TRUE(f.oscillating);
  EXPECT_EQ(f.windows, 6);  // 0, 5, ..., 25 s: the last ends with the record
  EXPECT_GE(f.oscillatory_windows, 2);
  EXPECT_NEAR(f.frequency_hz, 3.0, 0.03);
  EXPECT_LE(f.window_start_s, 20.0);
  EXPECT_GE(f.window_start_s + 20.0, 26.0);
  // A record shorter than a window is one window; shorter than 4 s, none.
  const OscillationFigures brief = Detected(Sampled(8.0, [](double t) { return 0.5 * std::sin(2 * M_PI * t); }));
  EXPECT_EQ(brief.windows, 1);
  EXPECT_TRUE(brief.oscillating);
  const OscillationFigures none = Detected(Sampled(3.0, [](double t) { return 0.5 * std::sin(2 * M_PI * t); }));
  EXPECT_EQ(none.windows, 0);
  EXPECT_FALSE(none.oscillating);
  EXPECT_EQ(none.frequency_hz, 0.0);
  // A constant input (held at a limit) has nothing to show.
  const OscillationFigures held = Detected(Sampled(30.0, [](double) { return 1.0; }));
  EXPECT_EQ(held.frequency_hz, 0.0);
  EXPECT_EQ(held.damping_ratio, 1.0);
  EXPECT_FALSE(held.oscillating);
}

// The excess prices the oscillation continuously inside the criterion: zero at its edges.
TEST(OscillationTest, TheExcessGrowsWithAmplitudeAndFallsWithDamping) {
  auto excess = [](double amplitude) {
    return OneWindow(Sampled(20.0, [&](double t) { return amplitude * std::sin(2 * M_PI * 2.0 * t); })).excess;
  };
  EXPECT_EQ(excess(0.09), 0.0);
  EXPECT_NEAR(excess(0.2), 1.0, 0.02);  // (0.2 / 0.1 - 1) (1 - 0)
  EXPECT_NEAR(excess(0.5), 4.0, 0.08);
}

// The robust PID with the attitude gain of its first version (k_pitch, k_roll 1.028, the
// second pid_robust.yaml has 1.5 to clear this) swings its cyclic by about +-0.35 at 0.37 Hz
// for the whole of simulation_1_realistic (scripts/plot_flight.py shows it); the robust
// backstepping follows the EKF's noise and the turbulence without a resonance.
TEST(OscillationTest, TheRobustPidsCyclicSwingIsFlaggedAndFollowingTurbulenceIsNot) {
  const Scenario realistic = LoadScenario(testing::SourcePath("scenarios/simulation_1_realistic.yaml"));
  const Scenario swinging =
      LoadScenario(testing::SourcePath("scenarios/simulation_1_realistic.yaml"),
                   {"controller.gains.pid.k_pitch_per_rad=1.028", "controller.gains.pid.k_roll_per_rad=1.028"});
  const SimulationResult pid = SimulateScenario(swinging, *MakeScenarioController(swinging, "pid"));
  ASSERT_FALSE(pid.diverged);
  for (const int i : {plant::input::kDeltaLat, plant::input::kDeltaLon}) {
    const OscillationFigures& f = pid.metrics.oscillation[i];
    EXPECT_TRUE(f.oscillating) << plant::input::kInfo[i].name;
    EXPECT_NEAR(f.frequency_hz, 0.37, 0.05) << plant::input::kInfo[i].name;
    EXPECT_GT(f.amplitude, 0.3) << plant::input::kInfo[i].name;
    EXPECT_LT(f.damping_ratio, 0.05) << plant::input::kInfo[i].name;
  }
  const SimulationResult backstepping = SimulateScenario(realistic, *MakeScenarioController(realistic, "backstepping"));
  ASSERT_FALSE(backstepping.diverged);
  EXPECT_FALSE(backstepping.metrics.any_oscillation());
  const Scenario turbulent =
      LoadScenario(testing::SourcePath("scenarios/simulation_1.yaml"),
                   {"wind.turbulence={seed: 3, intensity_mps: 1.5, scale_length_m: 50, airspeed_mps: 5}"});
  const SimulationResult following = SimulateScenario(turbulent, *MakeScenarioController(turbulent, "backstepping"));
  ASSERT_FALSE(following.diverged);
  EXPECT_FALSE(following.metrics.any_oscillation());
}

}  // namespace
}  // namespace heli
