#!/usr/bin/python3
"""Figures of the virtual-control derivative study (`heli derivatives`).

    /usr/bin/python3 scripts/plot_derivatives.py SUMMARY.json SERIES.csv --out DIR [--prefix NAME]

Writes, atomically:
  <prefix>_derivatives_time.png   exact, command-filter and analytic derivative of each
                                  virtual control against time (the run flown with the filter)
  <prefix>_derivatives_sweep.png  relative error of the filter estimate against the filters'
                                  natural-frequency scale, with the analytic error as a line
"""

import argparse
import json
import os
import sys

import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_flight import save  # noqa: E402

NAMES = ['alpha_v_north', 'alpha_v_east', 'alpha_r_p', 'alpha_r_q', 'alpha_psi']
UNITS = ['1/s', '1/s', 'rad/s^2', 'rad/s^2', 'rad/s^2']


def read_series(path):
    with open(path, encoding='utf-8') as handle:
        header = None
        for line in handle:
            if not line.startswith('#'):
                header = [f.split('[')[0] for f in line.strip().split(',')]
                break
    if header is None:
        sys.exit('%s: no header' % path)
    data = np.atleast_2d(np.genfromtxt(path, delimiter=',', comments='#'))
    data = data[~np.isnan(data).all(axis=1)]
    return {name: data[:, i] for i, name in enumerate(header)}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('summary')
    parser.add_argument('series')
    parser.add_argument('--out', required=True)
    parser.add_argument('--prefix')
    args = parser.parse_args()
    with open(args.summary, encoding='utf-8') as handle:
        summary = json.load(handle)
    series = read_series(args.series)
    prefix = args.prefix or summary['scenario']
    os.makedirs(args.out, exist_ok=True)

    fig, axes = plt.subplots(len(NAMES), 1, figsize=(10, 11), sharex=True)
    t = series['time']
    for ax, name, unit in zip(axes, NAMES, UNITS):
        ax.plot(t, series['filter_run_%s_exact' % name], 'k-', lw=1.4, label='exact')
        ax.plot(t, series['filter_run_%s_filter' % name], 'tab:red', lw=0.9, label='command filter')
        ax.plot(t, series['filter_run_%s_analytic' % name], 'tab:blue', lw=0.9, ls='--', label='analytic')
        ax.plot(t, series['filter_run_%s_model' % name], 'tab:green', lw=0.9, ls=':', label='full model')
        ax.set_ylabel('d %s / dt\n[%s]' % (name, unit), fontsize=8)
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc='best', fontsize=8)
    axes[-1].set_xlabel('time [s]')
    fig.suptitle('%s: virtual-control derivatives (flown with the command filter)' % summary['scenario'])
    fig.tight_layout()
    time_path = os.path.join(args.out, '%s_derivatives_time.png' % prefix)
    save(fig, time_path)

    fig, ax = plt.subplots(figsize=(8, 5))
    scales = [run['filter_frequency_scale'] for run in summary['frequency_sweep']]
    for k, name in enumerate(NAMES):
        colour = 'C%d' % k
        errors = [run['derivative_errors'][name]['filter']['relative'] for run in summary['frequency_sweep']]
        ax.loglog(scales, errors, 'o-', color=colour, label='%s filter' % name)
        ax.axhline(summary['filter_run']['derivative_errors'][name]['analytic']['relative'], color=colour, ls='--', lw=0.8)
        ax.axhline(summary['filter_run']['derivative_errors'][name]['model']['relative'], color=colour, ls=':', lw=0.8)
    ax.set_xlabel('scale on the filters\' natural frequencies')
    ax.set_ylabel('relative rms error (dashed: analytic, dotted: full model)')
    ax.grid(True, which='both', alpha=0.3)
    ax.legend(fontsize=7)
    fig.suptitle('%s: derivative error against filter bandwidth' % summary['scenario'])
    fig.tight_layout()
    sweep_path = os.path.join(args.out, '%s_derivatives_sweep.png' % prefix)
    save(fig, sweep_path)
    print('wrote %s\nwrote %s' % (time_path, sweep_path))


if __name__ == '__main__':
    main()
