#!/usr/bin/env bash
# The installed package works for a project outside this repository: `cmake --install`
# the build into a temporary prefix, configure, build and run tests/downstream/ against
# it with find_package(heli).  Then configure the project itself with the tests and
# benchmarks off and GoogleTest and Google Benchmark hidden: neither may be required.
#
#   tests/downstream_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build="$1"
source="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
test -f "$work/prefix/include/heli/runtime/simulation/simulator.h"
# Only what a user needs is installed: the private helpers stay in the build.
for private in runtime/common/text.h runtime/common/parallel_for.h runtime/tuning/nelder_mead.h \
               runtime/io/yaml_input.h identification/time_domain/fit_data.h; do
  if test -e "$work/prefix/include/heli/$private"; then echo "private header installed: $private"; exit 1; fi
done
headers=$(cd "$work/prefix/include/heli" && find . -name '*.h' | sed 's|^\./||' | sort | tr '\n' ';')
test -f "$work/prefix/include/heli/generated/helicopter/dynamics.h"
test -f "$work/prefix/share/heli/params/zhou2017_reconstructed.yaml"
test -x "$work/prefix/bin/heli"
generator=()
command -v ninja > /dev/null && generator=(-G Ninja)
cmake -S "$source/tests/downstream" -B "$work/downstream" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" "-DHELI_INSTALLED_HEADERS=$headers" > "$work/configure.log" ||
  { cat "$work/configure.log"; exit 1; }
cmake --build "$work/downstream" > "$work/build.log" 2>&1 || { cat "$work/build.log"; exit 1; }
# The data of the installed package, not of this checkout.
HELI_DATA_DIR="$work/prefix/share/heli" "$work/downstream/hover_check" "$work"
# The installed command line runs from its installed data too.
HELI_DATA_DIR="$work/prefix/share/heli" "$work/prefix/bin/heli" trim > /dev/null

cmake -S "$source" -B "$work/no_tests" "${generator[@]}" -DHELI_BUILD_TESTS=OFF -DHELI_BUILD_BENCHMARKS=OFF \
  -DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON -DCMAKE_DISABLE_FIND_PACKAGE_benchmark=ON > "$work/no_tests.log" 2>&1 ||
  { cat "$work/no_tests.log"; exit 1; }
echo "downstream project built and ran against the installed package"
