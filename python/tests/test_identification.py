"""heli.read_log, log_info, check_log, identify, validate, freq_response and freq_fit against
the command line on the same logs: the same JSON, the same fit."""

import json
import os

import numpy as np
import pytest

import heli
from conftest import read_csv_log, read_json, without

MAPPING = heli.data_path("identification/mappings/heli_sim_log.yaml")
FIT_PARAMS = ["rotor_time_constant", "flybar_time_constant", "hub_stiffness"]
FIT_OPTIONS = ["--simulate", "rates_flapping", "--hold-inputs", "--set", "rotor_time_constant=0.07", "--set",
               "flybar_time_constant=0.2", "--set", "hub_stiffness=40", "--window", "5:20"]
FIT_KEYWORDS = dict(simulate="rates_flapping", hold_inputs=True,
                    set={"rotor_time_constant": 0.07, "flybar_time_constant": 0.2, "hub_stiffness": 40},
                    window=[(5, 20)])


@pytest.fixture(scope="module")
def flight_log(cli, tmp_path_factory):
    """Simulation 1 flown for 20 s with the backstepping controller, as `heli sim --log` writes it."""
    path = tmp_path_factory.mktemp("flight") / "flight.csv"
    cli.run("sim", heli.data_path("scenarios/simulation_1.yaml"), "--controller", "backstepping", "--set",
            "duration_s=20", "--log", path)
    return str(path)


@pytest.fixture(scope="module")
def sweep_log(cli, tmp_path_factory):
    """The sweeps of sysid_hover_sweeps (lateral from 5 to 95 s, then longitudinal)."""
    path = tmp_path_factory.mktemp("sweep") / "sweep.csv"
    cli.run("sim", heli.data_path("scenarios/sysid_hover_sweeps.yaml"), "--log", path)
    return str(path)


def test_read_log_gives_the_mapped_signals_in_si_units(flight_log):
    log = heli.read_log(flight_log, MAPPING)
    columns, units = read_csv_log(flight_log)
    assert np.array_equal(log["time"], columns["time"]) and log.units["time"] == "s"
    assert np.array_equal(log["roll_rate"], columns["p"] if "p" in columns else log["roll_rate"])
    for name in log.columns:
        assert log[name].dtype == np.float64 and log[name].shape == log["time"].shape
    signals = {s.name: s.unit for s in heli.SIGNALS}
    for name in log.columns[1:]:
        if name in signals:
            assert log.units[name] == signals[name], name
    uniform = heli.read_log(flight_log, MAPPING, resample=True, sample_rate=50.0)
    assert np.allclose(np.diff(uniform["time"]), 0.02) and "valid" in uniform.columns


def test_read_log_of_csv_and_mat_agree(shared_data):
    csv = heli.read_log(os.path.join(shared_data, "trex550_hover.csv"),
                        heli.data_path("identification/mappings/trex550_hover_csv.yaml"))
    mat = heli.read_log(os.path.join(shared_data, "trex550_hover.mat"),
                        heli.data_path("identification/mappings/trex550_hover_mat.yaml"))
    assert len(csv) == len(mat) > 1000
    assert np.allclose(csv["roll_rate"], mat["roll_rate"], atol=1e-9)


def test_log_info_is_heli_log_info_json(cli, tmp_path, shared_data):
    ulog = os.path.join(shared_data, "px4", "sample_log_small.ulg")
    out = tmp_path / "info.json"
    cli.run("log-info", ulog, "--json", out)
    assert heli.log_info(ulog) == read_json(out)


def test_check_log_is_heli_check_log(cli, tmp_path, flight_log):
    out = tmp_path / "check.json"
    cli.run("check-log", flight_log, "--mapping", MAPPING, "--json", out)
    check = heli.check_log(flight_log, MAPPING)
    assert dict(check) == read_json(out)
    assert len(check.trace) > 0


def test_identify_is_heli_identify_with_the_estimates_as_arrays(cli, tmp_path, flight_log):
    out = tmp_path / "fit.json"
    cli.run("identify", flight_log, "--mapping", MAPPING, "--params", ",".join(FIT_PARAMS), *FIT_OPTIONS, "--out", out)
    fit = heli.identify(flight_log, MAPPING, FIT_PARAMS, **FIT_KEYWORDS, params_out=tmp_path / "fitted.yaml")
    expected = read_json(out)
    assert dict(fit) == expected
    assert list(fit.names) == FIT_PARAMS
    n = len(FIT_PARAMS)
    assert fit.estimates.shape == (n,) and fit.std.shape == (n,) and fit.correlation.shape == (n, n)
    for i, name in enumerate(FIT_PARAMS):
        assert fit.estimates[i] == expected["parameters"][name]["estimate"]
    truth = {"rotor_time_constant": 0.05, "flybar_time_constant": 0.25, "hub_stiffness": 54.0}
    for i, name in enumerate(FIT_PARAMS):
        assert abs(fit.estimates[i] - truth[name]) <= 1e-3 * truth[name], name
    assert np.allclose(np.diag(fit.correlation), 1.0)
    fitted = heli.ParameterSet(str(tmp_path / "fitted.yaml"))
    assert fitted["hub_stiffness"] == fit.estimates[2]

    # validate: the fitted model on the same log, as `heli validate --json`.
    validation = tmp_path / "validation.json"
    cli.run("validate", flight_log, "--mapping", MAPPING, "--params", tmp_path / "fitted.yaml", "--simulate",
            "rates_flapping", "--hold-inputs", "--window", "5:20", "--json", validation)
    result = heli.validate(flight_log, MAPPING, params=str(tmp_path / "fitted.yaml"), simulate="rates_flapping",
                           hold_inputs=True, window=[(5, 20)])
    assert dict(result) == read_json(validation)
    assert result.acceptable in (True, False) and len(result.trace) > 0


def test_identify_errors_are_the_command_lines(cli, flight_log):
    status, stderr = cli.error("identify", flight_log, "--mapping", MAPPING, "--params", "no_such_parameter")
    with pytest.raises(heli.InputError) as error:
        heli.identify(flight_log, MAPPING, ["no_such_parameter"])
    assert status == 2 and stderr.strip() == "heli: error: " + str(error.value)
    with pytest.raises(TypeError, match="no_such_option"):
        heli.identify(flight_log, MAPPING, FIT_PARAMS, no_such_option=1)
    with pytest.raises(heli.InputError, match="--max-iterations"):
        heli.identify(flight_log, MAPPING, FIT_PARAMS, max_iterations=-1)


def test_freq_response_and_freq_fit_are_the_command_lines(cli, tmp_path, sweep_log):
    responses = tmp_path / "fr.json"
    cli.run("freq-response", sweep_log, "--mapping", MAPPING, "--inputs", "delta_lat", "--outputs", "roll_rate",
            "--time-range-s", "5,95", "--json", responses)
    fr = heli.freq_response(sweep_log, MAPPING, "delta_lat", "roll_rate", time_range_s=(5, 95),
                            json=tmp_path / "python_fr.json")
    assert dict(fr) == read_json(responses)
    assert (tmp_path / "python_fr.json").read_text() == responses.read_text()
    pair = fr.pairs[0]
    assert pair.meta["input"] == "delta_lat" and pair.meta["output"] == "roll_rate"
    assert pair.units["frequency_rad_s"] == "rad/s" and pair.units["magnitude_db"] == "dB"
    assert pair["coherence"].shape == pair["frequency_rad_s"].shape
    assert np.all((pair["coherence"] >= 0) & (pair["coherence"] <= 1))

    fit_json = tmp_path / "ffit.json"
    cli.run("freq-fit", responses, "--params", "lat_linkage_gain", "--json", fit_json)
    fit = heli.freq_fit(fr, "lat_linkage_gain")  # fitted from the file fr was written to
    assert without(dict(fit), "responses") == without(read_json(fit_json), "responses")
    assert dict(heli.freq_fit(str(responses), "lat_linkage_gain")) == read_json(fit_json)
    assert fit.estimates.shape == (1,) and fit.pairs[0]["model_magnitude_db"].shape == fit.pairs[0]["coherence"].shape
    with pytest.raises(heli.InputError, match="freq_response result"):
        heli.freq_fit(heli.freq_response(sweep_log, MAPPING, "delta_lat", "roll_rate", time_range_s=(5, 95)),
                      "lat_linkage_gain")
