"""Flights, the derivative study, trims and campaigns: the Python side of heli._heli."""

import json
import os
import tempfile
import warnings

import numpy as np

from heli import _heli
from heli._tables import Result, Table


class DivergenceWarning(UserWarning):
    """A flight diverged: its log and summary stop at the divergence (Flight.check() raises)."""


class Flight:
    """One flight of a scenario (heli.fly).

    summary: the dict `heli sim --summary` writes (docs/cli.md); log: the flight log as a
    heli.Table (the columns of `heli sim --log`, units in log.units, the log's metadata
    lines in log.meta), or None when flown without; scenario: the heli.Scenario flown;
    controller: its name.  A diverged flight warns (DivergenceWarning) and check() raises
    heli.NumericalError with the command line's message.
    """

    def __init__(self, scenario, summary, log, controller):
        self.scenario = scenario
        self.summary = summary
        self.log = log
        self.controller = controller

    @property
    def diverged(self):
        return self.summary["diverged"]

    def check(self):
        """Raises heli.NumericalError if the flight diverged (`heli sim` exits 3), else returns self."""
        if self.diverged:
            raise _heli.NumericalError(_divergence_message(self.summary))
        return self

    def __repr__(self):
        s = self.summary
        flags = []
        if s["diverged"]:
            flags.append("DIVERGED at %.2f s: %s" % (s["divergence_time_s"], s["divergence_cause"]))
        if s["oscillating"]:
            flags.append("OSCILLATION on " + ", ".join(s["oscillating_inputs"]))
        if s["saturated_fraction"] > 0:
            flags.append("saturated %.1f %% of samples" % (100 * s["saturated_fraction"]))
        return ("<heli.Flight %s with %s: %.2f s, position error rms %.4f m, max %.4f m; yaw rms %.4f rad%s>" %
                (s["scenario"], s["controller"], s["simulated_s"], s["rms_position_error_m"],
                 s["max_position_error_m"], s["rms_yaw_error_rad"], "; " + "; ".join(flags) if flags else ""))


def _divergence_message(summary):
    # As `heli sim` says it (apps/heli/simulation/sim_command.cc), std::to_string's 6 decimals.
    return "simulation diverged at t = %.6f s: %s" % (summary["divergence_time_s"], summary["divergence_cause"])


def _scenario(scenario, set=None, params=None):
    if isinstance(scenario, _heli.Scenario):
        if set or params is not None:
            raise TypeError("set and params apply when the scenario is given as a file")
        return scenario
    return _heli.Scenario(os.fspath(scenario), set=set, params=params)


def fly(scenario, controller=None, set=None, params=None, log=True, log_file=None, summary_file=None):
    """Flies a scenario as `heli sim SCENARIO --controller NAME --params SET --set KEY=VALUE ...` does.

    scenario: a scenario file or a heli.Scenario; controller: any of heli.controllers()
    (default: the scenario's); set: overrides ['KEY=VALUE', ...] or {'KEY': value}; params:
    the plant's parameter set (a shipped name, a file or a heli.ParameterSet read from one);
    log: keep the flight log; log_file, summary_file: also write them as `heli sim --log
    FILE --summary FILE` does (the CSV identification reads, the JSON).  The GIL is released
    while flying.  Returns a heli.Flight.
    """
    scenario = _scenario(scenario, set, params)
    summary, columns, metadata, name = scenario._fly(controller or "", log, os.fspath(log_file or ""),
                                                     os.fspath(summary_file or ""))
    table = Table._from_columns(columns, dict(metadata)) if columns is not None else None
    flight = Flight(scenario, summary, table, name)
    if flight.diverged:
        warnings.warn(_divergence_message(summary), DivergenceWarning, stacklevel=2)
    return flight


def derivative_study(scenario, controller="backstepping", frequency_scales=(0.25, 0.5, 1.0, 2.0), series=False,
                     set=None):
    """`heli derivatives`: the command filter's, the analytic and the full-model virtual-control
    derivatives against the exact ones along the trajectory, flown with each source and over a
    sweep of filter natural frequencies.  Returns a heli.Result: the dict of `--summary`, and
    with series=True .series, a heli.Table of the time series (`--series`)."""
    scenario = _scenario(scenario, set)
    summary, columns = scenario._derivative_study(controller, list(frequency_scales), series)
    return Result(summary, series=Table._from_columns(columns) if columns is not None else None)


def trim(model, velocity=(0.0, 0.0, 0.0), yaw=0.0, wind=None):
    """`heli trim --velocity VN VE VD --yaw RAD --json` of a heli.Model, with its arrays.

    Returns a heli.Result: the dict of `heli trim --json`, and .state (17,), .input (4,), the
    total Jacobians .df_dx (17, 17) and .df_du (17, 4) about the trim, and .modes (the modes
    with their participation factors, as heli.modes gives them)."""
    summary, arrays = model._trim(list(velocity), float(yaw), wind)
    return Result(summary, **arrays)


class CampaignResult:
    """The runs of a campaign as `heli campaign` writes them.

    runs: a heli.Table with a row per run (run, sample, scenario, controller, the dispersed
    values, every metric of heli.CAMPAIGN_METRICS, diverged, divergence_time_s, failed,
    cause); summary: the dict of summary.json (failure and divergence fractions with their
    confidence intervals, percentiles, influence); runs_csv and summary_json: the text of
    runs.csv and summary.json, byte for byte as `heli campaign` writes them.
    """

    def __init__(self, campaign, flown):
        self.campaign = campaign
        columns = [(name, values if isinstance(values, np.ndarray) else np.array(values, dtype=object))
                   for name, values in flown["columns"]]
        self.runs = Table(columns, meta={"campaign": campaign.name})
        self.runs_csv = flown["runs_csv"]
        self.summary_json = flown["summary_json"]
        self.summary = json.loads(self.summary_json)

    def __repr__(self):
        failed = int(np.sum(self.runs["failed"]))
        return "<heli.CampaignResult %s: %d runs, %d failed>" % (self.campaign.name, len(self.runs), failed)


class Campaign(_heli._Campaign):
    """A Monte Carlo campaign or parameter sweep (docs/campaigns.md), checked against its
    scenarios: a campaign file with `heli campaign`'s --samples and --set, or one built in
    Python (Campaign.from_dict).  fly() flies it on every core."""

    def __init__(self, path, samples=None, set=None):
        super().__init__(os.fspath(path), samples=samples, set=set)

    @classmethod
    def from_dict(cls, spec, path=None, samples=None, set=None):
        """A campaign built in Python: `spec` holds the keys of a campaign file (name,
        scenarios, controllers, samples, seed, sampling, set, dispersions as dicts, failure).
        It is written as a campaign file (JSON is YAML) and read by the same reader: the same
        checks, the messages naming that file's line and key.  Scenario paths are taken
        relative to the current directory.  path: where to keep the file (default: a
        temporary file, removed once read)."""
        spec = dict(spec)
        if "scenarios" in spec:
            spec["scenarios"] = [os.path.abspath(s) for s in spec["scenarios"]]
        text = json.dumps(spec, indent=2) + "\n"
        if path is not None:
            with open(path, "w", encoding="utf-8") as f:
                f.write(text)
            return cls(path, samples=samples, set=set)
        with tempfile.TemporaryDirectory(prefix="heli_campaign_") as directory:
            file = os.path.join(directory, "%s.yaml" % spec.get("name", "campaign"))
            with open(file, "w", encoding="utf-8") as f:
                f.write(text)
            return cls(file, samples=samples, set=set)

    def fly(self, jobs=0, out=None, resume=False):
        """Flies every run on `jobs` threads (0: one per core) with the GIL released.  out: also
        write the results directory as `heli campaign --out DIR` does (campaign.json, runs.csv,
        summary.json; no figures), resume: continue the results there.  Returns a
        heli.CampaignResult, the same bit for bit as `heli campaign`'s."""
        return CampaignResult(self, self._fly(int(jobs), os.fspath(out) if out is not None else "", bool(resume)))

    def __repr__(self):
        return "<heli.Campaign %s: %d runs (%d samples x %d scenarios x %d controllers)>" % (
            self.name, self.runs, self.samples, len(self.scenarios), len(self.controllers))


def campaign(spec, samples=None, set=None, jobs=0, out=None):
    """Flies a campaign file, or a campaign given as a dict (Campaign.from_dict); returns a
    heli.CampaignResult."""
    c = Campaign.from_dict(spec, samples=samples, set=set) if isinstance(spec, dict) else Campaign(
        spec, samples=samples, set=set)
    return c.fly(jobs=jobs, out=out)
