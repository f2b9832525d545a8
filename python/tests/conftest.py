"""Fixtures of the Python module's tests (python/tests, run by CTest as python_tests).

The command line is the reference of behaviour: `heli_cli` runs build/bin/heli (HELI_CLI) on
the same inputs, and the tests compare its files with what heli returns.  Each test writes
under its own temporary directory (pytest's tmp_path), removed by pytest.
"""

import json
import os
import subprocess

import numpy as np
import pytest

import heli

# The real logs beside the project (../shared/data), read-only; tests that need them skip
# without them.
SHARED_DATA = os.environ.get("HELI_SHARED_DATA", os.path.join(heli.data_path(), "..", "shared", "data"))


class Cli:
    """build/bin/heli on the command line: run(args) -> CompletedProcess (text)."""

    def __init__(self, path):
        self.path = path

    def run(self, *args, check=True):
        done = subprocess.run([self.path] + [str(a) for a in args], capture_output=True, text=True)
        if check and done.returncode != 0:
            raise AssertionError("heli %s: exit %d\n%s" % (" ".join(map(str, args)), done.returncode, done.stderr))
        return done

    def error(self, *args):
        """The message of a failing command (its last stderr line, after 'heli: error: ' or 'error: ')."""
        done = self.run(*args, check=False)
        assert done.returncode != 0, "heli %s succeeded" % " ".join(map(str, args))
        return done.returncode, done.stderr


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("HELI_CLI")
    if not path or not os.path.exists(path):
        pytest.skip("HELI_CLI does not name the heli command line (set by CTest)")
    return Cli(path)


@pytest.fixture(scope="session")
def shared_data():
    if not os.path.isdir(SHARED_DATA):
        pytest.skip("the real logs (%s) are not beside the project" % SHARED_DATA)
    return SHARED_DATA


def read_json(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def read_csv_log(path):
    """A flight log CSV as {name: array} (units stripped) and {name: unit}."""
    with open(path, encoding="utf-8") as f:
        lines = [line for line in f if not line.startswith("#")]
    header = lines[0].strip().split(",")
    names = [h.split("[")[0] for h in header]
    units = {n: h[h.index("[") + 1:-1] for n, h in zip(names, header) if "[" in h}
    values = np.array([[float(v) for v in line.split(",")] for line in lines[1:]])
    return {n: values[:, i] for i, n in enumerate(names)}, units


def without(d, *keys):
    return {k: v for k, v in d.items() if k not in keys}
