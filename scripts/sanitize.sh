#!/usr/bin/env bash
# The sanitizer build and its two checks (docs/testing.md, fuzz/README.md):
#   1. clang++ with AddressSanitizer (and its leak checker) and UndefinedBehaviorSanitizer
#      into build-sanitize/, the test suite without the slow labels (codegen: Python only;
#      bench: speed; install: a downstream CMake project; slow: minutes under ASan);
#   2. each libFuzzer target of fuzz/ for HELI_FUZZ_SECONDS (30) seconds, two at a time,
#      from its committed corpus plus the real logs of ../shared/data (read in place).
# Fails on any test failure, sanitizer report, crash, leak or timeout.  Run after
# scripts/bootstrap.sh (which installs clang and its sanitizer runtimes).
#
#   bash scripts/sanitize.sh                 # what CI runs (.ci/run)
#   HELI_FUZZ_SECONDS=600 HELI_FUZZ_JOBS=1 HELI_FUZZ_WORK=/tmp/f bash scripts/sanitize.sh fuzz ulog
#     (only fuzz, longer, the named targets only, corpora and logs kept in /tmp/f)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
build=${HELI_SANITIZE_BUILD:-build-sanitize}
fuzz_seconds=${HELI_FUZZ_SECONDS:-30}
fuzz_jobs=${HELI_FUZZ_JOBS:-2}
jobs=$(nproc)
steps=${1:-all}  # all | build | test | fuzz [TARGET...]
targets=(parameter_set scenario gains log_mapping csv_log mat_log ulog campaign campaign_manifest frequency_response
  excitation sensors actuators)
if [[ $steps == fuzz && $# -gt 1 ]]; then targets=("${@:2}"); fi

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/fuzz/lsan.supp:print_suppressions=0}

if [[ $steps == all || $steps == build ]]; then
  launcher=()  # the compiler cache, when one is configured (CCACHE_DIR), as the release build's
  [[ -n ${CCACHE_DIR:-} ]] && command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  # Debug: no NDEBUG, so that asserts (Eigen's bounds checks) stay on; HELI_SANITIZE
  # sets -O1 -gline-tables-only.  No benchmarks (speed is measured in the release build), no
  # Python module (an instrumented extension needs the sanitizer runtime preloaded into python3;
  # its tests run in the release build), no firmware image (the cross build has no sanitizer;
  # its QEMU test runs in the release build).  clang for C too: the C interface's test and mixer
  # take the same flags.
  cmake -S . -B "$build" -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Debug \
    -DHELI_SANITIZE=ON -DHELI_FUZZ=ON -DHELI_BUILD_BENCHMARKS=OFF -DHELI_BUILD_PYTHON=OFF -DHELI_FIRMWARE=OFF \
    -DHELI_WARNINGS_AS_ERRORS=ON "${launcher[@]}"
  cmake --build "$build" -j "$jobs"
fi

# Tests of more than 10 s under the sanitizers (measured with ctest -j 2 on the 2-core CI
# machine, 2026-12-18: Ceres fits and Monte Carlo runs are 20-130 times slower than in the
# release build; the identification tests at 100-260 s).  They run in the release build.
# campaign_mpi also reports OpenMPI's own never-freed allocations as leaks.
slow_under_sanitizers=(
  'Backstepping/RobustGainsTest\.KeepsItsMargin/sim1_realistic_model.*'
  'CampaignCliTest\.SameBytesOnOneThreadAndOnTwo'
  'CliSimulationTest\.ExcitedRunLogsTheExcitationAndTheSimLogMappingReadsIt'
  'ControllerTuningTest\.ShortTuningLowersTheCostTiesGroupsAndIgnoresTheThreadCount'
  'FrequencyFitTest\.(NoiseFreeResponsesAreFittedExactly|NumericRouteGivesTheSameFit)'
  'FrequencyFitTest\.(RecoversMettlerParametersAndDelaysFromNoisyResponses|ResidualScaledStdMatchesTheScatterOfTheEstimates)'
  'IdentificationCliTest\.(CheckLogWritesPerChannelScaleBiasAndTimeShift|IdentifyWritesFitJsonParameterFileAndReport)'
  'IdentificationCliTest\.SameInputsGiveTheSameBytes'
  'IdentificationDelayTest\..*' 'IdentificationMettlerTest\..*' 'IdentificationValidationTest\..*'
  'IdentificationSpectralTest\.(CommandLineWritesTheJsonAndTheReport|LinearlyDependentInputsAreReportedNotNaN)'
  'IdentificationSweepTest\..*' 'IdentificationUlogTest\.SampleLogGyroIntegratesToTheAttitude'
  'InsEkfConsistencyTest\.MonteCarloNeesAndNisInsideChiSquareBounds'
  'InsEkfConvergenceTest\.HeadingConvergesFrom30DegreesWithGnssAlone'
  'OscillationTest\.(TheDampingOfANoiseDrivenModeIsMeasured|LightlyDampedModesOscillateAndBroadbandInputsDoNot)'
  'OscillationTest\.TheRobustPidsCyclicSwingIsFlaggedAndFollowingTurbulenceIsNot'
  'SensorsTest\.BiasRandomWalkGrowsAsSquareRootOfTime' 'SimulatorTest\.Rk4MatchesAMuchFinerIntegrationOfSimulationOne'
  'campaign_mpi' 'format_hand_written' 'paper_logs_pinned' 'sim_log_identification'
)
if [[ $steps == all || $steps == test ]]; then
  exclude="^($(IFS='|'; echo "${slow_under_sanitizers[*]}"))\$"
  ctest --test-dir "$build" --output-on-failure -j "$jobs" -LE 'codegen|bench|install|slow' -E "$exclude"
fi

if [[ $steps == all || $steps == fuzz ]]; then
  # HELI_FUZZ_WORK=DIR keeps the corpora, logs and findings there; else a temporary one.
  if [[ -n ${HELI_FUZZ_WORK:-} ]]; then
    work=$HELI_FUZZ_WORK
    mkdir -p "$work"
  else
    work=$(mktemp -d "${TMPDIR:-/tmp}/heli_fuzz_run.XXXXXX")
    trap 'rm -rf "$work"' EXIT
  fi
  shared="$root/../shared/data"
  # Per target: a writable corpus (libFuzzer adds what it finds there), seeded from the
  # committed corpus and the regressions; the real logs are read in place.
  run_target() {
    local target=$1 corpus="$work/$1" extra=()
    mkdir -p "$corpus"
    cp -n "$root/fuzz/corpus/$target/"* "$root/tests/fuzz_regressions/$target/"* "$corpus/"
    case $target in
      csv_log) [ -d "$shared" ] && extra=("$shared/trex550_hover.csv") ;;
      mat_log) [ -d "$shared" ] && extra=("$shared/trex550_hover.mat") ;;
      ulog) [ -d "$shared/px4" ] && extra=("$shared/px4") ;;
    esac
    local seeds=()
    for s in "${extra[@]}"; do
      if [ -d "$s" ]; then seeds+=("$s"); else mkdir -p "$work/$target.shared" && ln -sf "$s" "$work/$target.shared/"; fi
    done
    [ -d "$work/$target.shared" ] && seeds+=("$work/$target.shared")
    # The target's scratch files go under the run's directory: libFuzzer ends a run with
    # _Exit (a timeout, a finding, -max_total_time), past the target's own clean-up.
    mkdir -p "$work/$target.scratch"
    if TMPDIR="$work/$target.scratch" "$build/bin/${target}_fuzz" "$corpus" "${seeds[@]}" -max_total_time="$fuzz_seconds" -timeout=10 \
         -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$work/$target-" > "$work/$target.log" 2>&1; then
      echo "fuzz $target: ok, $(grep -o 'stat::number_of_executed_units: [0-9]*' "$work/$target.log" | awk '{print $2}') executions in ${fuzz_seconds} s"
    else
      echo "fuzz $target: FINDING (log and input below; add the input to tests/fuzz_regressions/$target/)"
      tail -60 "$work/$target.log"
      for a in "$work/$target-"*; do [ -f "$a" ] && { echo "input $a:"; od -c "$a" | head -20; }; done
      return 1
    fi
  }
  export -f run_target
  export root build work shared fuzz_seconds
  printf '%s\n' "${targets[@]}" | xargs -P "$fuzz_jobs" -I{} bash -c 'run_target {}'
fi
