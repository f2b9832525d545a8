// One full identification fit of the flapping parameters from a 60 s, 100 Hz simulated
// log, with the two sensitivity routes side by side:
//   analytic   variational equations with the generated Jacobians (total through the
//              helicopter's implicit inflow by the implicit-function theorem);
//   autodiff   ceres::Jet through RK4, the Newton iterations of the inflow and the model.
// Same log, same start values, same solver settings, one simulation thread; each fit
// converges to the same estimate (checked before timing).
//
//   build/bin/heli_bench --benchmark_filter=BM_IdentifyFlapping --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "identification/frequency_domain/frequency_domain_fit.h"
#include "identification/pipeline/identify.h"
#include "runtime/model/parameter_set.h"
#include "tests/support/simulated_flight.h"
#include "tests/support/synthetic_frequency_responses.h"

#ifndef HELI_MAPPINGS_DIR
#error "HELI_MAPPINGS_DIR must be defined by the build"
#endif

namespace heli {
namespace {

struct FlappingCase {
  FlappingCase() {
    testing::SimulatedFlightOptions options;
    options.duration_s = 60.0;
    options.sensors = testing::TypicalSensors();
    // The log goes through a file as a user's would, read once, then removed (the process
    // id keeps two benchmark runs apart).
    const std::string path =
        (std::filesystem::temp_directory_path() / ("heli_bench_" + std::to_string(getpid()) + "_identify_flapping.csv"))
            .string();
    testing::WriteSimulatedHelicopterLog(path, LoadParameterSet(kDefaultParameterSet).values, options);
    ident::LogRequest request;
    request.log_path = path;
    request.mapping_path = std::string(HELI_MAPPINGS_DIR) + "/heli_sim_log_sensors.yaml";
    log = ident::PrepareLog(request);
    std::filesystem::remove(path);
    model = ident::MakeIdentModel("helicopter");
    ParameterVector start = LoadParameterSet(kDefaultParameterSet).values;
    for (const char* name : {"rotor_time_constant", "flybar_time_constant", "lat_linkage_gain", "lon_linkage_gain",
                             "hiller_mixing_gain", "hub_stiffness"}) {
      ident::FreeParameter p;
      p.name = name;
      options_.free_parameters.push_back(p);
      start(FindParameter(name)) *= 1.2;
    }
    options_.initial_parameters.assign(start.data(), start.data() + kNumParameters);
    options_.simulated_states = {"roll_rate", "pitch_rate", "flap_lon", "flap_lat", "flybar_lon", "flybar_lat"};
    options_.output_biases = {"roll_rate", "pitch_rate"};
    options_.runs = log.runs;
  }

  ident::OutputErrorResult Fit(ident::DerivativeMethod method) const {
    ident::OutputErrorOptions options = options_;
    options.derivatives = method;
    return ident::IdentifyOutputError(*model, log.uniform, options);
  }

  ident::PreparedLog log;
  std::unique_ptr<ident::IdentModel> model;
  ident::OutputErrorOptions options_;
};

const FlappingCase& Case() {
  static const FlappingCase c;
  return c;
}

void BM_IdentifyFlapping(benchmark::State& state, ident::DerivativeMethod method) {
  const FlappingCase& c = Case();
  // Both routes must find the same estimate before their speed means anything.
  static const double reference = c.Fit(ident::DerivativeMethod::kAnalytic).estimates.front().estimate;
  int iterations = 0;
  for (auto _ : state) {
    const ident::OutputErrorResult fit = c.Fit(method);
    iterations = fit.solver.iterations;
    if (std::abs(fit.estimates.front().estimate - reference) > 1e-6 * std::abs(reference)) {
      state.SkipWithError("the two sensitivity routes converged to different estimates");
    }
    benchmark::DoNotOptimize(fit);
  }
  state.counters["lm_iterations"] = iterations;
  state.counters["samples"] = c.log.uniform.size;
}

BENCHMARK_CAPTURE(BM_IdentifyFlapping, analytic, ident::DerivativeMethod::kAnalytic)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_IdentifyFlapping, autodiff, ident::DerivativeMethod::kAutodiff)->Unit(benchmark::kMillisecond);

// The frequency-domain fit of eight Mettler R-50 parameters and the lateral delay to five
// synthetic responses (43 points each), start 20-22 % off, by the two derivative routes:
//   build/bin/heli_bench --benchmark_filter=BM_FrequencyFit --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true
struct FrequencyFitCase {
  FrequencyFitCase() : model(ident::MakeIdentModel("mettler_r50")) {
    const std::vector<double> truth = ident::LoadIdentModelParameters(*model, model->default_parameter_set()).values;
    set = testing::Synthetic(*model, truth,
                             {{"delta_lat", "roll_rate"},
                              {"delta_lon", "pitch_rate"},
                              {"delta_lat", "flap_lat"},
                              {"delta_lon", "flap_lon"},
                              {"delta_ped", "yaw_rate"}},
                             {{"delta_lat", 0.04}}, true, 7);
    options.initial_parameters = truth;
    double factor = 1.2;
    for (const char* name : {"l_b", "m_a", "tau_f", "b_lat", "a_lon", "n_ped", "n_r", "k_r"}) {
      ident::FreeParameter fp;
      fp.name = name;
      options.free_parameters.push_back(fp);
      options.initial_parameters[model->FindParameter(name)] *= factor;
      factor = factor == 1.2 ? 0.78 : 1.2;
    }
    options.delayed_inputs = {"delta_lat"};
  }
  std::unique_ptr<ident::IdentModel> model;
  ident::FrequencyResponseSet set;
  ident::FrequencyFitOptions options;
};

void BM_FrequencyFit(benchmark::State& state, ident::FrequencyDerivatives route) {
  static const FrequencyFitCase c;
  ident::FrequencyFitOptions options = c.options;
  static const double reference = ident::FitFrequencyResponses(*c.model, c.set, c.options).estimates[0].estimate;
  options.derivatives = route;
  int iterations = 0;
  for (auto _ : state) {
    const ident::FrequencyFitResult fit = ident::FitFrequencyResponses(*c.model, c.set, options);
    iterations = fit.solver.iterations;
    if (std::abs(fit.estimates[0].estimate - reference) > 1e-6 * std::abs(reference)) {
      state.SkipWithError("the two derivative routes converged to different estimates");
    }
    benchmark::DoNotOptimize(fit);
  }
  state.counters["lm_iterations"] = iterations;
}

BENCHMARK_CAPTURE(BM_FrequencyFit, analytic, ident::FrequencyDerivatives::kAnalytic)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FrequencyFit, numeric, ident::FrequencyDerivatives::kNumeric)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace heli
