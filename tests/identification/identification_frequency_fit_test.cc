// The frequency-domain fit (identification/frequency_domain/frequency_domain_fit.h) and the model response
// it fits (identification/frequency_domain/linear_model_response.h), held against independent references:
//  * the response H(jw) against an RK4 simulation of the generated nonlinear dynamics
//    (model.Evaluate, not A and B) started on the sinusoidal steady state it predicts,
//    for Mettler's R-50 and for the helicopter about its trim;
//  * Mettler's yaw pair against the closed form of its two-state yaw/yaw-damper system;
//  * fits of synthetic responses (known parameters and delays, noise scaled by the
//    coherence) that recover the truth within three reported standard deviations, with a
//    small cost; a parameter no fitted pair depends on is reported as not determined;
//  * the analytic derivative route against Ceres' central differences;
//  * bad inputs (pair not in the set or not in the model, unknown parameter, no coherent
//    range) and determinism.
#include <ceres/cost_function.h>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <map>
#include <nlohmann/json.hpp>
#include <random>

#include "identification/frequency_domain/frequency_domain_fit.h"
#include "identification/frequency_domain/frequency_response.h"
#include "identification/frequency_domain/linear_model_response.h"
#include "identification/time_domain/ident_model.h"
#include "runtime/common/errors.h"
#include "runtime/common/rk4.h"
#include "tests/support/cli_runner.h"
#include "tests/support/synthetic_frequency_responses.h"
#include "tests/support/test_files.h"

namespace heli {
namespace {

using ident::FrequencyFitOptions;
using ident::FrequencyFitResult;
using ident::FrequencyResponse;
using ident::FrequencyResponseSet;
using ident::IdentModel;
using testing::SweepCoherence;
using testing::Synthetic;

std::vector<double> MettlerParameters(const IdentModel& model) {
  return ident::LoadIdentModelParameters(model, model.default_parameter_set()).values;
}

void Set(const IdentModel& model, const std::string& name, double value, std::vector<double>* p) {
  const int i = model.FindParameter(name);
  ASSERT_GE(i, 0) << name;
  (*p)[i] = value;
}

double Get(const IdentModel& model, const std::string& name, const std::vector<double>& p) {
  return p[model.FindParameter(name)];
}

// Simulates x' = f(x0 + dx, u0 + eps sin(w t)) with RK4 from the steady state that H
// predicts and returns the largest deviation of every state from it over two periods,
// relative to the largest predicted amplitude.
double SinusoidMismatch(const IdentModel& model, const std::vector<double>& p, const ident::OperatingPoint& point,
                        int input, double w, double eps) {
  const ident::StateSpace ss = ident::Linearize(model, p, point);
  const int n = model.num_states();
  const Eigen::VectorXcd x_hat =
      ident::Resolvent(ss.a, w).Solve(ss.b.col(input).cast<std::complex<double>>()) * std::complex<double>(0, -1);
  // u = eps sin(w t) = Re(-j eps e^{jwt}): the state is Re(eps X e^{jwt}) with X = -j (jwI - A)^{-1} b.
  // The operating point drifts where f(x0, u0) != 0: the positions in forward flight.
  double warm = model.InitialWarmStart(p.data());
  Eigen::VectorXd f0(n);
  EXPECT_TRUE(model.Evaluate(point.state.data(), point.input.data(), p.data(), point.exogenous.data(), &warm, f0.data(),
                             nullptr, nullptr, nullptr));
  const auto predicted = [&](double t) {
    Eigen::VectorXd x(n);
    for (int i = 0; i < n; ++i) {
      x(i) = point.state[i] + f0(i) * t + eps * std::real(x_hat(i) * std::polar(1.0, w * t));
    }
    return x;
  };
  const auto derivative = [&](double t, const Eigen::VectorXd& x) {
    std::vector<double> u = point.input;
    u[input] += eps * std::sin(w * t);
    Eigen::VectorXd f(n);
    EXPECT_TRUE(model.Evaluate(x.data(), u.data(), p.data(), point.exogenous.data(), &warm, f.data(), nullptr, nullptr,
                               nullptr));
    return f;
  };
  const double period = 2.0 * M_PI / w, h = period / 400.0;
  Eigen::VectorXd x = predicted(0.0);
  double worst = 0.0;
  for (int k = 1; k <= 800; ++k) {
    x = Rk4Step(derivative, (k - 1) * h, x, h);
    worst = std::max(worst, (x - predicted(k * h)).cwiseAbs().maxCoeff());
  }
  return worst / (eps * x_hat.cwiseAbs().maxCoeff());
}

TEST(LinearModelResponseTest, MettlerResponseIsTheSinusoidalSteadyStateOfTheDynamics) {
  const auto model = ident::MakeIdentModel("mettler_r50");
  const std::vector<double> p = MettlerParameters(*model);
  const ident::OperatingPoint point = ident::ComputeOperatingPoint(*model, p);
  for (const char* input : {"delta_lat", "delta_lon", "delta_ped"}) {
    for (const double w : {1.0, 6.0, 25.0}) {
      EXPECT_LT(SinusoidMismatch(*model, p, point, model->FindInput(input), w, 0.01), 1e-6) << input << " " << w;
    }
  }
}

TEST(LinearModelResponseTest, HelicopterResponseAboutItsTrimMatchesTheNonlinearModel) {
  const auto model = ident::MakeIdentModel("helicopter");
  const std::vector<double> p = ident::LoadIdentModelParameters(*model, model->default_parameter_set()).values;
  for (const double v_north : {0.0, 5.0}) {  // hover, and 5 m/s forward flight
    ident::TrimRequest trim;
    trim.v_north_mps = v_north;
    const ident::OperatingPoint point = ident::ComputeOperatingPoint(*model, p, trim);
    EXPECT_GT(point.trim_iterations, 0);
    EXPECT_NEAR(point.state[model->FindState("v_north")], v_north, 1e-12);
    for (const char* input : {"delta_lat", "delta_lon"}) {
      for (const double w : {2.0, 10.0}) {
        // A small amplitude: the difference is of second order in it.
        EXPECT_LT(SinusoidMismatch(*model, p, point, model->FindInput(input), w, 1e-4), 2e-3)
            << input << " " << w << " " << v_north;
      }
    }
  }
}

// Mettler's yaw channel with the couplings into it removed: r' = Nr r + Nrfb r_fb + Nped
// d_ped, r_fb' = Kr r + Krfb r_fb, so r/d_ped = Nped (s - Krfb) / ((s - Nr)(s - Krfb) - Nrfb Kr).
TEST(LinearModelResponseTest, MettlerYawPairEqualsItsClosedForm) {
  const auto model = ident::MakeIdentModel("mettler_r50");
  std::vector<double> p = MettlerParameters(*model);
  for (const char* coupling : {"n_v", "n_p", "n_w"}) Set(*model, coupling, 0.0, &p);
  const ident::StateSpace ss = ident::Linearize(*model, p, ident::ComputeOperatingPoint(*model, p));
  const ident::ResponseChannels channels{{ident::OutputStateOf(*model, "yaw_rate")},
                                         {ident::InputOf(*model, "delta_ped")}};
  const double nr = Get(*model, "n_r", p), nrfb = Get(*model, "n_rfb", p), nped = Get(*model, "n_ped", p);
  const double kr = Get(*model, "k_r", p), krfb = Get(*model, "k_rfb", p);
  for (const double w : {0.3, 2.0, 9.0, 40.0}) {
    const std::complex<double> s(0.0, w);
    const std::complex<double> expected = nped * (s - krfb) / ((s - nr) * (s - krfb) - nrfb * kr);
    const double tau = 0.03;
    const std::complex<double> h = ident::TransferMatrix(ss, channels, w, {tau})(0, 0);
    EXPECT_NEAR(std::abs(h - expected * std::polar(1.0, -w * tau)), 0.0, 1e-12 * std::abs(expected)) << w;
  }
}

TEST(LinearModelResponseTest, SingularResolventIsReported) {
  const auto model = ident::MakeIdentModel("helicopter");
  const std::vector<double> p = ident::LoadIdentModelParameters(*model, model->default_parameter_set()).values;
  const ident::StateSpace ss = ident::Linearize(*model, p, ident::ComputeOperatingPoint(*model, p));
  try {
    ident::Resolvent(ss.a, 0.0);  // the positions integrate the velocities
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("singular at w = 0"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(ident::Resolvent(ss.a, 0.1));
}

TEST(LinearModelResponseTest, UnknownSignalsAreNamed) {
  const auto model = ident::MakeIdentModel("helicopter");
  try {
    ident::OutputStateOf(*model, "u_body");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'u_body' is not a state of model helicopter"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("v_north"), std::string::npos);
  }
  EXPECT_THROW(ident::InputOf(*model, "throttle"), InputError);
}

// --- synthetic responses ------------------------------------------------------------------

const std::vector<std::pair<std::string, std::string>> kMettlerPairs = {{"delta_lat", "roll_rate"},
                                                                        {"delta_lon", "pitch_rate"},
                                                                        {"delta_lat", "flap_lat"},
                                                                        {"delta_lon", "flap_lon"},
                                                                        {"delta_ped", "yaw_rate"}};
const std::vector<std::string> kMettlerFree = {"l_b", "m_a", "tau_f", "b_lat", "a_lon", "n_ped", "n_r", "k_r"};

FrequencyFitOptions MettlerOptions(const IdentModel& model, const std::vector<double>& truth,
                                   const std::vector<std::string>& free) {
  FrequencyFitOptions options;
  options.initial_parameters = truth;
  double factor = 1.2;
  for (const std::string& name : free) {
    ident::FreeParameter fp;
    fp.name = name;
    options.free_parameters.push_back(fp);
    options.initial_parameters[model.FindParameter(name)] *= factor;  // 20-25 % off
    factor = factor == 1.2 ? 0.78 : 1.2;
  }
  options.delayed_inputs = {"delta_lat", "delta_lon"};
  options.initial_delay_s = 0.0;
  return options;
}

const ident::Estimate& Find(const FrequencyFitResult& fit, const std::string& name) {
  for (const ident::Estimate& e : fit.estimates) {
    if (e.name == name) return e;
  }
  throw std::runtime_error("no estimate " + name);
}

TEST(FrequencyFitTest, RecoversMettlerParametersAndDelaysFromNoisyResponses) {
  const auto model = ident::MakeIdentModel("mettler_r50");
  const std::vector<double> truth = MettlerParameters(*model);
  const std::map<std::string, double> delays = {{"delta_lat", 0.04}, {"delta_lon", 0.025}};
  const FrequencyResponseSet set = Synthetic(*model, truth, kMettlerPairs, delays, true, 7);
  const FrequencyFitResult fit = ident::FitFrequencyResponses(*model, set, MettlerOptions(*model, truth, kMettlerFree));
  EXPECT_EQ(fit.solver.termination, ceres::CONVERGENCE);
  std::printf("J_avg %.3f; residual variance factor %.3f; %d iterations\n", fit.average_cost,
              fit.uncertainty.residual_variance_factor, fit.solver.iterations);
  for (const auto& pair : fit.pairs) {
    std::printf("  %s -> %s: J %.3f over %.3g-%.3g rad/s, %zu points\n", pair.input.c_str(), pair.output.c_str(),
                pair.cost, pair.points.frequency_rad_s.front(), pair.points.frequency_rad_s.back(),
                pair.points.frequency_rad_s.size());
    EXPECT_LT(pair.cost, 20.0) << pair.input << " " << pair.output;
    EXPECT_TRUE(pair.points.interpolated);
  }
  EXPECT_LT(fit.average_cost, 10.0);
  for (std::size_t k = 0; k < fit.estimates.size(); ++k) {
    const ident::Estimate& e = fit.estimates[k];
    const double expected = e.kind == ident::EstimateKind::kDelay ? delays.at(e.name) : Get(*model, e.name, truth);
    std::printf("  %-10s truth %-9.5g estimate %-9.5g +- %-8.3g (CR %.2f %%, I %.2f %%, a-posteriori %.3g) %+.2f std\n",
                e.name.c_str(), expected, e.estimate, e.std, e.cr_percent, e.insensitivity_percent,
                fit.std_residual_scaled[k], (e.estimate - expected) / e.std);
    ASSERT_TRUE(std::isfinite(e.std)) << e.name;
    EXPECT_LT(std::abs(e.estimate - expected), 3.0 * e.std) << e.name;
    EXPECT_LT(e.cr_percent, 20.0) << e.name;
    EXPECT_FALSE(e.at_bound) << e.name;
  }
  EXPECT_TRUE(fit.undetermined.empty()) << fit.undetermined[0].name << ": " << fit.undetermined[0].reasons[0];
}

TEST(FrequencyFitTest, NoiseFreeResponsesAreFittedExactly) {
  const auto model = ident::MakeIdentModel("mettler_r50");
  const std::vector<double> truth = MettlerParameters(*model);
  const std::map<std::string, double> delays = {{"delta_lat", 0.04}, {"delta_lon", 0.025}};
  const FrequencyResponseSet set = Synthetic(*model, truth, kMettlerPairs, delays, false, 0);
  FrequencyFitOptions options = MettlerOptions(*model, truth, kMettlerFree);
  // Denser than the data: the measured points themselves are fitted, without the error of
  // interpolating between them (J 0.003 at 20 per decade from these 43 per decade).
  options.points_per_decade = 100.0;
  const FrequencyFitResult fit = ident::FitFrequencyResponses(*model, set, options);
  EXPECT_FALSE(fit.pairs[0].points.interpolated);
  EXPECT_LT(fit.average_cost, 1e-12);
  for (const ident::Estimate& e : fit.estimates) {
    const double expected = e.kind == ident::EstimateKind::kDelay ? delays.at(e.name) : Get(*model, e.name, truth);
    EXPECT_NEAR(e.estimate, expected, 1e-7 * std::abs(expected)) << e.name;
  }
}

TEST(FrequencyFitTest, ParametersThePairsDoNotObserveAreReportedAsUndetermined) {
  const auto model = ident::MakeIdentModel("mettler_r50");
  const std::vector<double> truth = MettlerParameters(*model);
  const FrequencyResponseSet set =
      Synthetic(*model, truth, {{"delta_lat", "roll_rate"}, {"delta_lat", "flap_lat"}}, {}, true, 11);
  // z_col (heave per collective) acts on no fitted pair; b_lat and l_b are observed.
  FrequencyFitOptions options = MettlerOptions(*model, truth, {"l_b", "b_lat", "z_col"});
  options.delayed_inputs.clear();
  const FrequencyFitResult fit = ident::FitFrequencyResponses(*model, set, options);
  ASSERT_EQ(fit.undetermined.size(), 1u);
  EXPECT_EQ(fit.undetermined[0].name, "z_col");
  EXPECT_NE(fit.undetermined[0].reasons[0].find("do not depend on it"), std::string::npos);
  EXPECT_FALSE(std::isfinite(Find(fit, "z_col").std));
  EXPECT_TRUE(std::isfinite(Find(fit, "l_b").std));
  bool warned = false;
  for (const std::string& w : fit.warnings) warned |= w.find("z_col is not determined") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(FrequencyFitTest, WeaklyObservedParameterFailsTheInsensitivityGuideline) {
  const auto model = ident::MakeIdentModel("mettler_r50");
  const std::vector<double> truth = MettlerParameters(*model);
  const FrequencyResponseSet set = Synthetic(*model, truth, {{"delta_lat", "roll_rate"}}, {}, true, 5);
  // The roll-rate response hardly depends on the speed damping y_v above 0.3 rad/s.
  FrequencyFitOptions options = MettlerOptions(*model, truth, {"l_b", "b_lat", "y_v"});
  options.delayed_inputs.clear();
  const FrequencyFitResult fit = ident::FitFrequencyResponses(*model, set, options);
  const ident::Estimate& yv = Find(fit, "y_v");
  std::printf("y_v: I %.3g %%, CR %.3g %%\n", yv.insensitivity_percent, yv.cr_percent);
  EXPECT_GT(yv.cr_percent, 20.0);
  bool listed = false;
  for (const auto& d : fit.undetermined) listed |= d.name == "y_v";
  EXPECT_TRUE(listed);
}

// Monte Carlo over the noise: the scatter of the estimates is what std_residual_scaled says
// (the a-posteriori std), and below CIFER's Cramer-Rao bound, which assumes larger fit
// errors than these data have.
TEST(FrequencyFitTest, ResidualScaledStdMatchesTheScatterOfTheEstimates) {
  const auto model = ident::MakeIdentModel("mettler_r50");
  const std::vector<double> truth = MettlerParameters(*model);
  const std::vector<std::string> free = {"l_b", "tau_f", "b_lat"};
  FrequencyFitOptions options = MettlerOptions(*model, truth, free);
  options.delayed_inputs = {"delta_lat"};
  constexpr int kRuns = 24;
  std::vector<std::vector<double>> errors(free.size() + 1);
  std::vector<double> scaled(free.size() + 1, 0.0), crb(free.size() + 1, 0.0);
  for (int run = 0; run < kRuns; ++run) {
    const FrequencyResponseSet set = Synthetic(*model, truth, {{"delta_lat", "roll_rate"}, {"delta_lat", "flap_lat"}},
                                               {{"delta_lat", 0.04}}, true, 100 + run);
    const FrequencyFitResult fit = ident::FitFrequencyResponses(*model, set, options);
    for (std::size_t k = 0; k < fit.estimates.size(); ++k) {
      const ident::Estimate& e = fit.estimates[k];
      const double expected = e.kind == ident::EstimateKind::kDelay ? 0.04 : Get(*model, e.name, truth);
      errors[k].push_back(e.estimate - expected);
      scaled[k] += fit.std_residual_scaled[k] / kRuns;
      crb[k] += e.std / kRuns;
    }
  }
  for (std::size_t k = 0; k < errors.size(); ++k) {
    double mean = 0.0, var = 0.0;
    for (const double e : errors[k]) mean += e / kRuns;
    for (const double e : errors[k]) var += (e - mean) * (e - mean) / (kRuns - 1);
    const double spread = std::sqrt(var);
    std::printf("unknown %zu: spread %.3g, mean std_residual_scaled %.3g (ratio %.2f), mean CR %.3g (ratio %.2f)\n", k,
                spread, scaled[k], spread / scaled[k], crb[k], spread / crb[k]);
    EXPECT_GT(spread / scaled[k], 1.0 / 1.5) << k;
    EXPECT_LT(spread / scaled[k], 1.5) << k;
    EXPECT_LT(spread, crb[k]) << k;
    EXPECT_LT(std::abs(mean), 3.0 * spread / std::sqrt(kRuns)) << k;  // unbiased
  }
}

// Largest difference between the analytic and the numeric residual Jacobians of every
// pair, relative to the largest entry.
double RouteMismatch(const ident::FrequencyFitProblem& problem) {
  double worst = 0.0;
  const std::vector<double> theta = problem.initial_theta();
  for (int pair = 0; pair < problem.num_pairs(); ++pair) {
    const int rows = problem.pair_residuals(pair), n = problem.num_unknowns();
    std::vector<double> r1(rows), r2(rows), j1(rows * n), j2(rows * n);
    const double* parameters[] = {theta.data()};
    double* jac1[] = {j1.data()};
    double* jac2[] = {j2.data()};
    EXPECT_TRUE(problem.MakeCost(pair, ident::FrequencyDerivatives::kAnalytic)->Evaluate(parameters, r1.data(), jac1));
    EXPECT_TRUE(problem.MakeCost(pair, ident::FrequencyDerivatives::kNumeric)->Evaluate(parameters, r2.data(), jac2));
    // Relative to the largest entry of the pair's Jacobian: a parameter that does not act
    // on the pair has an analytic column of zeros and a numeric one of rounding noise.
    double scale = 0.0, diff = 0.0;
    for (int e = 0; e < rows * n; ++e) {
      scale = std::max(scale, std::abs(j1[e]));
      diff = std::max(diff, std::abs(j1[e] - j2[e]));
    }
    EXPECT_GT(scale, 0.0) << pair;
    worst = std::max(worst, diff / scale);
    for (int r = 0; r < rows; ++r) EXPECT_EQ(r1[r], r2[r]);
  }
  return worst;
}

TEST(FrequencyFitTest, AnalyticDerivativesAgreeWithCentralDifferences) {
  const auto mettler = ident::MakeIdentModel("mettler_r50");
  const std::vector<double> truth = MettlerParameters(*mettler);
  const FrequencyResponseSet set = Synthetic(*mettler, truth, kMettlerPairs, {{"delta_lat", 0.04}}, true, 3);
  const ident::FrequencyFitProblem problem(*mettler, set, MettlerOptions(*mettler, truth, kMettlerFree));
  const double mettler_mismatch = RouteMismatch(problem);
  std::printf("mettler_r50: analytic (Jets) vs numeric: %.3g\n", mettler_mismatch);
  EXPECT_LT(mettler_mismatch, 1e-6);

  // The helicopter: central differences of its generated Jacobians with the trim re-solved.
  const auto heli_model = ident::MakeIdentModel("helicopter");
  const std::vector<double> p =
      ident::LoadIdentModelParameters(*heli_model, heli_model->default_parameter_set()).values;
  const FrequencyResponseSet heli_set =
      Synthetic(*heli_model, p, {{"delta_lat", "roll_rate"}, {"delta_lon", "pitch_rate"}}, {}, false, 0);
  FrequencyFitOptions options;
  options.initial_parameters = p;
  for (const char* name : {"rotor_time_constant", "lat_linkage_gain", "hub_stiffness", "lat_cyclic_offset"}) {
    ident::FreeParameter fp;
    fp.name = name;
    options.free_parameters.push_back(fp);
  }
  options.delayed_inputs = {"delta_lon"};
  const ident::FrequencyFitProblem heli_problem(*heli_model, heli_set, options);
  const double heli_mismatch = RouteMismatch(heli_problem);
  std::printf("helicopter: analytic (differenced A, B) vs numeric: %.3g\n", heli_mismatch);
  EXPECT_LT(heli_mismatch, 1e-4);
}

TEST(FrequencyFitTest, NumericRouteGivesTheSameFit) {
  const auto model = ident::MakeIdentModel("mettler_r50");
  const std::vector<double> truth = MettlerParameters(*model);
  const FrequencyResponseSet set = Synthetic(*model, truth, kMettlerPairs, {{"delta_lat", 0.04}}, true, 9);
  FrequencyFitOptions options = MettlerOptions(*model, truth, kMettlerFree);
  options.delayed_inputs = {"delta_lat"};
  const FrequencyFitResult analytic = ident::FitFrequencyResponses(*model, set, options);
  options.derivatives = ident::FrequencyDerivatives::kNumeric;
  const FrequencyFitResult numeric = ident::FitFrequencyResponses(*model, set, options);
  for (std::size_t k = 0; k < analytic.estimates.size(); ++k) {
    EXPECT_NEAR(analytic.estimates[k].estimate, numeric.estimates[k].estimate, 1e-3 * analytic.estimates[k].std)
        << analytic.estimates[k].name;
    EXPECT_NEAR(analytic.estimates[k].std, numeric.estimates[k].std, 1e-4 * analytic.estimates[k].std);
  }
}

TEST(FrequencyFitTest, HelicopterRotorParametersFromItsRateResponses) {
  const auto model = ident::MakeIdentModel("helicopter");
  const std::vector<double> truth = ident::LoadIdentModelParameters(*model, model->default_parameter_set()).values;
  const FrequencyResponseSet set = Synthetic(*model, truth, {{"delta_lat", "roll_rate"}, {"delta_lon", "pitch_rate"}},
                                             {{"delta_lat", 0.02}}, true, 21);
  FrequencyFitOptions options;
  options.initial_parameters = truth;
  for (const char* name : {"rotor_time_constant", "lat_linkage_gain", "lon_linkage_gain"}) {
    ident::FreeParameter fp;
    fp.name = name;
    options.free_parameters.push_back(fp);
    options.initial_parameters[model->FindParameter(name)] *= 1.2;
  }
  options.delayed_inputs = {"delta_lat"};
  const FrequencyFitResult fit = ident::FitFrequencyResponses(*model, set, options);
  std::printf("helicopter: J_avg %.3f\n", fit.average_cost);
  EXPECT_LT(fit.average_cost, 10.0);
  for (const ident::Estimate& e : fit.estimates) {
    const double expected = e.kind == ident::EstimateKind::kDelay ? 0.02 : Get(*model, e.name, truth);
    std::printf("  %-20s truth %-9.5g estimate %-9.5g +- %-8.3g (CR %.2f %%)\n", e.name.c_str(), expected, e.estimate,
                e.std, e.cr_percent);
    EXPECT_LT(std::abs(e.estimate - expected), 3.0 * e.std) << e.name;
  }
}

TEST(FrequencyFitTest, BadInputsGiveClearErrors) {
  const auto model = ident::MakeIdentModel("mettler_r50");
  const std::vector<double> truth = MettlerParameters(*model);
  const FrequencyResponseSet set = Synthetic(*model, truth, {{"delta_lat", "roll_rate"}}, {}, true, 1);
  const auto expect_error = [&](const FrequencyFitOptions& options, const FrequencyResponseSet& s,
                                const std::string& text) {
    try {
      ident::FitFrequencyResponses(*model, s, options);
      ADD_FAILURE() << "expected an InputError containing: " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  FrequencyFitOptions options = MettlerOptions(*model, truth, {"l_b"});
  options.delayed_inputs.clear();
  FrequencyFitOptions o = options;
  o.pairs = {{"delta_lon", "pitch_rate"}};
  expect_error(o, set, "pair delta_lon -> pitch_rate is not in the frequency-response set");
  o = options;
  o.free_parameters[0].name = "rotor_speed";
  expect_error(o, set, "'rotor_speed' is not a parameter of model mettler_r50");
  o = options;
  o.min_coherence = 0.995;
  expect_error(o, set, "0 measured frequencies in [0, inf] rad/s with coherence >= 0.995");
  o = options;
  o.pairs = {{"delta_lat", "roll_rate", 70.0, 100.0}};
  expect_error(o, set, "pair delta_lat -> roll_rate: 0 measured frequencies in [70, 100] rad/s");
  FrequencyResponseSet foreign = set;
  foreign.pairs[0].output = "accel_y";
  expect_error(options, foreign, "output 'accel_y' is not a state of model mettler_r50");
  o = options;
  o.delayed_inputs = {"delta_thrust"};
  expect_error(o, set, "input 'delta_thrust' is not an input of model mettler_r50");
}

TEST(FrequencyFitTest, SameInputsGiveTheSameFitBitForBit) {
  const auto model = ident::MakeIdentModel("mettler_r50");
  const std::vector<double> truth = MettlerParameters(*model);
  const FrequencyResponseSet set = Synthetic(*model, truth, kMettlerPairs, {{"delta_lat", 0.04}}, true, 4);
  FrequencyFitOptions options = MettlerOptions(*model, truth, kMettlerFree);
  options.delayed_inputs = {"delta_lat"};
  const FrequencyFitResult a = ident::FitFrequencyResponses(*model, set, options);
  const FrequencyFitResult b = ident::FitFrequencyResponses(*model, set, options);
  std::printf("%d iterations, %s\n", a.solver.iterations, ceres::TerminationTypeToString(a.solver.termination));
  for (std::size_t k = 0; k < a.estimates.size(); ++k) {
    EXPECT_EQ(a.estimates[k].estimate, b.estimates[k].estimate);
    EXPECT_TRUE(a.estimates[k].std == b.estimates[k].std ||
                (std::isnan(a.estimates[k].std) && std::isnan(b.estimates[k].std)));
  }
  EXPECT_EQ(a.average_cost, b.average_cost);
}

TEST(FrequencyFitTest, PointsAreSpacedTwentyPerDecadeWithinTheCoherentRange) {
  const auto model = ident::MakeIdentModel("mettler_r50");
  const FrequencyResponseSet set =
      Synthetic(*model, MettlerParameters(*model), {{"delta_lat", "roll_rate"}}, {}, false, 0);
  const ident::FrequencyPoints points = ident::SelectFrequencyPoints(set.pairs[0], 0.0, 1e9, 0.6, 20.0, 5);
  ASSERT_GT(points.frequency_rad_s.size(), 5u);
  for (std::size_t k = 1; k + 1 < points.frequency_rad_s.size(); ++k) {
    EXPECT_NEAR(std::log10(points.frequency_rad_s[k] / points.frequency_rad_s[k - 1]), 0.05, 1e-9);
  }
  for (const double g2 : points.coherence) EXPECT_GE(g2, 0.6);
  // The coherent range of the sweep: where SweepCoherence >= 0.6.
  EXPECT_GE(SweepCoherence(points.frequency_rad_s.front()), 0.6);
  EXPECT_LT(SweepCoherence(points.frequency_rad_s.front() / 1.06), 0.6);
  EXPECT_NEAR(ident::CoherenceWeight(1.0), std::pow(1.58 * (1.0 - std::exp(-1.0)), 2), 1e-15);
  EXPECT_NEAR(ident::CoherenceWeight(1.0), 1.0, 3e-3);  // 1.58 makes W_gamma(1) about 1
}

// heli freq-fit end to end: FIT.json has identify's keys and the frequency-domain ones, the
// parameter file has the estimates; bad input exits with 2 and writes nothing.
TEST(FrequencyFitCliTest, FitsAResponseFileAndWritesFitJsonAndParameters) {
  const auto model = ident::MakeIdentModel("mettler_r50");
  const std::vector<double> truth = MettlerParameters(*model);
  const FrequencyResponseSet set = Synthetic(*model, truth, kMettlerPairs, {{"delta_lat", 0.04}}, true, 7);
  const std::string responses = testing::WriteText("fr.json", ident::FrequencyResponseSetJson(set).dump(1));
  const std::string fit_path = testing::TempPath("fit.json"), params_path = testing::TempPath("fit_params.yaml");
  std::remove(fit_path.c_str());
  std::remove(params_path.c_str());
  std::string err, out;
  const int status = testing::RunHeli("freq-fit " + responses +
                                          " --model mettler_r50 --params l_b,tau_f,b_lat --set l_b=140 "
                                          "--pairs delta_lat/roll_rate,delta_lat/flap_lat --range "
                                          "delta_lat/roll_rate=0.5:40 --delays delta_lat --json " +
                                          fit_path + " --params-out " + params_path,
                                      &err, &out);
  ASSERT_EQ(status, 0) << err << out;
  EXPECT_NE(out.find("J_avg"), std::string::npos) << out;
  const nlohmann::json fit = nlohmann::json::parse(testing::ReadText(fit_path));
  for (const char* key :
       {"model", "responses", "log", "init", "settings", "parameters", "delays", "correlation", "pairs", "cost",
        "undetermined", "uncertainty", "operating_point", "solver", "warnings", "notes"}) {
    EXPECT_TRUE(fit.contains(key)) << key;
  }
  const nlohmann::json& lb = fit["parameters"]["l_b"];
  EXPECT_NEAR(lb["estimate"].get<double>(), 166.1, 3.0 * lb["std"].get<double>());
  EXPECT_EQ(lb["initial"].get<double>(), 140.0);
  for (const char* key : {"std", "cr_percent", "insensitivity_percent", "std_residual_scaled", "lower", "upper"}) {
    EXPECT_TRUE(lb.contains(key)) << key;
  }
  EXPECT_TRUE(fit["delays"].contains("delta_lat"));
  ASSERT_EQ(fit["pairs"].size(), 2u);
  EXPECT_GE(fit["pairs"][0]["min_frequency_rad_s"].get<double>(), 0.5);
  EXPECT_LE(fit["pairs"][0]["max_frequency_rad_s"].get<double>(), 40.0);
  EXPECT_LT(fit["cost"]["average"].get<double>(), 10.0);
  EXPECT_TRUE(fit["cost"]["average_within_guideline"].get<bool>());
  const std::string yaml = testing::ReadText(params_path);
  EXPECT_NE(yaml.find("identified by heli freq-fit"), std::string::npos);
  EXPECT_NE(yaml.find("model: mettler_r50"), std::string::npos);

  std::remove(fit_path.c_str());
  EXPECT_EQ(testing::RunHeli("freq-fit " + responses +
                                 " --model mettler_r50 --params l_b --pairs "
                                 "delta_lon/roll_rate --json " +
                                 fit_path,
                             &err, &out),
            2);
  EXPECT_NE(err.find("pair delta_lon -> roll_rate is not in the frequency-response set"), std::string::npos) << err;
  EXPECT_FALSE(testing::FileExists(fit_path));
  EXPECT_EQ(testing::RunHeli("freq-fit " + testing::TempPath("missing.json") + " --model mettler_r50 --params l_b",
                             &err, &out),
            2);
  EXPECT_NE(err.find("cannot open file"), std::string::npos) << err;
}

// Magnitudes of 1e308 dB make residuals that are not finite: heli's own error, and nothing
// of Ceres' (glog's "Logging before InitGoogleLogging()" and the residual block dump).
// Magnitudes of 1e308 dB once reached Ceres as infinities and failed there (exit 3, with
// glog's "Logging before InitGoogleLogging" and a residual dump): they are refused as the
// input they are, naming the file and the key, and no Ceres or glog line reaches the user.
TEST(FrequencyFitCliTest, ImplausibleMagnitudesAreRefusedWithoutCeresLogging) {
  const auto model = ident::MakeIdentModel("mettler_r50");
  const FrequencyResponseSet set =
      Synthetic(*model, MettlerParameters(*model), {{"delta_lat", "roll_rate"}}, {}, false, 1);
  nlohmann::json responses = ident::FrequencyResponseSetJson(set);
  for (nlohmann::json& pair : responses["pairs"]) {
    for (nlohmann::json& magnitude : pair["magnitude_db"]) magnitude = 1e308;
  }
  const std::string path = testing::WriteText("fr_huge.json", responses.dump(1));
  std::string err, out;
  EXPECT_EQ(testing::RunHeli("freq-fit " + path + " --model mettler_r50 --params l_b --pairs delta_lat/roll_rate", &err,
                             &out),
            2);
  EXPECT_NE(err.find(path + ": pairs[0].magnitude_db[0]"), std::string::npos) << err;
  EXPECT_EQ(err.find("InitGoogleLogging"), std::string::npos) << err;
  EXPECT_EQ(err.find("ResidualBlock"), std::string::npos) << err;
}

}  // namespace
}  // namespace heli
