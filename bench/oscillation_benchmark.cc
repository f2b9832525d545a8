// The oscillation figures' cost (runtime/simulation/oscillation.h): the four inputs of a
// 45 s metrics window at 100 Hz (simulation 1's, six windows of 20 s each), what every
// closed-loop run adds to its simulation (BM_ClosedLoopSim).
//
//   build/bin/heli_bench --benchmark_filter=BM_OscillationFigures --benchmark_repetitions=10
//                        --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "runtime/simulation/oscillation.h"

namespace heli {
namespace {

void BM_OscillationFigures(benchmark::State& state) {
  constexpr double kDt = 0.01;
  std::mt19937_64 rng(1);
  std::normal_distribution<double> normal;
  std::vector<double> input(4501);
  for (size_t k = 0; k < input.size(); ++k) input[k] = 0.4 * std::sin(2 * M_PI * 0.37 * k * kDt) + 0.1 * normal(rng);
  for (auto _ : state) {
    for (int i = 0; i < 4; ++i) {
      OscillationDetector detector(kDt);
      for (size_t k = 0; k < input.size(); ++k) detector.Add(k * kDt, input[k]);
      benchmark::DoNotOptimize(detector.Finish().amplitude);
    }
  }
}
BENCHMARK(BM_OscillationFigures)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace heli
