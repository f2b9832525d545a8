# Google Benchmark binary: speed is measured here, side by side in one run, never in
# timed tests.  Run, for example:
#   build/bin/heli_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
find_package(benchmark REQUIRED)
add_executable(heli_bench
  campaign_benchmark.cc
  closed_loop_benchmark.cc
  controller_benchmark.cc
  estimator_benchmark.cc
  identification_benchmark.cc
  model_jacobian_benchmark.cc
  oscillation_benchmark.cc
  spectral_benchmark.cc)
target_compile_definitions(heli_bench PRIVATE HELI_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HELI_MAPPINGS_DIR="${PROJECT_SOURCE_DIR}/identification/mappings")
target_link_libraries(heli_bench PRIVATE heli_runtime heli_campaign heli_identification benchmark::benchmark_main)
heli_warnings(heli_bench)

# The benchmarks run (briefly) in the test suite so that they keep working; their times
# are not checked there.
add_test(NAME bench_smoke COMMAND heli_bench --benchmark_min_time=0.001)
set_tests_properties(bench_smoke PROPERTIES LABELS bench TIMEOUT 600
  FAIL_REGULAR_EXPRESSION "ERROR OCCURRED")
