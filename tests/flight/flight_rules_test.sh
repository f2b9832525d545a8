#!/usr/bin/env bash
# The flight library's rules that its compiler flags do not hold (docs/flight.md): no
# iostream, files, strings, containers that allocate, threads, YAML, or runtime/,
# identification/ and apps/ headers; no `new`, malloc or std::function.  (Exceptions and
# RTTI: the target is compiled with -fno-exceptions -fno-rtti; heap allocation after
# initialisation: tests/flight/flight_allocation_test.cc.)
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"
forbidden_includes='<(iostream|ostream|istream|fstream|sstream|iomanip|cstdio|stdio\.h|filesystem|thread|mutex|condition_variable|future|atomic|string|vector|map|unordered_map|set|list|deque|memory|functional|regex|chrono|random|exception|stdexcept|typeinfo|variant|any)>|"(runtime|identification|apps)/|yaml'
# The library's own files (flight/c_api/, the C interface, may allocate in its host-only
# heli_flight_create; HELI_FLIGHT_NO_HEAP removes it on a flight computer).
files=(flight/*.h flight/*.cc flight/control/*.h flight/control/*.cc flight/estimation/*.h flight/estimation/*.cc)
status=0
if grep -nE "^\s*#\s*include\s*($forbidden_includes)" "${files[@]}"; then
  echo "flight/: a header the flight library must not include (above)"
  status=1
fi
if grep -nE '(\bnew\s+[A-Za-z_:<>]+\s*[\(\[{;]|\bmalloc\s*\(|\bcalloc\s*\(|\brealloc\s*\(|std::function|std::string|std::vector)' \
    "${files[@]}" | grep -v '^\S*:\s*//' | grep -vE '//.*(new|malloc|string|vector)'; then
  echo "flight/: an allocation or an allocating type (above)"
  status=1
fi
if ! grep -q -- '-fno-exceptions -fno-rtti' flight/CMakeLists.txt; then
  echo "flight/CMakeLists.txt: heli_flight is not compiled with -fno-exceptions -fno-rtti"
  status=1
fi
[ "$status" -eq 0 ] && echo "flight/: ${#files[@]} files keep the flight library's rules"
exit "$status"
