// Campaign throughput: runs of simulation 1 (50 s, scenarios/simulation_1.yaml) with the
// dispersions of campaigns/robustness_simulation_1.yaml, per second on one thread and on
// two, and the parallel efficiency between them, measured in the same iteration on the
// same runs; and the start-up cost of one run (its scenario loaded from the cached parsed
// files with its values, and its controller built) against loading from the files.
//
//   build/bin/heli_bench --benchmark_filter=BM_Campaign --benchmark_repetitions=5
//                        --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <chrono>
#include <memory>
#include <numeric>

#include "runtime/campaign.h"
#include "runtime/campaign_spec.h"
#include "runtime/scenario.h"

#ifndef HELI_SOURCE_DIR
#error "HELI_SOURCE_DIR must name the source tree"
#endif

namespace heli {
namespace {

// Runs flown per measurement, per thread count: even, so that two threads share them.
constexpr int kRuns = 16;

// The shipped robustness campaign restricted to simulation 1 (the ideal loop, which flies
// the whole 50 s) and one controller.
std::unique_ptr<Campaign> RobustnessCampaign(const std::string& controller) {
  CampaignSpec spec = LoadCampaignSpec(std::string(HELI_SOURCE_DIR) + "/campaigns/robustness_simulation_1.yaml");
  spec.scenarios.resize(1);
  spec.scenarios_as_written.resize(1);
  spec.controllers = {{controller, controller, {}}};
  return std::make_unique<Campaign>(spec);
}

// Seconds to fly `runs` on `jobs` threads.
double Fly(const Campaign& campaign, const std::vector<std::int64_t>& runs, int jobs) {
  const auto start = std::chrono::steady_clock::now();
  FlyRuns(campaign, runs, jobs, [](const RunOutcome& outcome) { benchmark::DoNotOptimize(outcome.record.run); });
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Items are runs (on one and two threads); counters: runs per second on one thread, on
// two, per core on two, and the efficiency rate(2) / (2 rate(1)).
void BM_CampaignThroughput(benchmark::State& state, const std::string& controller) {
  const std::unique_ptr<Campaign> campaign = RobustnessCampaign(controller);
  std::vector<std::int64_t> runs(kRuns);
  std::iota(runs.begin(), runs.end(), 0);
  double one = 0.0, two = 0.0;
  for (auto _ : state) {
    one += Fly(*campaign, runs, 1);
    two += Fly(*campaign, runs, 2);
  }
  const double flown = static_cast<double>(state.iterations()) * kRuns;
  state.SetItemsProcessed(static_cast<int64_t>(2 * flown));
  state.counters["runs_per_s_1_thread"] = flown / one;
  state.counters["runs_per_s_2_threads"] = flown / two;
  state.counters["runs_per_s_per_core_2_threads"] = flown / two / 2.0;
  state.counters["parallel_efficiency_2_threads"] = one / (2.0 * two);
}
BENCHMARK_CAPTURE(BM_CampaignThroughput, pid, std::string("pid"))->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_CampaignThroughput, backstepping, std::string("backstepping"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// What a run costs before it flies: its scenario from the cached files with its values,
// and its controller.
void BM_CampaignRunStartup(benchmark::State& state) {
  const std::unique_ptr<Campaign> campaign = RobustnessCampaign("backstepping");
  std::int64_t run = 0;
  for (auto _ : state) {
    const Scenario scenario = campaign->LoadRunScenario(run++ % 64);
    benchmark::DoNotOptimize(MakeScenarioController(scenario, "backstepping"));
  }
}
BENCHMARK(BM_CampaignRunStartup)->Unit(benchmark::kMicrosecond);

// The same from the files, parsed on every run (what the cache saves).
void BM_CampaignRunStartupUncached(benchmark::State& state) {
  const std::unique_ptr<Campaign> campaign = RobustnessCampaign("backstepping");
  std::int64_t run = 0;
  for (auto _ : state) {
    const Scenario scenario = LoadScenario(campaign->spec().scenarios[0], campaign->Overrides(run++ % 64));
    benchmark::DoNotOptimize(MakeScenarioController(scenario, "backstepping"));
  }
}
BENCHMARK(BM_CampaignRunStartupUncached)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace heli
