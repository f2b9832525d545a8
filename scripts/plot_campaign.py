#!/usr/bin/python3
"""Figures of a heli campaign (docs/campaigns.md) from its runs.csv and summary.json.

    /usr/bin/python3 scripts/plot_campaign.py RESULTS_DIR [--out DIR] [--metric NAME ...]

RESULTS_DIR is what `heli campaign --out` wrote.  Writes PNG files into DIR (default
RESULTS_DIR/figures), each atomically (complete or absent), one set per scenario:

  <scenario>_histograms.png   each metric's distribution per controller (runs that did not
                              diverge), the failure limit dashed
  <scenario>_scatter.png      each metric against its most influential dispersed inputs,
                              failed runs marked with a red x, diverged runs at the top edge
  <scenario>_sensitivity.png  the dispersed inputs ranked by |Spearman rho| with failure and
                              with each metric, per controller

The metrics drawn are the failure criteria's and the position error (or --metric).
"""

import argparse
import csv
import json
import math
import os
import sys
import tempfile

import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = ['tab:blue', 'tab:orange', 'tab:green', 'tab:purple', 'tab:brown', 'tab:pink']
TOP_INPUTS = 3


def read_runs(path):
    """Rows of runs.csv as dictionaries, numbers converted (empty: NaN)."""
    with open(path, encoding='utf-8', newline='') as handle:
        rows = list(csv.DictReader(handle))
    if not rows or 'run' not in rows[0] or 'failed' not in rows[0]:
        sys.exit('%s: not a heli campaign runs table (no run and failed columns)' % path)
    return rows


def number(text):
    try:
        return float(text) if text != '' else math.nan
    except ValueError:
        return math.nan


def save(figure, path):
    """Writes the figure to a temporary file beside `path`, then renames it into place."""
    handle, temporary = tempfile.mkstemp(dir=os.path.dirname(path) or '.', suffix='.png')
    os.close(handle)
    try:
        figure.savefig(temporary, dpi=110)
        os.replace(temporary, path)
    finally:
        if os.path.exists(temporary):
            os.remove(temporary)
    plt.close(figure)


def metrics_to_draw(summary, requested):
    if requested:
        return requested
    names = list(summary['failure_criteria']['limits'].keys())
    for extra in ('max_position_error_m', 'rms_position_error_m'):
        if extra not in names:
            names.append(extra)
    return names[:4]


def histograms(scenario, groups, rows, metrics, limits, out):
    figure, axes = plt.subplots(1, len(metrics), figsize=(4.2 * len(metrics), 3.4), squeeze=False)
    for axis, metric in zip(axes[0], metrics):
        for k, group in enumerate(groups):
            values = [number(r[metric]) for r in rows
                      if r['controller'] == group['controller'] and r['diverged'] == '0']
            values = [v for v in values if not math.isnan(v)]
            if values:
                axis.hist(values, bins=20, alpha=0.55, color=COLOURS[k % len(COLOURS)],
                          label='%s (%d diverged)' % (group['controller'], group['diverged']['count']))
        if metric in limits:
            axis.axvline(limits[metric], color='red', linestyle='--', label='failure limit')
        axis.set_xlabel(metric)
        axis.set_ylabel('runs')
        axis.legend(fontsize=7)
    figure.suptitle('%s: distributions over the runs that did not diverge' % scenario)
    figure.tight_layout()
    save(figure, os.path.join(out, '%s_histograms.png' % scenario))


def scatter(scenario, groups, rows, metrics, out):
    figure, axes = plt.subplots(len(metrics), TOP_INPUTS, figsize=(4.0 * TOP_INPUTS, 3.0 * len(metrics)),
                                squeeze=False)
    for i, metric in enumerate(metrics):
        ranking = []
        for group in groups:
            for entry in group['metrics'].get(metric, {}).get('influence', []):
                if entry['input'] not in ranking:
                    ranking.append(entry['input'])
        for j in range(TOP_INPUTS):
            axis = axes[i][j]
            if j >= len(ranking):
                axis.axis('off')
                continue
            name = ranking[j]
            for k, group in enumerate(groups):
                mine = [r for r in rows if r['controller'] == group['controller']]
                flown = [r for r in mine if r['diverged'] == '0']
                values = [number(r[metric]) for r in flown]
                top = max([v for v in values if not math.isnan(v)] or [1.0])
                colour = COLOURS[k % len(COLOURS)]
                axis.scatter([number(r[name]) for r in flown if r['failed'] == '0'],
                             [number(r[metric]) for r in flown if r['failed'] == '0'], s=9, color=colour,
                             label=group['controller'])
                axis.scatter([number(r[name]) for r in flown if r['failed'] == '1'],
                             [number(r[metric]) for r in flown if r['failed'] == '1'], s=22, marker='x',
                             color='red')
                axis.scatter([number(r[name]) for r in mine if r['diverged'] == '1'],
                             [top * 1.05] * sum(1 for r in mine if r['diverged'] == '1'), s=22, marker='^',
                             color=colour, edgecolors='red')
            axis.set_xlabel(name)
            axis.set_ylabel(metric)
            if i == 0 and j == 0:
                axis.legend(fontsize=7, title='x failed, ^ diverged', title_fontsize=7)
    figure.suptitle('%s: metrics against their most influential inputs' % scenario)
    figure.tight_layout()
    save(figure, os.path.join(out, '%s_scatter.png' % scenario))


def sensitivity(scenario, groups, metrics, out):
    panels = ['failure'] + metrics
    figure, axes = plt.subplots(1, len(panels), figsize=(4.2 * len(panels), 3.8), squeeze=False)
    for axis, panel in zip(axes[0], panels):
        inputs = []
        for group in groups:
            ranking = group['failure_influence'] if panel == 'failure' else \
                group['metrics'].get(panel, {}).get('influence', [])
            for entry in ranking:
                if entry['input'] not in inputs:
                    inputs.append(entry['input'])
        width = 0.8 / max(1, len(groups))
        for k, group in enumerate(groups):
            ranking = group['failure_influence'] if panel == 'failure' else \
                group['metrics'].get(panel, {}).get('influence', [])
            rho = {e['input']: abs(e['spearman']) for e in ranking}
            axis.barh([y + k * width for y in range(len(inputs))], [rho.get(name, 0.0) for name in inputs],
                      height=width, color=COLOURS[k % len(COLOURS)], label=group['controller'])
        axis.set_yticks([y + 0.4 - width / 2 for y in range(len(inputs))])
        axis.set_yticklabels(inputs, fontsize=7)
        axis.invert_yaxis()
        axis.set_xlim(0, 1)
        axis.set_xlabel('|Spearman rho| with %s' % panel)
        axis.legend(fontsize=7)
    figure.suptitle('%s: influence of the dispersed inputs' % scenario)
    figure.tight_layout()
    save(figure, os.path.join(out, '%s_sensitivity.png' % scenario))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('results', help='the results directory of heli campaign')
    parser.add_argument('--out', help='figure directory (default: RESULTS/figures)')
    parser.add_argument('--metric', action='append', help='a metric to draw (repeatable)')
    args = parser.parse_args()
    runs_path = os.path.join(args.results, 'runs.csv')
    summary_path = os.path.join(args.results, 'summary.json')
    if not os.path.exists(runs_path) or not os.path.exists(summary_path):
        sys.exit('%s: no runs.csv and summary.json (is the campaign complete?)' % args.results)
    rows = read_runs(runs_path)
    with open(summary_path, encoding='utf-8') as handle:
        summary = json.load(handle)
    metrics = metrics_to_draw(summary, args.metric)
    for metric in metrics:
        if metric not in rows[0]:
            sys.exit('%s: no metric %s' % (runs_path, metric))
    limits = summary['failure_criteria']['limits']
    out = args.out or os.path.join(args.results, 'figures')
    os.makedirs(out, exist_ok=True)
    scenarios = []
    for group in summary['groups']:
        if group['scenario'] not in scenarios:
            scenarios.append(group['scenario'])
    for scenario in scenarios:
        groups = [g for g in summary['groups'] if g['scenario'] == scenario]
        mine = [r for r in rows if r['scenario'] == scenario]
        histograms(scenario, groups, mine, metrics, limits, out)
        scatter(scenario, groups, mine, metrics, out)
        sensitivity(scenario, groups, metrics, out)


if __name__ == '__main__':
    main()
