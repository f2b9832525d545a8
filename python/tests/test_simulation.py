"""heli.Scenario, heli.fly, heli.derivative_study, heli.options and heli.controllers against
`heli sim`, `heli derivatives` and `heli options` on the same inputs."""

import threading
import time

import numpy as np
import pytest

import heli
from conftest import read_csv_log, read_json, without

SIMULATION_1 = heli.data_path("scenarios/simulation_1.yaml")
# Timing, not results: they differ between any two runs.
TIMING = ("wall_time_s", "real_time_factor")


@pytest.mark.parametrize("controller", ["pid", "backstepping"])
def test_fly_gives_the_summary_and_log_of_heli_sim(cli, tmp_path, controller):
    overrides = ["duration_s=20", "metrics.window_end_s=20"]
    summary_path, log_path = tmp_path / "summary.json", tmp_path / "flight.csv"
    args = ["sim", SIMULATION_1, "--controller", controller, "--summary", summary_path, "--log", log_path]
    cli.run(*(args + [a for o in overrides for a in ("--set", o)]))
    python_log = tmp_path / "python_flight.csv"
    flight = heli.fly(SIMULATION_1, controller=controller, set=overrides, log_file=python_log,
                      summary_file=tmp_path / "python_summary.json")
    assert python_log.read_bytes() == log_path.read_bytes()  # the file `heli sim --log` writes
    assert without(read_json(tmp_path / "python_summary.json"), *TIMING) == without(read_json(summary_path), *TIMING)
    expected = read_json(summary_path)
    assert without(flight.summary, *TIMING) == without(expected, *TIMING)
    assert list(flight.summary) == list(expected)  # the same keys in the same order
    columns, units = read_csv_log(log_path)
    assert flight.log.columns == list(columns)
    assert flight.log.units == units
    for name, values in columns.items():
        assert flight.log[name].dtype == np.float64 and flight.log[name].shape == (len(values),)
        assert np.array_equal(flight.log[name], values), name  # bit for bit (shortest round-trip text)
    assert flight.log.meta["scenario"] == "simulation_1" and flight.log.meta["controller"] == controller
    structured = flight.log.to_structured()
    assert structured.shape == (len(flight.log),) and np.array_equal(structured["north"], columns["north"])


def test_overrides_as_a_dict_and_params_are_those_of_the_command_line(cli, tmp_path):
    summary_path = tmp_path / "summary.json"
    cli.run("sim", SIMULATION_1, "--controller", "pid", "--params", "trex550_assumed", "--set", "duration_s=5",
            "--set", "metrics.window_end_s=5", "--summary", summary_path)
    flight = heli.fly(SIMULATION_1, controller="pid", params="trex550_assumed",
                      set={"duration_s": 5, "metrics.window_end_s": 5}, log=False)
    assert flight.log is None
    assert without(flight.summary, *TIMING, "overrides") == without(read_json(summary_path), *TIMING, "overrides")
    scenario = heli.Scenario(SIMULATION_1, set={"duration_s": 5}, params="trex550_assumed")
    assert scenario.duration_s == 5 and scenario.parameters.name == "trex550_assumed"
    assert scenario.initial_state.shape == (17,)


def test_summary_shows_the_control_error_and_oscillation_figures():
    flight = heli.fly(SIMULATION_1, controller="pid", set=["duration_s=10", "metrics.window_end_s=10"], log=False)
    s = flight.summary
    for key in ("rms_control_error_m", "oscillation_frequency_hz", "oscillation_amplitude", "oscillating"):
        assert key in s, key
    assert len(s["oscillation_frequency_hz"]) == len(heli.INPUTS)
    assert "heli.Flight simulation_1 with pid" in repr(flight)


def test_bad_override_raises_input_error_with_the_command_lines_message(cli):
    for override in ("no_such_key=1", "duration_s=-3", "duration_s=abc"):
        status, stderr = cli.error("sim", SIMULATION_1, "--set", override)
        with pytest.raises(heli.InputError) as error:
            heli.fly(SIMULATION_1, set=[override])
        assert status == 2
        assert stderr.strip() == "heli: error: " + str(error.value), override
    with pytest.raises(heli.InputError) as error:
        heli.Scenario(SIMULATION_1, set={"duration_s": -3})
    assert error.value.key_path == "duration_s"


def test_missing_scenario_names_the_file(cli, tmp_path):
    missing = str(tmp_path / "missing.yaml")
    _, stderr = cli.error("sim", missing)
    with pytest.raises(heli.InputError) as error:
        heli.Scenario(missing)
    assert missing in str(error.value) and stderr.strip() == "heli: error: " + str(error.value)


def test_a_bad_line_of_a_scenario_file_is_named(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(open(SIMULATION_1).read() + "\nno_such_key: 3\n")
    with pytest.raises(heli.InputError) as error:
        heli.Scenario(str(bad))
    assert str(bad) in str(error.value) and "no_such_key" in str(error.value) and error.value.location


def test_divergence_warns_and_check_raises_numerical_error(cli, tmp_path):
    overrides = ["duration_s=10", "plant_parameters.mass=80"]
    status, stderr = cli.error("sim", SIMULATION_1, "--controller", "pid", *[a for o in overrides for a in ("--set", o)])
    with pytest.warns(heli.DivergenceWarning):
        flight = heli.fly(SIMULATION_1, controller="pid", set=overrides)
    assert flight.diverged and flight.summary["divergence_time_s"] is not None
    with pytest.raises(heli.NumericalError) as error:
        flight.check()
    assert status == 3 and stderr.strip().endswith(str(error.value))


def test_the_gil_is_released_while_flying():
    ticks = []
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    thread = threading.Thread(target=tick, daemon=True)
    thread.start()
    start = time.perf_counter()
    try:
        heli.fly(SIMULATION_1, controller="backstepping", set=["duration_s=20", "metrics.window_end_s=20"],
                 log=False)
        elapsed = time.perf_counter() - start
    finally:
        stop.set()
        thread.join()
    # The other thread ran throughout the flight, not only before and after it.
    during = [t for t in ticks if start < t < start + elapsed]
    assert len(during) >= 0.2 * elapsed / 0.001 or elapsed < 0.05


def test_derivative_study_is_heli_derivatives(cli, tmp_path):
    overrides = ["duration_s=8", "metrics.window_end_s=8"]
    summary_path, series_path = tmp_path / "study.json", tmp_path / "series.csv"
    cli.run("derivatives", SIMULATION_1, "--frequency-scales", "0.5,2", "--summary", summary_path, "--series",
            series_path, *[a for o in overrides for a in ("--set", o)])
    study = heli.derivative_study(SIMULATION_1, frequency_scales=(0.5, 2), series=True, set=overrides)
    assert dict(study) == read_json(summary_path)
    columns, _ = read_csv_log(series_path)
    assert len(study.series) == len(columns["time"])
    assert np.array_equal(study.series["time"], columns["time"])
    with pytest.raises(heli.InputError, match="--frequency-scales"):
        heli.derivative_study(SIMULATION_1, frequency_scales=(0.0,), set=overrides)


def test_options_are_the_option_tables(cli):
    sections = heli.options()
    assert "simulation" in sections and "wind" in sections
    simulation = heli.options("simulation")
    text = cli.run("options", "simulation").stdout
    for key, entry in simulation.items():
        assert key in text and {"unit", "default", "required", "allowed", "text"} <= set(entry)
    with pytest.raises(heli.InputError, match="no section"):
        heli.options("no_such_section")


def test_controllers_are_the_registry():
    names = [c["name"] for c in heli.controllers()]
    assert "pid" in names and "backstepping" in names
