#!/usr/bin/python3
"""The replayed EKF's attitude against the log's own estimate (docs/flight.md, "Replay").

    /usr/bin/python3 scripts/plot_replay_attitude.py REPLAY.csv --out FIGURE.png [--after S]

REPLAY.csv is `heli replay --out` of a log whose mapping reads the log's attitude (roll,
pitch, yaw: columns log_roll, log_pitch, log_yaw beside est_roll, est_pitch, est_yaw).
Draws both attitudes and their difference (wrapped to +-180 deg), with the RMS and the
maximum of the difference from --after seconds on (the initial alignment) in the title
of each panel; prints them.  Writes the figure atomically (complete or absent).
"""

import argparse
import math
import os
import sys
import tempfile

import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read(path):
    names = None
    rows = []
    with open(path, encoding='utf-8') as handle:
        for line in handle:
            line = line.strip()
            if not line or line.startswith('#'):
                continue
            if names is None:
                names = [field.partition('[')[0] for field in line.split(',')]
                continue
            rows.append([float(v) for v in line.split(',')])
    if names is None or not rows:
        sys.exit('%s: no data' % path)
    data = np.array(rows)
    return {name: data[:, i] for i, name in enumerate(names)}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('replay')
    parser.add_argument('--out', required=True)
    parser.add_argument('--after', type=float, default=0.0, help='start of the statistics [s]')
    args = parser.parse_args()
    log = read(args.replay)
    for name in ('est_roll', 'log_roll'):
        if name not in log:
            sys.exit('%s: no column %s (a mapping that reads the log\'s roll, pitch, yaw)' % (args.replay, name))
    t = log['time']
    window = t >= args.after
    figure, axes = plt.subplots(3, 2, figsize=(11, 8), sharex=True)
    for row, angle in enumerate(('roll', 'pitch', 'yaw')):
        estimate, reference = np.degrees(log['est_' + angle]), np.degrees(log['log_' + angle])
        difference = (estimate - reference + 180.0) % 360.0 - 180.0
        rms = math.sqrt(float(np.mean(difference[window] ** 2)))
        peak = float(np.max(np.abs(difference[window])))
        print('%s: RMS %.2f deg, max %.2f deg (t >= %g s)' % (angle, rms, peak, args.after))
        axes[row, 0].plot(t, reference, color='tab:blue', label='PX4 (vehicle_attitude)')
        axes[row, 0].plot(t, estimate, color='tab:red', linestyle='--', label='replayed EKF')
        axes[row, 0].set_ylabel('%s [deg]' % angle)
        axes[row, 1].plot(t, difference, color='tab:red')
        axes[row, 1].axvline(args.after, color='grey', linewidth=0.8)
        axes[row, 1].set_ylabel('difference [deg]')
        axes[row, 1].set_title('RMS %.2f deg, max %.2f deg after %g s' % (rms, peak, args.after), fontsize=9)
    axes[0, 0].legend(fontsize=8)
    axes[2, 0].set_xlabel('time [s]')
    axes[2, 1].set_xlabel('time [s]')
    figure.tight_layout()
    directory = os.path.dirname(os.path.abspath(args.out))
    handle, temporary = tempfile.mkstemp(suffix='.png', dir=directory)
    os.close(handle)
    try:
        figure.savefig(temporary, dpi=90)
        os.chmod(temporary, 0o644)
        os.replace(temporary, args.out)
    finally:
        if os.path.exists(temporary):
            os.remove(temporary)


if __name__ == '__main__':
    main()
