#!/usr/bin/python3
"""Figures from heli flight logs, like Fig. 5 and 6 of Zhou et al. 2017.

    /usr/bin/python3 scripts/plot_flight.py LOG.csv [LOG.csv ...] --out DIR [--prefix NAME]

Each log is one controller's flight (`heli sim --log`); several logs are overlaid, one
colour per log, labelled with the log's controller (and derivative source).  Writes PNG
files into DIR, each atomically (complete or absent):

  <prefix>_tracking.png   north, east, altitude and heading against their references
  <prefix>_attitude.png   roll and pitch
  <prefix>_inputs.png     the four normalised inputs
  <prefix>_errors.png     position and heading errors
  <prefix>_path3d.png     the 3-D path and the reference
  <prefix>_mass.png       true mass and the controllers' estimates (if any logs one)
  <prefix>_adaptation.png adaptive network parameters (if any log has them)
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

COLOURS = ['tab:red', 'tab:green', 'tab:blue', 'tab:orange', 'tab:purple', 'tab:brown']
STYLES = ['-', '-.', '--', ':', '-', '-.']


class Log:
    """One flight log: metadata, column units and the data by column name."""

    def __init__(self, path):
        self.path = path
        self.meta = {}
        header = None
        with open(path, encoding='utf-8') as handle:
            for line_number, line in enumerate(handle, 1):
                line = line.strip()
                if not line:
                    continue
                if line.startswith('#'):
                    if ':' in line:
                        key, value = line[1:].split(':', 1)
                        self.meta[key.strip()] = value.strip()
                    continue
                header = line.split(',')
                break
        if header is None:
            sys.exit('%s: no header line' % path)
        self.names, self.units = [], {}
        for field in header:
            name, _, unit = field.partition('[')
            self.names.append(name)
            self.units[name] = unit.rstrip(']')
        data = np.genfromtxt(path, delimiter=',', comments='#', skip_header=0)
        data = np.atleast_2d(data)
        if data.shape[1] != len(self.names):
            sys.exit('%s: %d columns in the data, %d in the header' % (path, data.shape[1], len(self.names)))
        data = data[~np.isnan(data).all(axis=1)]  # the header row reads as NaN
        self.data = {name: data[:, i] for i, name in enumerate(self.names)}
        controller = self.meta.get('controller', os.path.basename(path))
        derivatives = self.meta.get('derivatives', '')
        self.label = controller + (' (%s)' % derivatives if controller.startswith('backstepping') else '')

    def has(self, name):
        return name in self.data

    def __getitem__(self, name):
        return self.data[name]


def save(fig, path):
    """Saves a figure atomically."""
    directory = os.path.dirname(path) or '.'
    fd, tmp = tempfile.mkstemp(dir=directory, prefix='.tmp-', suffix='.png')
    os.close(fd)
    try:
        fig.savefig(tmp, dpi=110)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    plt.close(fig)


def finish_stacked(fig, axes, ylabels, title, path):
    """Labels, grid and legend of a column of time plots; saves the figure."""
    for ax, label in zip(axes, ylabels):
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc='best', fontsize=8)
    axes[-1].set_xlabel('time [s]')
    fig.suptitle(title)
    fig.tight_layout()
    save(fig, path)


def plot_tracking(logs, path, title):
    fig, axes = plt.subplots(4, 1, figsize=(9, 10), sharex=True)
    first = logs[0]
    t = first['time']
    axes[0].plot(t, first['ref_north'], 'k--', lw=1.2, label='reference')
    axes[1].plot(t, first['ref_east'], 'k--', lw=1.2)
    axes[2].plot(t, -first['ref_down'], 'k--', lw=1.2)
    axes[3].plot(t, first['ref_yaw'], 'k--', lw=1.2)
    for k, log in enumerate(logs):
        c, s = COLOURS[k % len(COLOURS)], STYLES[k % len(STYLES)]
        axes[0].plot(log['time'], log['north'], color=c, ls=s, label=log.label)
        axes[1].plot(log['time'], log['east'], color=c, ls=s)
        axes[2].plot(log['time'], -log['down'], color=c, ls=s)
        # Heading: the reference is unwrapped; show the vehicle's heading on the same branch.
        psi = log['ref_yaw'] + log['yaw_error']
        axes[3].plot(log['time'], psi, color=c, ls=s)
    finish_stacked(fig, axes, ['north x [m]', 'east y [m]', 'altitude -z [m]', 'heading psi [rad]'], title, path)


def plot_series(logs, path, title, channels, ylabels, scale=None):
    fig, axes = plt.subplots(len(channels), 1, figsize=(9, 2.3 * len(channels) + 0.8), sharex=True)
    axes = np.atleast_1d(axes)
    for k, log in enumerate(logs):
        c, s = COLOURS[k % len(COLOURS)], STYLES[k % len(STYLES)]
        for ax, channel in zip(axes, channels):
            if log.has(channel):
                values = log[channel] * (scale or 1.0)
                ax.plot(log['time'], values, color=c, ls=s, label=log.label)
    finish_stacked(fig, axes, ylabels, title, path)


def plot_path3d(logs, path, title):
    fig = plt.figure(figsize=(8, 7))
    ax = fig.add_subplot(111, projection='3d')
    first = logs[0]
    ax.plot(first['ref_north'], first['ref_east'], -first['ref_down'], 'k--', lw=1.2, label='reference')
    for k, log in enumerate(logs):
        ax.plot(log['north'], log['east'], -log['down'], color=COLOURS[k % len(COLOURS)],
                ls=STYLES[k % len(STYLES)], label=log.label)
    ax.set_xlabel('north x [m]')
    ax.set_ylabel('east y [m]')
    ax.set_zlabel('altitude -z [m]')
    ax.legend(loc='best', fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    save(fig, path)


def plot_mass(logs, path, title):
    fig, ax = plt.subplots(figsize=(9, 4))
    first = logs[0]
    ax.plot(first['time'], first['mass'], 'k--', lw=1.2, label='true mass')
    for k, log in enumerate(logs):
        if log.has('mass_estimate'):
            ax.plot(log['time'], log['mass_estimate'], color=COLOURS[k % len(COLOURS)],
                    ls=STYLES[k % len(STYLES)], label=log.label + ' estimate')
    ax.set_ylabel('mass [kg]')
    ax.set_xlabel('time [s]')
    ax.grid(True, alpha=0.3)
    ax.legend(loc='best', fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    save(fig, path)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('logs', nargs='+', help='heli flight logs (CSV)')
    parser.add_argument('--out', required=True, help='output directory (created if missing)')
    parser.add_argument('--prefix', help='file-name prefix (default: the scenario name)')
    args = parser.parse_args()

    logs = [Log(p) for p in args.logs]
    for log in logs:
        for needed in ('time', 'north', 'ref_north', 'yaw_error', 'delta_lat'):
            if not log.has(needed):
                sys.exit('%s: not a heli flight log (no column %s)' % (log.path, needed))
    scenario = logs[0].meta.get('scenario', 'flight')
    prefix = args.prefix or scenario
    os.makedirs(args.out, exist_ok=True)
    out = lambda name: os.path.join(args.out, '%s_%s.png' % (prefix, name))  # noqa: E731
    written = []

    plot_tracking(logs, out('tracking'), '%s: position and heading tracking' % scenario)
    written.append(out('tracking'))
    plot_series(logs, out('attitude'), '%s: roll and pitch' % scenario, ['roll', 'pitch'],
                ['roll phi [deg]', 'pitch theta [deg]'], scale=180.0 / math.pi)
    written.append(out('attitude'))
    plot_series(logs, out('inputs'), '%s: inputs (normalised)' % scenario,
                ['delta_lat', 'delta_lon', 'delta_col', 'delta_ped'],
                ['delta_lat', 'delta_lon', 'delta_col', 'delta_ped'])
    written.append(out('inputs'))
    plot_series(logs, out('errors'), '%s: tracking errors' % scenario, ['position_error', 'altitude_error', 'yaw_error'],
                ['|P - P_ref| [m]', 'z - z_ref [m]', 'psi error [rad]'])
    written.append(out('errors'))
    plot_path3d(logs, out('path3d'), '%s: 3-D path' % scenario)
    written.append(out('path3d'))
    if any(log.has('mass_estimate') for log in logs):
        plot_mass(logs, out('mass'), '%s: mass and its estimate' % scenario)
        written.append(out('mass'))
    adaptive = [name for name in ('gamma_hat_1', 'gamma_hat_2', 'gamma_hat_3', 'gamma_hat_4')
                if any(log.has(name) for log in logs)]
    if adaptive:
        plot_series(logs, out('adaptation'), '%s: adaptive parameters' % scenario, adaptive,
                    ['Gamma_hat_%s' % name[-1] for name in adaptive])
        written.append(out('adaptation'))
    for path in written:
        print('wrote %s' % path)


if __name__ == '__main__':
    main()
