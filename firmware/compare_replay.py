#!/usr/bin/python3
"""Compares the firmware's replay under QEMU with the host's (firmware/firmware_test.sh).

Both run the same trace through the same adapter in IEEE single precision with no
fused multiply-add contraction and no vectorisation, so their arithmetic agrees bit for
bit; what differs is the C library: newlib's sinf, cosf, atan2f, expf ... against glibc's,
a unit in the last place apart on some arguments.  Such a difference then travels through
the filter and the controllers' internal states, which are stable: it stays of the order
of float rounding times the loop's gain.  The test holds every output to
  |firmware - host| <= TOLERANCE * scale,   scale = max over the trace of |host| (>= FLOOR)
per channel and config: 1e-5 of the channel's largest value, about 80 float ulps of it:
20 times the largest difference measured over the 3 s trace (5.6e-7, the full-weight
networks' cyclic), far below any real error (a wrong sign, gain or operation order shows
at once as a difference of order 1e-2 or more).  The status
codes and health flags must agree exactly.  Prints the largest difference seen and the
instruction counts of the firmware's timing lines (SysTick ticks at 40 instructions each,
checked by the calibration line).
"""
import struct
import sys

TOLERANCE = 1e-5
FLOOR = 1e-3
CHANNELS = (['cmd_lat', 'cmd_lon', 'cmd_col', 'cmd_ped'] + ['pos_n', 'pos_e', 'pos_d'] +
            ['vel_n', 'vel_e', 'vel_d'] + ['roll', 'pitch', 'yaw'])


def read(path):
    steps, timing, names, other = {}, [], {}, {}
    for line in open(path):
        fields = line.split()
        if not fields:
            continue
        if fields[0] == 's':
            config, tick, status, health = (int(f) for f in fields[1:5])
            values = [struct.unpack('>f', bytes.fromhex(h))[0] for h in fields[5:]]
            steps[(config, tick)] = (status, health, values)
        elif fields[0] == 'config':
            names[int(fields[1])] = fields[2]
        elif fields[0] == 'timing':
            timing.append((fields[1], fields[2], int(fields[3]), int(fields[4]), int(fields[5])))
        elif fields[0] in ('calibration', 'stack'):
            other[fields[0]] = int(fields[1])
    return steps, timing, names, other


def main():
    firmware, timing, names, other = read(sys.argv[1])
    host, _, _, _ = read(sys.argv[2])
    failures = []
    if set(firmware) != set(host) or not host:
        failures.append('the replays have different steps (%d on the firmware, %d on the host)' %
                        (len(firmware), len(host)))
    keys = sorted(set(firmware) & set(host))
    scale = {}
    for (config, _), (_, _, values) in host.items():
        for i, v in enumerate(values):
            scale[(config, i)] = max(scale.get((config, i), FLOOR), abs(v))
    equal = total = 0
    worst = {}
    for key in keys:
        fs, fh, fv = firmware[key]
        hs, hh, hv = host[key]
        if (fs, fh) != (hs, hh):
            failures.append('config %d tick %d: status/health %d/%d on the firmware, %d/%d on the host' %
                            (key[0], key[1], fs, fh, hs, hh))
        for i, (a, b) in enumerate(zip(fv, hv)):
            total += 1
            if struct.pack('>f', a) == struct.pack('>f', b):
                equal += 1
            difference = abs(a - b) / scale[(key[0], i)]
            if not difference <= TOLERANCE:
                failures.append('config %d tick %d %s: firmware %.9g host %.9g' % (key[0], key[1], CHANNELS[i], a, b))
            name = names.get(key[0], str(key[0]))
            if difference > worst.get((name, CHANNELS[i]), (-1, 0))[0]:
                worst[(name, CHANNELS[i])] = (difference, key[1])
    print('%d of %d outputs bit for bit equal (%.2f %%)' % (equal, total, 100.0 * equal / max(total, 1)))
    first = min((k for k in keys if firmware[k][2] != host[k][2]), default=None)
    if first is not None:
        print('first difference: config %s tick %d' % (names.get(first[0], first[0]), first[1]))
    for name in sorted({n for n, _ in worst}):
        items = sorted(((c, d) for (n, c), d in worst.items() if n == name), key=lambda x: -x[1][0])
        print('max |difference| / scale, %s: %s' % (name, ', '.join('%s %.2e (tick %d)' % (c, d[0], d[1])
                                                                   for c, d in items[:4])))
    calibration = other.get('calibration', 0)
    per_tick = 100000.0 / calibration if calibration else 0.0
    print('calibration: %d SysTick ticks for 100000 instructions (%.2f instructions per tick)' % (calibration, per_tick))
    print('stack high-water mark: %d bytes' % other.get('stack', 0))
    print('%-44s %-28s %6s %12s %12s' % ('config', 'phase', 'count', 'mean instr', 'max instr'))
    for config, phase, count, total_ticks, max_ticks in timing:
        if count == 0:
            continue
        mean = total_ticks * per_tick / count
        print('%-44s %-28s %6d %12.0f %12.0f' % (config, phase, count, mean, max_ticks * per_tick))
    if failures:
        print('%d differences beyond the tolerance, the first:' % len(failures), file=sys.stderr)
        for f in failures[:20]:
            print('  ' + f, file=sys.stderr)
        sys.exit(1)


if __name__ == '__main__':
    main()
