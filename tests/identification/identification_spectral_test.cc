// Frequency responses with coherence (identification/frequency_domain/spectral_estimation.h) against known
// linear systems simulated exactly: zero-order-hold discretisation with the matrix
// exponential, so the reference is the exact response of the sampled system,
// C (e^{jw dt} I - Phi)^-1 Gamma e^{-jw tau}, which at low frequency is the continuous
// one with the hold's half-sample delay (checked too).  Then the command line end to end.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "identification/frequency_domain/spectral_estimation.h"
#include "runtime/common/errors.h"
#include "tests/support/cli_runner.h"
#include "tests/support/identification_support.h"
#include "tests/support/test_files.h"

namespace heli {
namespace {

using Complex = std::complex<double>;
using Signal = std::vector<double>;

constexpr double kDt = 0.01;

// A continuous single-input single-output LTI system with an output delay of whole samples.
struct Lti {
  Eigen::MatrixXd a, b, c;
  int delay_samples = 0;

  Complex Continuous(double w) const {
    const int n = static_cast<int>(a.rows());
    const Eigen::MatrixXcd s = Complex(0.0, w) * Eigen::MatrixXcd::Identity(n, n) - a.cast<Complex>();
    const Complex h = (c.cast<Complex>() * s.inverse() * b.cast<Complex>())(0, 0);
    return h * std::exp(Complex(0.0, -w * delay_samples * kDt));
  }
  // The exact response of the zero-order-hold discretisation.
  Complex Discrete(double w) const {
    Eigen::MatrixXd phi, gamma;
    Discretise(&phi, &gamma);
    const int n = static_cast<int>(a.rows());
    const Complex z = std::exp(Complex(0.0, w * kDt));
    const Eigen::MatrixXcd m = z * Eigen::MatrixXcd::Identity(n, n) - phi.cast<Complex>();
    const Complex h = (c.cast<Complex>() * m.inverse() * gamma.cast<Complex>())(0, 0);
    return h * std::pow(z, -delay_samples);
  }
  void Discretise(Eigen::MatrixXd* phi, Eigen::MatrixXd* gamma) const {
    const int n = static_cast<int>(a.rows());
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n + 1, n + 1);
    m.topLeftCorner(n, n) = a * kDt;
    m.topRightCorner(n, 1) = b * kDt;
    const Eigen::MatrixXd e = m.exp();
    *phi = e.topLeftCorner(n, n);
    *gamma = e.topRightCorner(n, 1);
  }
  Signal Simulate(const Signal& u) const {
    Eigen::MatrixXd phi, gamma;
    Discretise(&phi, &gamma);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(a.rows());
    Signal y(u.size(), 0.0);
    for (std::size_t k = 0; k < u.size(); ++k) {
      const double out = (c * x)(0, 0);
      if (k + delay_samples < u.size()) y[k + delay_samples] = out;
      x = phi * x + gamma * u[k];
    }
    return y;
  }
};

// K wn^2 / (s^2 + 2 zeta wn s + wn^2)
Lti SecondOrder(double gain, double wn, double zeta) {
  Lti s;
  s.a = Eigen::MatrixXd(2, 2);
  s.a << 0.0, 1.0, -wn * wn, -2.0 * zeta * wn;
  s.b = Eigen::MatrixXd(2, 1);
  s.b << 0.0, gain * wn * wn;
  s.c = Eigen::MatrixXd(1, 2);
  s.c << 1.0, 0.0;
  return s;
}

// K e^{-tau s} / (T s + 1)
Lti LagWithDelay(double gain, double time_constant, int delay_samples) {
  Lti s;
  s.a = Eigen::MatrixXd::Constant(1, 1, -1.0 / time_constant);
  s.b = Eigen::MatrixXd::Constant(1, 1, gain / time_constant);
  s.c = Eigen::MatrixXd::Constant(1, 1, 1.0);
  s.delay_samples = delay_samples;
  return s;
}

Signal WhiteNoise(std::size_t n, double std, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, std);
  Signal v(n);
  for (double& x : v) x = normal(rng);
  return v;
}

Signal Add(const Signal& a, const Signal& b) {
  Signal s = a;
  for (std::size_t k = 0; k < s.size(); ++k) s[k] += b[k];
  return s;
}

// Holds the signals the data point to.
struct Record {
  std::vector<Signal> inputs, outputs;
  ident::SpectralData Data() const {
    ident::SpectralData d;
    d.dt = kDt;
    d.runs = {{0, static_cast<int>(inputs[0].size())}};
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      d.input_names.push_back("u" + std::to_string(i + 1));
      d.input_units.push_back("1");
      d.inputs.push_back(&inputs[i]);
    }
    for (std::size_t o = 0; o < outputs.size(); ++o) {
      d.output_names.push_back("y" + std::to_string(o + 1));
      d.output_units.push_back("1");
      d.outputs.push_back(&outputs[o]);
    }
    return d;
  }
};

constexpr std::size_t kSamples = 20000;  // 200 s at 100 Hz

// Largest errors of the estimate against `truth` at points with coherence above `min_coherence`,
// in units of the reported random error: |ln(|H|/|H_true|)| / eps and |phase error| [rad] / eps.
struct ErrorStats {
  int points = 0;
  double max_magnitude_sigmas = 0.0, max_phase_sigmas = 0.0;
};
template <typename Truth>
ErrorStats Errors(const ident::FrequencyResponse& r, Truth truth, double min_coherence, double w_max = 1e9) {
  ErrorStats s;
  for (std::size_t k = 0; k < r.frequency_rad_s.size(); ++k) {
    const double w = r.frequency_rad_s[k];
    if (r.coherence[k] < min_coherence || w > w_max) continue;
    const Complex ratio = r.response[k] / truth(w);
    ++s.points;
    if (std::getenv("SPECTRAL_TEST_DEBUG")) {
      std::printf("  w %8.3f coherence %.3f eps %.4f |ln ratio| %.4f phase %.4f\n", w, r.coherence[k],
                  r.random_error[k], std::abs(std::log(std::abs(ratio))), std::arg(ratio));
    }
    s.max_magnitude_sigmas = std::max(s.max_magnitude_sigmas, std::abs(std::log(std::abs(ratio))) / r.random_error[k]);
    s.max_phase_sigmas = std::max(s.max_phase_sigmas, std::abs(std::arg(ratio)) / r.random_error[k]);
  }
  return s;
}

double CoherenceNear(const ident::FrequencyResponse& r, double w) {
  std::size_t best = 0;
  for (std::size_t k = 0; k < r.frequency_rad_s.size(); ++k) {
    if (std::abs(std::log(r.frequency_rad_s[k] / w)) < std::abs(std::log(r.frequency_rad_s[best] / w))) best = k;
  }
  return r.coherence[best];
}

TEST(IdentificationSpectralTest, ReferenceIsTheContinuousResponseWithTheHoldsHalfSample) {
  const Lti plant = SecondOrder(2.0, 5.0, 0.3);
  for (const double w : {0.5, 2.0, 5.0, 10.0}) {
    const Complex ratio = plant.Discrete(w) / (plant.Continuous(w) * std::exp(Complex(0.0, -w * kDt / 2.0)));
    EXPECT_NEAR(std::abs(ratio), 1.0, 2e-3) << w;
    EXPECT_NEAR(std::arg(ratio), 0.0, 2e-3) << w;
  }
}

TEST(IdentificationSpectralTest, NoiseFreeSystemsHaveCoherenceOneAndTheExactResponse) {
  for (const Lti& plant : {SecondOrder(2.0, 5.0, 0.3), LagWithDelay(1.5, 0.2, 5)}) {
    Record rec;
    rec.inputs = {WhiteNoise(kSamples, 1.0, 1)};
    rec.outputs = {plant.Simulate(rec.inputs[0])};
    const ident::SpectralResult result = ident::EstimateFrequencyResponses(rec.Data(), {});
    ASSERT_EQ(result.set.pairs.size(), 1u);
    const ident::FrequencyResponse& r = result.set.pairs[0];
    EXPECT_EQ(r.frequency_rad_s.size(), 100u);
    double min_coherence = 1.0, max_error = 0.0;
    for (std::size_t k = 0; k < r.frequency_rad_s.size(); ++k) {
      const double w = r.frequency_rad_s[k];
      if (w > 100.0) continue;
      min_coherence = std::min(min_coherence, r.coherence[k]);
      max_error = std::max(max_error, std::abs(r.response[k] / plant.Discrete(w) - 1.0));
    }
    std::printf("noise-free: min coherence %.6f, max relative error %.2e (w <= 100 rad/s)\n", min_coherence, max_error);
    EXPECT_GT(min_coherence, 0.98);
    EXPECT_LT(max_error, 0.03);
  }
}

TEST(IdentificationSpectralTest, NoisyResponseMatchesWithinItsRandomErrorAndCoherenceFollowsTheNoise) {
  const Lti second = SecondOrder(2.0, 5.0, 0.3);
  const Lti lag = LagWithDelay(1.5, 0.2, 5);
  const double noise_std = 0.3;
  Record rec;
  rec.inputs = {WhiteNoise(kSamples, 1.0, 11)};
  rec.outputs = {Add(second.Simulate(rec.inputs[0]), WhiteNoise(kSamples, noise_std, 12)),
                 Add(lag.Simulate(rec.inputs[0]), WhiteNoise(kSamples, noise_std, 13))};
  const ident::SpectralResult result = ident::EstimateFrequencyResponses(rec.Data(), {});
  ASSERT_EQ(result.set.pairs.size(), 2u);
  const Lti* plants[] = {&second, &lag};
  for (int o = 0; o < 2; ++o) {
    const ident::FrequencyResponse& r = result.set.pairs[o];
    const Lti& plant = *plants[o];
    const ErrorStats e = Errors(
        r, [&](double w) { return plant.Discrete(w); }, 0.8);
    std::printf("%s: %d points with coherence > 0.8, max |ln ratio| %.2f eps, max |phase error| %.2f eps\n",
                r.output.c_str(), e.points, e.max_magnitude_sigmas, e.max_phase_sigmas);
    EXPECT_GT(e.points, 40);
    EXPECT_LT(e.max_magnitude_sigmas, 5.0);
    EXPECT_LT(e.max_phase_sigmas, 5.0);
    // White input and white noise: the expected coherence is |G|^2 / (|G|^2 + sigma_v^2 / sigma_u^2).
    for (const double w : {1.0, 5.0, 10.0, 20.0, 40.0}) {
      const double g2 = std::norm(plant.Discrete(w));
      const double expected = g2 / (g2 + noise_std * noise_std);
      EXPECT_NEAR(CoherenceNear(r, w), expected, 0.08) << r.output << " at " << w << " rad/s";
    }
    EXPECT_LT(CoherenceNear(r, 150.0), 0.2) << r.output;  // where the noise dominates
  }
}

// u2 = F u1 + e (correlated inputs, as in closed-loop flight); y = G1 u1 + G2 u2 + noise.
TEST(IdentificationSpectralTest, MisoSeparatesCorrelatedInputsWhereSisoIsBiased) {
  const Lti g1 = SecondOrder(2.0, 4.0, 0.4), g2 = LagWithDelay(1.5, 0.1, 0), f = LagWithDelay(0.8, 0.5, 0);
  Record rec;
  const Signal u1 = WhiteNoise(kSamples, 1.0, 21);
  const Signal u2 = Add(f.Simulate(u1), WhiteNoise(kSamples, 0.5, 22));
  rec.inputs = {u1, u2};
  rec.outputs = {Add(Add(g1.Simulate(u1), g2.Simulate(u2)), WhiteNoise(kSamples, 0.1, 23))};
  ident::SpectralOptions miso_options;
  miso_options.conditioning = ident::Conditioning::kMiso;
  const ident::SpectralResult miso = ident::EstimateFrequencyResponses(rec.Data(), miso_options);
  const ident::SpectralResult siso = ident::EstimateFrequencyResponses(rec.Data(), {});
  ASSERT_EQ(miso.set.pairs.size(), 2u);
  const ident::FrequencyResponse& m1 = miso.set.pairs[0];
  const ident::FrequencyResponse& m2 = miso.set.pairs[1];
  const ident::FrequencyResponse& s1 = siso.set.pairs[0];
  const ErrorStats e1 = Errors(
      m1, [&](double w) { return g1.Discrete(w); }, 0.8);
  const ErrorStats e2 = Errors(
      m2, [&](double w) { return g2.Discrete(w); }, 0.8);
  std::printf("MISO u1: %d points, %.2f / %.2f eps; u2: %d points, %.2f / %.2f eps\n", e1.points,
              e1.max_magnitude_sigmas, e1.max_phase_sigmas, e2.points, e2.max_magnitude_sigmas, e2.max_phase_sigmas);
  EXPECT_GT(e1.points, 40);
  EXPECT_GT(e2.points, 40);
  EXPECT_LT(std::max(e1.max_magnitude_sigmas, e1.max_phase_sigmas), 5.0);
  EXPECT_LT(std::max(e2.max_magnitude_sigmas, e2.max_phase_sigmas), 5.0);
  // SISO for u1 sees G1 + G2 F (u2's correlated part attributed to u1, u2's independent
  // part acting as noise): it matches that biased response within its random error, and
  // is far from G1.
  const auto biased = [&](double w) { return g1.Discrete(w) + g2.Discrete(w) * f.Discrete(w); };
  const ErrorStats eb = Errors(s1, biased, 0.5, 3.0);
  EXPECT_GT(eb.points, 20);
  EXPECT_LT(std::max(eb.max_magnitude_sigmas, eb.max_phase_sigmas), 5.0);
  for (std::size_t k = 0; k < s1.frequency_rad_s.size(); ++k) {
    const double w = s1.frequency_rad_s[k];
    if (w < 0.3 || w > 3.0) continue;
    EXPECT_GT(std::abs(s1.response[k] / g1.Discrete(w) - 1.0), 0.15) << w;  // far from G1
  }
  // Partial coherences are high for both inputs; the ordinary coherence of y with u1 alone
  // is lower, since u2's independent part is unexplained by it.
  for (const double w : {0.5, 1.0, 2.0, 5.0}) {
    EXPECT_GT(CoherenceNear(m1, w), 0.85) << w;
    EXPECT_GT(CoherenceNear(m2, w), 0.85) << w;
    EXPECT_LT(CoherenceNear(s1, w), CoherenceNear(m1, w)) << w;
  }
  for (const auto& c : miso.multiple_coherence[0]) EXPECT_LE(c, 1.0);
}

TEST(IdentificationSpectralTest, UnrelatedSignalsHaveLowCoherenceAndLargeRandomError) {
  Record rec;
  rec.inputs = {WhiteNoise(kSamples, 1.0, 31)};
  rec.outputs = {WhiteNoise(kSamples, 1.0, 32)};
  const ident::FrequencyResponse r = ident::EstimateFrequencyResponses(rec.Data(), {}).set.pairs[0];
  double mean = 0.0;
  int coherent = 0;
  for (std::size_t k = 0; k < r.coherence.size(); ++k) {
    mean += r.coherence[k] / r.coherence.size();
    coherent += r.coherence[k] >= 0.6;
  }
  std::vector<double> errors = r.random_error;
  std::sort(errors.begin(), errors.end());
  const double median_error = errors[errors.size() / 2];
  std::printf("unrelated: mean coherence %.3f, %d of %zu points >= 0.6, median random error %.2f, min %.2f\n", mean,
              coherent, r.coherence.size(), median_error, errors.front());
  EXPECT_LT(mean, 0.15);
  EXPECT_LE(coherent, 3);
  EXPECT_GT(median_error, 0.4);  // coherent estimates above have eps ~ 0.05
  EXPECT_GT(errors.front(), 0.2);
}

// A lightly damped mode: a short window smears its peak (bias), a long one averages few
// segments (random error); the composite takes each where it is better.
TEST(IdentificationSpectralTest, CompositeBeatsAShortWindowAtTheResonanceAndALongOneInRandomError) {
  const Lti plant = SecondOrder(1.0, 3.0, 0.05);
  Record rec;
  rec.inputs = {WhiteNoise(kSamples, 1.0, 41)};
  rec.outputs = {Add(plant.Simulate(rec.inputs[0]), WhiteNoise(kSamples, 0.2, 42))};
  const auto run = [&](std::vector<double> windows) {
    ident::SpectralOptions o;
    o.window_s = windows;
    o.frequency_min_rad_s = 1.3;  // the 5 s window is used from 2 pi / 5 s
    o.frequency_max_rad_s = 40.0;
    return ident::EstimateFrequencyResponses(rec.Data(), o).set.pairs[0];
  };
  const ident::FrequencyResponse shortest = run({5.0}), longest = run({80.0}), composite = run({80, 40, 20, 10, 5});
  const auto peak_error = [&](const ident::FrequencyResponse& r) {
    double worst = 0.0;
    for (std::size_t k = 0; k < r.frequency_rad_s.size(); ++k) {
      const double w = r.frequency_rad_s[k];
      if (w > 2.7 && w < 3.3) worst = std::max(worst, std::abs(r.response[k] / plant.Discrete(w) - 1.0));
    }
    return worst;
  };
  const auto high_band = [&](const ident::FrequencyResponse& r, double* reported, double* actual) {
    int n = 0;
    *reported = *actual = 0.0;
    for (std::size_t k = 0; k < r.frequency_rad_s.size(); ++k) {
      const double w = r.frequency_rad_s[k];
      if (w < 8.0 || w > 20.0) continue;
      *reported += r.random_error[k];
      *actual += std::norm(std::log(r.response[k] / plant.Discrete(w)));
      ++n;
    }
    *reported /= n;
    *actual = std::sqrt(*actual / n);
  };
  double reported_long, actual_long, reported_composite, actual_composite;
  high_band(longest, &reported_long, &actual_long);
  high_band(composite, &reported_composite, &actual_composite);
  std::printf(
      "peak error: short %.3f, composite %.3f; 8-20 rad/s random error long %.3f (actual %.3f), "
      "composite %.3f (actual %.3f)\n",
      peak_error(shortest), peak_error(composite), reported_long, actual_long, reported_composite, actual_composite);
  EXPECT_LT(peak_error(composite), 0.5 * peak_error(shortest));
  EXPECT_LT(reported_composite, 0.6 * reported_long);
  EXPECT_LT(actual_composite, 0.8 * actual_long);
}

TEST(IdentificationSpectralTest, ResultsAreTheSameBitForBit) {
  Record rec;
  const Signal u1 = WhiteNoise(kSamples, 1.0, 51);
  rec.inputs = {u1, Add(LagWithDelay(0.5, 0.3, 0).Simulate(u1), WhiteNoise(kSamples, 1.0, 52))};
  rec.outputs = {Add(SecondOrder(2.0, 4.0, 0.4).Simulate(u1), WhiteNoise(kSamples, 0.2, 53))};
  ident::SpectralOptions options;
  options.conditioning = ident::Conditioning::kMiso;
  const ident::SpectralResult a = ident::EstimateFrequencyResponses(rec.Data(), options);
  const ident::SpectralResult b = ident::EstimateFrequencyResponses(rec.Data(), options);
  EXPECT_EQ(ident::FrequencyResponseSetJson(a.set).dump(), ident::FrequencyResponseSetJson(b.set).dump());
  for (std::size_t p = 0; p < a.set.pairs.size(); ++p) {
    const auto& x = a.set.pairs[p].response;
    const auto& y = b.set.pairs[p].response;
    ASSERT_EQ(x.size(), y.size());
    EXPECT_EQ(std::memcmp(x.data(), y.data(), x.size() * sizeof(Complex)), 0);
  }
}

TEST(IdentificationSpectralTest, LinearlyDependentInputsAreReportedNotNaN) {
  Record rec;
  const Signal u1 = WhiteNoise(kSamples, 1.0, 61);
  ident::SpectralOptions options;
  options.conditioning = ident::Conditioning::kMiso;
  // u2 a filtered copy of u1: the input matrix is nearly singular (only the windows' leakage
  // keeps the inputs' coherence below 1); those frequencies are left out and reported.
  rec.inputs = {u1, LagWithDelay(0.5, 0.3, 0).Simulate(u1)};
  rec.outputs = {Add(SecondOrder(2.0, 4.0, 0.4).Simulate(u1), WhiteNoise(kSamples, 0.1, 62))};
  const ident::SpectralResult nearly = ident::EstimateFrequencyResponses(rec.Data(), options);
  ASSERT_FALSE(nearly.warnings.empty());
  EXPECT_NE(nearly.warnings[0].find("ill-conditioned"), std::string::npos) << nearly.warnings[0];
  for (std::size_t p = 0; p < nearly.set.pairs.size(); ++p) {
    const ident::FrequencyResponse& r = nearly.set.pairs[p];
    EXPECT_GT(nearly.excluded_frequency_rad_s[p].size(), 10u);
    EXPECT_EQ(r.frequency_rad_s.size() + nearly.excluded_frequency_rad_s[p].size(), 100u);
    for (std::size_t k = 0; k < r.response.size(); ++k) {
      EXPECT_TRUE(std::isfinite(std::abs(r.response[k])) && std::isfinite(r.coherence[k]) &&
                  std::isfinite(r.random_error[k]));
    }
  }
  // u2 = 0.5 u1: singular at every frequency, a NumericalError.
  Signal half = u1;
  for (double& x : half) x *= 0.5;
  rec.inputs = {u1, half};
  try {
    ident::EstimateFrequencyResponses(rec.Data(), options);
    FAIL() << "expected a NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("linearly dependent"), std::string::npos) << e.what();
  }
  // SISO needs no inversion of the input matrix: it still works.
  EXPECT_EQ(ident::EstimateFrequencyResponses(rec.Data(), {}).set.pairs.size(), 2u);
}

TEST(IdentificationSpectralTest, BadDataAndOptionsAreInputErrors) {
  Record rec;
  rec.inputs = {Signal(kSamples, 0.25)};  // a constant stick
  rec.outputs = {WhiteNoise(kSamples, 1.0, 71)};
  EXPECT_THROW(ident::EstimateFrequencyResponses(rec.Data(), {}), InputError);
  rec.inputs = {WhiteNoise(kSamples, 1.0, 72)};
  ident::SpectralOptions o;
  o.window_s = {150.0};  // longer than half the record
  EXPECT_THROW(ident::EstimateFrequencyResponses(rec.Data(), o), InputError);
  o = {};
  o.frequency_max_rad_s = 1000.0;  // above Nyquist
  EXPECT_THROW(ident::EstimateFrequencyResponses(rec.Data(), o), InputError);
  o = {};
  o.frequency_points = ident::kMaxFrequencyPoints + 1;
  EXPECT_THROW(ident::EstimateFrequencyResponses(rec.Data(), o), InputError);
}

// The command line on a CSV log written here: two correlated sticks and two rates.
std::string WriteCliLog(bool constant_lon) {
  const Lti roll = SecondOrder(3.0, 6.0, 0.5), pitch = LagWithDelay(2.0, 0.2, 3), f = LagWithDelay(0.5, 0.4, 0);
  const std::size_t n = 6000;
  const Signal lat = WhiteNoise(n, 0.1, 81);
  const Signal lon = constant_lon ? Signal(n, 0.02) : Add(f.Simulate(lat), WhiteNoise(n, 0.1, 82));
  const Signal p = Add(roll.Simulate(lat), WhiteNoise(n, 0.01, 83));
  const Signal q = Add(pitch.Simulate(lon), WhiteNoise(n, 0.01, 84));
  std::ostringstream csv;
  csv.precision(17);
  csv << "t[s],d_lat[1],d_lon[1],p[rad/s],q[rad/s]\n";
  for (std::size_t k = 0; k < n; ++k) {
    csv << k * kDt << "," << lat[k] << "," << lon[k] << "," << p[k] << "," << q[k] << "\n";
  }
  return testing::WriteText(constant_lon ? "constant.csv" : "sticks.csv", csv.str());
}

std::string WriteCliMapping() {
  return testing::WriteText("sticks.yaml",
                            "name: sticks\nformat: csv\ntime: {column: t, unit: s}\nsignals:\n"
                            "  delta_lat: {column: d_lat, unit: \"1\"}\n  delta_lon: {column: d_lon, unit: \"1\"}\n"
                            "  roll_rate: {column: p, unit: rad/s}\n  pitch_rate: {column: q, unit: rad/s}\n");
}

TEST(IdentificationSpectralTest, CommandLineWritesTheJsonAndTheReport) {
  const std::string log = WriteCliLog(false), mapping = WriteCliMapping();
  const std::string json_path = testing::TempPath("fr.json"), report = testing::TempPath("fr_report");
  std::remove(json_path.c_str());
  std::string out, err;
  const std::string args = "freq-response " + log + " --mapping " + mapping +
                           " --inputs delta_lat,delta_lon --outputs roll_rate,pitch_rate --conditioning miso" +
                           " --json " + json_path + " --report " + report;
  ASSERT_EQ(testing::RunHeli(args, &err, &out), 0) << err << out;
  EXPECT_NE(out.find("coherence >= 0.6"), std::string::npos) << out;
  EXPECT_NE(out.find("delta_lat -> roll_rate"), std::string::npos) << out;
  const nlohmann::json j = nlohmann::json::parse(testing::ReadText(json_path));
  EXPECT_EQ(j["format"], "heli-frequency-responses-1");
  EXPECT_EQ(j["conditioning"], "miso");
  EXPECT_DOUBLE_EQ(j["sample_rate_hz"].get<double>(), 100.0);
  ASSERT_EQ(j["pairs"].size(), 4u);
  for (const auto& p : j["pairs"]) {
    for (const char* key : {"input", "output", "input_unit", "output_unit", "frequency_rad_s", "magnitude_db",
                            "phase_deg", "coherence", "random_error", "multiple_coherence"}) {
      EXPECT_TRUE(p.contains(key)) << key;
    }
  }
  EXPECT_TRUE(j.contains("settings"));
  // The file reads back through the library's reader (the frequency-domain fit's input).
  const ident::FrequencyResponseSet set = ident::ReadFrequencyResponseSet(json_path);
  const ident::FrequencyResponse* p = set.Find("delta_lat", "roll_rate");
  ASSERT_NE(p, nullptr);
  const Lti roll = SecondOrder(3.0, 6.0, 0.5);
  const ErrorStats e = Errors(
      *p, [&](double w) { return roll.Discrete(w); }, 0.9, 30.0);
  EXPECT_GT(e.points, 20);
  EXPECT_LT(std::max(e.max_magnitude_sigmas, e.max_phase_sigmas), 4.0);
  EXPECT_TRUE(testing::FileExists(report + "/frequency_response.json"));
  EXPECT_TRUE(testing::FileExists(report + "/bode_delta_lat_roll_rate.png")) << out;
  EXPECT_TRUE(testing::FileExists(report + "/bode_delta_lon_pitch_rate.png")) << out;
  // Running twice gives the same file (without the plots, which take the time).
  const std::string first = testing::ReadText(json_path);
  ASSERT_EQ(testing::RunHeli(args.substr(0, args.find(" --report")), &err, &out), 0) << err;
  EXPECT_EQ(testing::ReadText(json_path), first);
}

TEST(IdentificationSpectralTest, CommandLineErrorsNameTheProblem) {
  const std::string log = WriteCliLog(false), constant = WriteCliLog(true), mapping = WriteCliMapping();
  const std::string json_path = testing::TempPath("bad.json");
  std::remove(json_path.c_str());
  const auto expect_error = [&](const std::string& args, const std::string& fragment) {
    std::string err;
    EXPECT_EQ(testing::RunHeli("freq-response " + args + " --json " + json_path, &err), 2) << args;
    EXPECT_NE(err.find(fragment), std::string::npos) << err;
    EXPECT_FALSE(testing::FileExists(json_path)) << args;
  };
  expect_error(log + " --mapping " + mapping + " --inputs delta_foo --outputs roll_rate", "delta_foo");
  expect_error(log + " --mapping " + mapping + " --inputs delta_lat --outputs yaw_rate", "yaw_rate");
  expect_error(constant + " --mapping " + mapping + " --inputs delta_lon --outputs pitch_rate", "does not vary");
  expect_error(log + " --mapping " + mapping + " --inputs delta_lat --outputs roll_rate --time-range-s 70,90",
               "outside the log");
  expect_error(log + " --mapping " + mapping + " --inputs delta_lat --outputs roll_rate --frequency-range-rad-s 5,1",
               "frequency");
}

// The real TREX 550 hover flight (issue 11): the rates respond coherently to the sticks
// only at low frequency.  Roll rate to lateral and pitch rate to longitudinal cyclic have
// coherence >= 0.6 at 1 and 2 rad/s and lose it before 1 Hz; from 1 to 2 Hz (6.3 to 12.6
// rad/s) the coherence is 0.1-0.4 (mean about 0.2 roll, 0.12-0.13 pitch), so the log has
// no usable frequency-response content there, SISO or MISO (docs/identification.md).
TEST(IdentificationSpectralTest, Trex550RatesAreCoherentWithTheSticksOnlyBelowAbout1Hz) {
  HELI_REQUIRE_SHARED_DATA("trex550_hover.csv");
  for (const std::string conditioning : {"siso", "miso"}) {
    const std::string json_path = testing::TempPath("trex_" + conditioning + ".json");
    std::string err;
    ASSERT_EQ(testing::RunHeli("freq-response " + testing::SharedData("trex550_hover.csv") + " --mapping " +
                                   testing::Mapping("trex550_hover_csv.yaml") +
                                   " --inputs delta_lat,delta_lon --outputs roll_rate,pitch_rate --conditioning " +
                                   conditioning + " --json " + json_path,
                               &err),
              0)
        << err;
    const ident::FrequencyResponseSet set = ident::ReadFrequencyResponseSet(json_path);
    for (const auto& [input, output] : {std::pair<std::string, std::string>{"delta_lat", "roll_rate"},
                                        std::pair<std::string, std::string>{"delta_lon", "pitch_rate"}}) {
      const ident::FrequencyResponse* r = set.Find(input, output);
      ASSERT_NE(r, nullptr);
      double highest_coherent = 0.0, band_max = 0.0, band_mean = 0.0;
      int band_points = 0;
      for (std::size_t k = 0; k < r->frequency_rad_s.size(); ++k) {
        const double w = r->frequency_rad_s[k];
        if (r->coherence[k] >= 0.6) highest_coherent = w;
        if (w >= 2.0 * M_PI && w <= 4.0 * M_PI) {
          band_max = std::max(band_max, r->coherence[k]);
          band_mean += r->coherence[k];
          ++band_points;
        }
      }
      band_mean /= band_points;
      std::printf(
          "%s %s -> %s: coherence 1 rad/s %.3f, 2 rad/s %.3f; >= 0.6 up to %.2f rad/s; 1-2 Hz max %.3f "
          "mean %.3f\n",
          conditioning.c_str(), input.c_str(), output.c_str(), CoherenceNear(*r, 1.0), CoherenceNear(*r, 2.0),
          highest_coherent, band_max, band_mean);
      EXPECT_GT(CoherenceNear(*r, 1.0), 0.6) << input;
      EXPECT_GT(CoherenceNear(*r, 2.0), 0.6) << input;
      EXPECT_LT(highest_coherent, 2.0 * M_PI) << input;  // nothing coherent above 1 Hz
      EXPECT_LT(band_max, 0.5) << input;
      EXPECT_LT(band_mean, 0.3) << input;
    }
  }
}

}  // namespace
}  // namespace heli
