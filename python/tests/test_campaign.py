"""heli.Campaign and heli.campaign against `heli campaign` on the same file: the same runs.csv
and summary.json, byte for byte, and the runs as arrays."""

import json
import os

import numpy as np
import pytest

import heli
from conftest import read_json

SPEC = {
    "name": "python_test_campaign",
    "scenarios": [heli.data_path("scenarios/simulation_1.yaml")],
    "controllers": ["pid", "backstepping"],
    "samples": 3,
    "seed": 7,
    "sampling": "latin_hypercube",
    "set": {"duration_s": 6, "metrics.window_end_s": 6},
    "dispersions": [
        {"key": "plant_parameters.mass", "distribution": "uniform", "min": 6.5, "max": 8.5},
        {"key": "controller.design_parameter_scale.rotor_time_constant", "distribution": "uniform", "min": 0.7,
         "max": 1.3},
    ],
    "failure": {"max_position_error_m": 3.0},
}


@pytest.fixture()
def campaign_file(tmp_path):
    path = tmp_path / "campaign.yaml"
    path.write_text(json.dumps(SPEC, indent=2))
    return path


def test_campaign_is_heli_campaign_bit_for_bit(cli, tmp_path, campaign_file):
    out = tmp_path / "cli"
    cli.run("campaign", campaign_file, "--out", out, "--no-figures", "--jobs", "2")
    result = heli.Campaign(campaign_file).fly(jobs=2)
    assert result.runs_csv == (out / "runs.csv").read_text()
    assert result.summary_json == (out / "summary.json").read_text()
    assert result.summary == read_json(out / "summary.json")
    runs = result.runs
    assert len(runs) == 6
    assert runs["run"].dtype == np.int64 and list(runs["run"]) == list(range(6))
    assert runs["plant_parameters.mass"].dtype == np.float64
    for metric in heli.CAMPAIGN_METRICS:
        assert runs[metric].shape == (6,), metric
    assert runs["failed"].dtype == np.bool_
    assert set(runs["controller"]) == {"pid", "backstepping"}


def test_campaign_built_in_python_with_samples_and_overrides(cli, tmp_path, campaign_file):
    out = tmp_path / "cli"
    cli.run("campaign", campaign_file, "--samples", "2", "--set", "duration_s=8", "--set",
            "metrics.window_end_s=8", "--out", out, "--no-figures")
    spec = dict(SPEC)
    result = heli.campaign(spec, samples=2, set={"duration_s": 8, "metrics.window_end_s": 8}, jobs=1,
                           out=tmp_path / "python")
    assert result.runs_csv == (out / "runs.csv").read_text()
    assert result.summary_json == (out / "summary.json").read_text()
    assert (tmp_path / "python" / "runs.csv").read_text() == result.runs_csv
    c = heli.Campaign(campaign_file, samples=2)
    assert c.runs == 4 and c.samples == 2 and c.controllers == ["pid", "backstepping"]
    assert "plant_parameters.mass" in c.value_columns


def test_bad_campaign_raises_input_error_naming_the_key(cli, tmp_path):
    spec = dict(SPEC, dispersions=[{"key": "plant_parameters.mass", "distribution": "uniform", "min": 9, "max": 6}])
    path = tmp_path / "bad.yaml"
    path.write_text(json.dumps(spec))
    status, stderr = cli.error("campaign", path, "--out", tmp_path / "out", "--no-figures")
    with pytest.raises(heli.InputError) as error:
        heli.Campaign(path)
    assert status == 2 and stderr.strip() == "heli: error: " + str(error.value)
    assert str(path) in str(error.value)
    with pytest.raises(heli.InputError, match="--samples"):
        heli.Campaign(_good(tmp_path), samples=0)


def _good(tmp_path):
    path = tmp_path / "good.yaml"
    path.write_text(json.dumps(SPEC))
    return os.fspath(path)
