#!/usr/bin/env bash
# The replay trace is deterministic: generating it again gives the build's file byte for
# byte.  Usage: trace_reproducible_test.sh GENERATOR BUILD_TRACE SCENARIO [ARGUMENTS...]
set -euo pipefail
generator=$1 built=$2 scenario=$3
shift 3
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$generator" "$scenario" "$dir/trace.c" "$@"
cmp "$built" "$dir/trace.c"
echo "trace reproduced byte for byte ($(wc -c < "$built") bytes)"
