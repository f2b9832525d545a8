#!/usr/bin/env bash
# The firmware image's tests (firmware/CMakeLists.txt, docs/flight.md "The firmware image").
#   firmware_test.sh replay QEMU IMAGE HOST_REPLAY
#     runs the image under QEMU (mps2-an500, Cortex-M7, semihosting on stderr, -icount shift=0: one
#     instruction per virtual nanosecond) and the host's replay of the same trace, and
#     compares their outputs (compare_replay.py); prints the instruction counts.
#   firmware_test.sh budgets SIZE IMAGE
#     flash <= 256 KiB, static RAM (data, bss, stack) <= 64 KiB, no heap section.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
mode=$1
shift
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
case "$mode" in
  replay)
    qemu=$1 image=$2 host=$3
    status=0
    timeout 120 "$qemu" -M mps2-an500 -cpu cortex-m7 -semihosting -nographic \
      -icount shift=0 -kernel "$image" > "$dir/firmware.txt" 2>&1 || status=$?
    if [ "$status" -ne 0 ] || ! grep -q '^HELI_FIRMWARE_DONE$' "$dir/firmware.txt"; then
      echo "the firmware image failed under QEMU (exit status $status):" >&2
      tail -n 20 "$dir/firmware.txt" >&2
      exit 1
    fi
    "$host" > "$dir/host.txt"
    /usr/bin/python3 "$here/compare_replay.py" "$dir/firmware.txt" "$dir/host.txt"
    ;;
  budgets)
    size=$1 image=$2
    "$size" -A "$image" > "$dir/sections.txt"
    /usr/bin/python3 - "$dir/sections.txt" <<'PY'
import sys
sizes = {}
for line in open(sys.argv[1]):
    parts = line.split()
    if len(parts) >= 2 and parts[0].startswith('.') and parts[1].isdigit():
        sizes[parts[0]] = int(parts[1])
flash_sections = ['.isr_vector', '.text', '.ARM.extab', '.ARM.exidx', '.data']
ram_sections = ['.data', '.bss', '.stack']
flash = sum(sizes.get(s, 0) for s in flash_sections)
ram = sum(sizes.get(s, 0) for s in ram_sections)
heap = sum(v for k, v in sizes.items() if 'heap' in k)
print('sections: ' + ', '.join('%s %d' % kv for kv in sorted(sizes.items()) if not kv[0].startswith('.debug')))
print('flash %d B (%.1f KiB, budget 256 KiB); static RAM %d B (%.1f KiB: data %d, bss %d, stack %d; budget 64 KiB); '
      'heap %d B; trace %d B (its own region)' % (flash, flash / 1024, ram, ram / 1024, sizes.get('.data', 0),
                                                   sizes.get('.bss', 0), sizes.get('.stack', 0), heap,
                                                   sizes.get('.heli_trace', 0)))
failures = []
if flash > 256 * 1024: failures.append('flash over 256 KiB')
if ram > 64 * 1024: failures.append('static RAM over 64 KiB')
if heap != 0: failures.append('a heap section')
if failures:
    sys.exit('over budget: ' + ', '.join(failures))
PY
    ;;
  *)
    echo "usage: $0 replay QEMU IMAGE HOST_REPLAY | budgets SIZE IMAGE" >&2
    exit 2
    ;;
esac
