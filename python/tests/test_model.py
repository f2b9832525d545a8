"""heli.ParameterSet, heli.Model, heli.trim, heli.modes and the generated tables, against the
command line (heli model-info, heli trim) and central differences."""

import json

import numpy as np
import pytest

import heli


def test_tables_are_the_generated_ones_as_model_info_lists_them(cli):
    info = json.loads(cli.run("model-info", "--json").stdout)
    for python, key in ((heli.STATES, "states"), (heli.INPUTS, "inputs"), (heli.WIND, "wind")):
        assert [(v.name, v.unit, v.description, v.symbol) for v in python] == \
            [(v["name"], v["unit"], v["description"], v["symbol"]) for v in info[key]]
    assert [p.name for p in heli.PARAMETERS] == [p["name"] for p in info["parameters"]]
    assert [p.unit for p in heli.PARAMETERS] == [p["unit"] for p in info["parameters"]]
    assert len(heli.STATES) == 17 and len(heli.INPUTS) == 4 and len(heli.WIND) == 6
    assert heli.model_info() == info


def test_parameter_set_by_name_and_file():
    default = heli.ParameterSet()
    assert default.name == heli.DEFAULT_PARAMETER_SET
    by_file = heli.ParameterSet(default.path)
    assert np.array_equal(by_file.values, default.values)
    assert default.values.shape == (len(heli.PARAMETERS),) and default.values.dtype == np.float64
    assert default["mass"] == default.to_dict()["mass"] > 0
    changed = default.copy()
    changed["mass"] = 8.0
    assert changed["mass"] == 8.0 and default["mass"] != 8.0
    assert changed.sources[heli.PARAMETER_NAMES.index("mass")] == "set in Python"
    with pytest.raises(KeyError):
        default["no_such_parameter"]
    with pytest.raises(heli.InputError, match="mass"):
        changed["mass"] = -1.0


def test_missing_parameter_set_is_an_input_error_with_the_command_lines_message(cli):
    status, stderr = cli.error("model-info", "--params", "no_such_set")
    with pytest.raises(heli.InputError) as error:
        heli.ParameterSet("no_such_set")
    assert status == 2
    assert stderr.strip() == "heli: error: " + str(error.value)
    assert isinstance(error.value, heli.Error) and isinstance(error.value, ValueError)


def test_trim_is_heli_trim_json(cli):
    for velocity, yaw in (((0.0, 0.0, 0.0), 0.0), ((5.0, 0.0, 0.0), 0.3)):
        args = ["trim", "--velocity"] + ["%r" % v for v in velocity] + ["--yaw", repr(yaw), "--json"]
        expected = json.loads(cli.run(*args).stdout)
        trim = heli.Model().trim(velocity=velocity, yaw=yaw)
        assert dict(trim) == expected
        assert trim.state.shape == (17,) and trim.input.shape == (4,)
        assert trim.df_dx.shape == (17, 17) and trim.df_du.shape == (17, 4)
        assert [m["natural_frequency_rad_s"] for m in trim.modes] == \
            [m["natural_frequency_rad_s"] for m in expected["modes"]]


def test_derivative_vanishes_at_trim_and_vectorised_equals_pointwise():
    model = heli.Model()
    trim = model.trim(velocity=(3.0, 0.0, 0.0))
    f = model.derivative(trim.state, trim.input)
    assert f.shape == (17,)
    assert np.max(np.abs(np.delete(f, [heli.STATE_NAMES.index(n) for n in ("north", "east", "down")]))) < 1e-6
    rng = np.random.default_rng(1)
    n = 50
    x = trim.state + 0.02 * rng.standard_normal((n, 17))
    u = trim.input + 0.02 * rng.standard_normal((n, 4))
    wind = rng.standard_normal((n, 6))
    batched, inflow = model.derivative(x, u, wind, return_inflow=True)
    assert batched.shape == (n, 17) and inflow.shape == (n,)
    for k in range(n):
        one, v = model.derivative(x[k], u[k], wind[k], return_inflow=True)
        assert np.array_equal(batched[k], one) and inflow[k] == v  # bit for bit
    assert np.array_equal(model.inflow(x, u, wind), inflow)
    lin = model.linearize(x, u, wind, wrt=["x", "u", "p", "wind"])
    assert lin["df_dx"].shape == (n, 17, 17) and lin["df_du"].shape == (n, 17, 4)
    assert lin["df_dp"].shape == (n, 17, len(heli.PARAMETERS)) and lin["df_dwind"].shape == (n, 17, 6)
    assert np.allclose(lin["f"], batched, rtol=1e-12, atol=1e-12)  # the Jacobians' code, its own rounding
    one = model.linearize(x[7], u[7], wind[7], wrt=["x", "u", "p", "wind"])
    for key in ("df_dx", "df_du", "df_dp", "df_dwind"):
        assert np.array_equal(lin[key][7], one[key])


def test_total_jacobians_are_central_differences_through_the_inflow():
    model = heli.Model()
    trim = model.trim(velocity=(4.0, 1.0, 0.0))
    rng = np.random.default_rng(2)
    x = trim.state + 0.01 * rng.standard_normal(17)
    u = trim.input + 0.01 * rng.standard_normal(4)
    wind = np.array([1.0, -0.5, 0.2, 0.0, 0.0, 0.0])
    lin = model.linearize(x, u, wind, wrt=["x", "u", "wind"])

    def central(f, z, h=1e-6):
        columns = []
        for i in range(len(z)):
            step = h * max(1.0, abs(z[i]))
            up, down = z.copy(), z.copy()
            up[i] += step
            down[i] -= step
            columns.append((f(up) - f(down)) / (2 * step))
        return np.array(columns).T

    for key, z, f in (("df_dx", x, lambda z: model.derivative(z, u, wind)),
                      ("df_du", u, lambda z: model.derivative(x, z, wind)),
                      ("df_dwind", wind, lambda z: model.derivative(x, u, z))):
        reference = central(f, z)
        scale = np.maximum(1.0, np.abs(reference))
        assert np.max(np.abs(lin[key] - reference) / scale) < 1e-5, key


def test_parameter_jacobian_is_central_differences():
    base = heli.ParameterSet()
    model = heli.Model(base)
    trim = model.trim()
    lin = model.linearize(trim.state, trim.input, wrt=["p"])
    for name in ("mass", "rotor_time_constant", "hub_stiffness"):
        i = heli.PARAMETER_NAMES.index(name)
        h = 1e-6 * abs(base[name])
        up, down = base.copy(), base.copy()
        up[name] = base[name] + h
        down[name] = base[name] - h
        reference = (heli.Model(up).derivative(trim.state, trim.input) -
                     heli.Model(down).derivative(trim.state, trim.input)) / (2 * h)
        assert np.allclose(lin["df_dp"][:, i], reference, rtol=1e-5, atol=1e-6), name


def test_modes_of_one_and_of_many():
    model = heli.Model()
    trims = [model.trim(velocity=(v, 0.0, 0.0)) for v in (0.0, 5.0)]
    a = np.stack([t.df_dx for t in trims])
    many = heli.modes(a)
    assert len(many) == 2
    for t, modes in zip(trims, many):
        assert [m["eigenvalue"] for m in modes] == [m["eigenvalue"] for m in heli.modes(t.df_dx)]
        eigenvalues = np.linalg.eigvals(t.df_dx)  # a complex pair is one mode
        assert sum(2 if m["complex_pair"] else 1 for m in modes) == 17
        for m in modes:
            assert np.min(np.abs(eigenvalues - m["eigenvalue"])) < 1e-8 * max(1.0, abs(m["eigenvalue"]))
        assert modes[0]["participation"].shape == (17,)


def test_bad_shapes_are_input_errors():
    model = heli.Model()
    with pytest.raises(heli.InputError, match=r"x: expected shape \(17,\) or \(N, 17\), got \(16,\)"):
        model.derivative(np.zeros(16), np.zeros(4))
    with pytest.raises(heli.InputError, match="different numbers of points"):
        model.derivative(np.zeros((3, 17)), np.zeros((2, 4)))
    with pytest.raises(heli.InputError, match="wrt"):
        model.linearize(np.zeros(17), np.zeros(4), wrt=["y"])
