#!/usr/bin/env bash
# Where the firmware's instructions go: a sampling profile of the image built with
# HELI_FIRMWARE_PROFILE=ON (SysTick prints the interrupted PC every 97 ticks, about 3900
# instructions under -icount shift=0), attributed to functions by the image's symbols,
# per controller config of the replay.
#   cmake -S firmware/cross -B build-fw-profile -G Ninja -DHELI_FIRMWARE_PROFILE=ON \
#     -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/arm-cortex-m7.cmake -DHELI_SOURCE_DIR=$PWD \
#     -DHELI_TRACE_SOURCE=build/firmware/heli_trace.c && ninja -C build-fw-profile
#   bash firmware/profile.sh build-fw-profile/heli_firmware.elf [TOP]
set -euo pipefail
image=$1 top=${2:-12}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
timeout 600 qemu-system-arm -M mps2-an500 -cpu cortex-m7 -semihosting -nographic -icount shift=0 \
  -kernel "$image" > "$dir/samples.txt" 2>&1 || true
arm-none-eabi-nm -n -C --defined-only "$image" | grep -i ' [tw] ' > "$dir/symbols.txt"
/usr/bin/python3 - "$dir/samples.txt" "$dir/symbols.txt" "$top" <<'PY'
import bisect, collections, sys
symbols = []
for line in open(sys.argv[2]):
    address, _, name = line.rstrip('\n').split(' ', 2)
    symbols.append((int(address, 16) & ~1, name))
starts = [a for a, _ in symbols]
config, counts = 'start', collections.OrderedDict()
for line in open(sys.argv[1]):
    fields = line.split()
    if fields and fields[0] == 'config':
        config = fields[2]
    elif fields and fields[0] == 'pc':
        pc = int(fields[1], 16) & ~1
        i = bisect.bisect_right(starts, pc) - 1
        name = symbols[i][1] if i >= 0 else '?'
        counts.setdefault(config, collections.Counter())[name] += 1
for config, c in counts.items():
    total = sum(c.values())
    print('%s: %d samples' % (config, total))
    for name, n in c.most_common(int(sys.argv[3])):
        print('  %5.1f %%  %s' % (100.0 * n / total, name[:150]))
PY
