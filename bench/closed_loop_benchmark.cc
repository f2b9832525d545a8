// Closed-loop simulation speed: simulation 1 (scenarios/simulation_1.yaml, 50 s) with a
// controller, no log written.  Reports simulated seconds per wall-clock second.
//
//   build/bin/heli_bench --benchmark_filter=BM_ClosedLoopSim --benchmark_repetitions=10
//                        --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "runtime/scenario.h"

#ifndef HELI_SOURCE_DIR
#error "HELI_SOURCE_DIR must name the source tree"
#endif

namespace heli {
namespace {

void RunClosedLoop(benchmark::State& state, const std::string& controller_name) {
  const Scenario scenario = LoadScenario(std::string(HELI_SOURCE_DIR) + "/scenarios/simulation_1.yaml");
  const std::unique_ptr<Controller> controller = MakeScenarioController(scenario, controller_name);
  for (auto _ : state) {
    const SimulationResult result =
        Simulate(PlantModel(scenario.parameters.values), *controller, *scenario.reference,
                 WindField(scenario.wind, scenario.simulation.control_period_s), scenario.initial_state,
                 scenario.simulation);
    if (result.diverged) {
      state.SkipWithError(("diverged: " + result.divergence_cause).c_str());
      return;
    }
    benchmark::DoNotOptimize(result.metrics.rms_position_error_m);
  }
  state.counters["simulated_s_per_wall_s"] =
      benchmark::Counter(scenario.simulation.duration_s * state.iterations(), benchmark::Counter::kIsRate);
}

void BM_ClosedLoopSimPid(benchmark::State& state) { RunClosedLoop(state, "pid"); }
void BM_ClosedLoopSimBackstepping(benchmark::State& state) { RunClosedLoop(state, "backstepping"); }
BENCHMARK(BM_ClosedLoopSimPid)->Name("BM_ClosedLoopSim/pid")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ClosedLoopSimBackstepping)->Name("BM_ClosedLoopSim/backstepping")->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace heli
