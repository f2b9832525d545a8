// Campaign throughput: runs of simulation 1 (50 s, scenarios/simulation_1.yaml) with the
// dispersions of campaigns/robustness_simulation_1.yaml, per second on one thread and on
// two, and the parallel efficiency between them, measured in the same iteration on the
// same runs; and the start-up cost of one run (its scenario loaded from the cached parsed
// files with its values, and its controller built) against loading from the files.
//
//   build/bin/heli_bench --benchmark_filter=BM_Campaign --benchmark_repetitions=5
//                        --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <numeric>

#include "runtime/campaign/campaign.h"
#include "runtime/campaign/campaign_spec.h"
#include "runtime/io/yaml_input.h"
#include "runtime/scenario/scenario.h"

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

double ProcessCpuSeconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Wall-clock seconds to fly `runs` on `jobs` threads; adds the process's CPU seconds to
// *cpu and, on one thread, each run's seconds to *durations.
double Fly(const Campaign& campaign, const std::vector<std::int64_t>& runs, int jobs, double* cpu,
           std::vector<double>* durations = nullptr) {
  const double cpu_start = ProcessCpuSeconds();
  const auto start = std::chrono::steady_clock::now();
  auto last = start;
  FlyRuns(campaign, runs, jobs, [&](const RunOutcome& outcome) {
    benchmark::DoNotOptimize(outcome.record.run);
    const auto now = std::chrono::steady_clock::now();
    if (durations != nullptr) durations->push_back(std::chrono::duration<double>(now - last).count());
    last = now;
  });
  *cpu += ProcessCpuSeconds() - cpu_start;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// CPU seconds the whole machine spent busy (or stolen by the hypervisor) since boot:
// /proc/stat's user, nice, system, irq, softirq and steal, at USER_HZ = 100.
double MachineBusySeconds() {
  std::ifstream in("/proc/stat");
  std::string cpu;
  double user = 0, nice = 0, system = 0, idle = 0, iowait = 0, irq = 0, softirq = 0, steal = 0;
  in >> cpu >> user >> nice >> system >> idle >> iowait >> irq >> softirq >> steal;
  return in ? (user + nice + system + irq + softirq + steal) / 100.0 : 0.0;
}

// The best efficiency two threads can reach on runs of these durations handed out in
// order to whichever thread is free (the last runs may leave one thread idle).
double ScheduleBound(const std::vector<double>& durations) {
  double free_at[2] = {0.0, 0.0}, total = 0.0;
  for (const double d : durations) {
    double& earliest = free_at[0] <= free_at[1] ? free_at[0] : free_at[1];
    earliest += d;
    total += d;
  }
  return total / (2.0 * std::max(free_at[0], free_at[1]));
}

// Each iteration flies the runs kRounds times on one thread and on two, alternately.
// Items are runs (on one and two threads); counters: runs per second on one thread, on
// two, per core on two, and the parallel efficiency rate(2) / (2 rate(1)), each from the
// fastest round (the one least disturbed by other work on a shared machine), and the same
// from the means (`_mean`); schedule_bound, the efficiency that the runs' durations allow
// on two otherwise idle cores (ScheduleBound); share_of_free_cpu, the part of the two
// cores' time not taken by other processes (or the hypervisor) that the two threads used
// (1: they scale with the cores left to them).  cpu_efficiency (CPU seconds per run on one thread over those
// on two) says whether the campaign's own work grows with the threads; load_average is
// the machine's load when measured (above 2 on two cores, the wall-clock numbers measure
// the others' work too).
void BM_CampaignThroughput(benchmark::State& state, const std::string& controller) {
  constexpr int kRounds = 3;
  const std::unique_ptr<Campaign> campaign = RobustnessCampaign(controller);
  std::vector<std::int64_t> runs(kRuns);
  std::iota(runs.begin(), runs.end(), 0);
  double one = 0.0, two = 0.0, cpu_one = 0.0, cpu_two = 0.0;
  double best_one = 1e300, best_two = 1e300, bound = 1.0, free_cpu = 0.0, used_cpu = 0.0;
  for (auto _ : state) {
    for (int round = 0; round < kRounds; ++round) {
      std::vector<double> durations;
      const double t1 = Fly(*campaign, runs, 1, &cpu_one, &durations);
      const double busy_start = MachineBusySeconds(), cpu_start = cpu_two;
      const double t2 = Fly(*campaign, runs, 2, &cpu_two);
      const double others = std::max(0.0, MachineBusySeconds() - busy_start - (cpu_two - cpu_start));
      free_cpu += std::max(1e-9, 2.0 * t2 - others);
      used_cpu += cpu_two - cpu_start;
      bound = ScheduleBound(durations);
      one += t1, two += t2;
      best_one = std::min(best_one, t1), best_two = std::min(best_two, t2);
    }
  }
  double load[1] = {0.0};
  getloadavg(load, 1);
  const double flown = static_cast<double>(state.iterations()) * kRounds * kRuns;
  state.SetItemsProcessed(static_cast<int64_t>(2 * flown));
  state.counters["runs_per_s_1_thread"] = kRuns / best_one;
  state.counters["runs_per_s_2_threads"] = kRuns / best_two;
  state.counters["runs_per_s_per_core_2_threads"] = kRuns / best_two / 2.0;
  state.counters["parallel_efficiency_2_threads"] = best_one / (2.0 * best_two);
  state.counters["parallel_efficiency_2_threads_mean"] = one / (2.0 * two);
  state.counters["cpu_efficiency_2_threads"] = cpu_one / cpu_two;
  state.counters["schedule_bound_2_threads"] = bound;
  state.counters["share_of_free_cpu_2_threads"] = used_cpu / free_cpu;
  state.counters["load_average"] = load[0];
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

namespace heli {
namespace {

// The start-up as FlyRuns does it: the controller too is built with the campaign's cache in
// scope (the gains of the same values read once per campaign), not only the scenario.
void BM_CampaignRunStartupAsFlown(benchmark::State& state) {
  const std::unique_ptr<Campaign> campaign = RobustnessCampaign("backstepping");
  const YamlFileCache::Scope cached(campaign->cache());
  std::int64_t run = 0;
  for (auto _ : state) {
    const Scenario scenario = campaign->LoadRunScenario(run++ % 64);
    benchmark::DoNotOptimize(MakeScenarioController(scenario, "backstepping"));
  }
}
BENCHMARK(BM_CampaignRunStartupAsFlown)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace heli
