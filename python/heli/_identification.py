"""Flight logs and identification: the Python side of heli._heli.

Each command takes its command line's options as keywords, named as the long option with '_'
for '-' (`heli identify --max-iterations 50` is identify(..., max_iterations=50)); lists are
lists (params=["rotor_time_constant"], window=[(10, 60)]), NAME=VALUE options dicts
(set={"mass": 8.0}, bound={"rotor_time_constant": (0.02, 0.5)}), flags booleans
(no_check=True).  Output files (json, out, params_out) are written as the command writes them.
"""

import os

from heli import _heli
from heli._tables import Result, Table


def _paths(logs):
    return [os.fspath(logs)] if isinstance(logs, (str, os.PathLike)) else [os.fspath(p) for p in logs]


def _fit_result(json, arrays):
    for name in ("trace", "velocity_trace", "validation_trace"):
        if arrays.get(name) is not None:
            arrays[name] = Table._from_columns(arrays[name])
    return Result(json, **arrays)


def read_log(log, mapping, resample=False, sample_rate=0.0):
    """A flight log (CSV, MAT or PX4 ULog) through a mapping file (docs/identification.md),
    every signal in SI units and the project's axes, as a heli.Table: time [s] and the
    mapped signals with their units; log.meta holds the path, the mapping, where each signal
    came from and the reader's notes.  resample: on a uniform grid (sample_rate [Hz], default
    the mapping's or the log's median rate), with a `valid` column (0 in the log's gaps)."""
    table, meta = _heli._read_log(os.fspath(log), os.fspath(mapping), bool(resample), float(sample_rate))
    return Table._from_columns(table, meta)


def check_log(log, mapping, **options):
    """`heli check-log`: scale, bias and time shift of the rate and acceleration channels against
    the logged attitude and velocity.  Returns a heli.Result: the dict of `--json`, and .trace
    (and .velocity_trace) with the measured and reconstructed outputs."""
    return _fit_result(*_heli._check_log(os.fspath(log), os.fspath(mapping), **options))


def identify(logs, mapping, params, **options):
    """`heli identify`: output-error identification of `params` (names) from one or several
    logs.  Returns a heli.Result: the dict of FIT.json (`--out`), and .names, .units,
    .estimates, .std, .cr_percent, .insensitivity_percent, .lower, .upper, .at_bound,
    .correlation and .covariance (None without an uncertainty), .trace (measured and
    simulated outputs) and .validation_trace (on hold_out windows, else None)."""
    params = [params] if isinstance(params, str) else list(params)
    return _fit_result(*_heli._identify(_paths(logs), os.fspath(mapping), params, **options))


def validate(logs, mapping, **options):
    """`heli validate`: how well a fitted model (params=FILE) predicts a log it has not seen.
    Returns a heli.Result: the dict of `--json` (RMS, VAF, Theil's U per output), .trace and
    .acceptable (every Theil's U within the guideline)."""
    return _fit_result(*_heli._validate(_paths(logs), os.fspath(mapping), **options))


def freq_response(log, mapping, inputs, outputs, **options):
    """`heli freq-response`: frequency responses with coherence.  Returns a heli.Result: the dict
    of `--json`, .pairs (a heli.Table per input/output pair: frequency_rad_s, magnitude_db,
    phase_deg, coherence, random_error, multiple_coherence; its meta the pair's names and
    units), .text (the JSON file's text) and .path (the file written with json=PATH)."""
    inputs = [inputs] if isinstance(inputs, str) else list(inputs)
    outputs = [outputs] if isinstance(outputs, str) else list(outputs)
    json, arrays = _heli._freq_response(os.fspath(log), os.fspath(mapping), inputs, outputs, **options)
    arrays["pairs"] = [Table._from_columns(t, meta) for t, meta in arrays["pairs"]]
    return Result(json, **arrays)


def freq_fit(responses, params, **options):
    """`heli freq-fit`: the frequency-domain (CIFER-style) fit of `params` to a response file, or
    to the result of freq_response(..., json=PATH).  Returns a heli.Result: the dict of FIT.json,
    the estimates as identify's, and .pairs (a heli.Table per fitted pair: frequency_rad_s,
    magnitude_db, phase_deg, coherence, model_magnitude_db, model_phase_deg)."""
    if isinstance(responses, Result):
        if getattr(responses, "path", None) is None:
            raise _heli.InputError("responses: a freq_response result is fitted from its file: give it json=PATH")
        responses = responses.path
    params = [params] if isinstance(params, str) else list(params)
    json, arrays = _heli._freq_fit(os.fspath(responses), params, **options)
    arrays["pairs"] = [Table._from_columns(t, meta) for t, meta in arrays["pairs"]]
    return Result(json, **arrays)
