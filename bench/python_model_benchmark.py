#!/usr/bin/python3
"""The model from Python against the same functions in C++, side by side in one run.

Vectorised: heli.Model.derivative and .linearize(wrt=["x", "u"]) over N points (one call,
the loop in C++), points per second, against the Google Benchmark of the same C++ functions
(bench/model_jacobian_benchmark.cc: BM_ModelDerivative/generated, BM_ModelJacobian/generated,
both warm-starting the inflow from the solved value, as here).  Scalar: the time of one call
with one point, whose excess over the C++ time is the per-call overhead of the binding
(argument conversion, output arrays, the GIL released and taken back).

    PYTHONPATH=build/python /usr/bin/python3 bench/python_model_benchmark.py [--bench build/bin/heli_bench]
        [--points 100000] [--repeat 5]
"""

import argparse
import json
import os
import subprocess
import sys
import timeit

import numpy as np

import heli


def cpp_times(bench, repetitions):
    """{benchmark name: ns per call} from heli_bench (the median of the repetitions)."""
    done = subprocess.run([bench, "--benchmark_filter=BM_Model(Derivative|Jacobian)/generated$",
                           "--benchmark_format=json", "--benchmark_repetitions=%d" % repetitions,
                           "--benchmark_report_aggregates_only=true"], capture_output=True, text=True, check=True)
    times = {}
    for b in json.loads(done.stdout)["benchmarks"]:
        if b.get("aggregate_name") == "median":
            scale = {"ns": 1.0, "us": 1e3, "ms": 1e6}[b["time_unit"]]
            times[b["run_name"]] = b["real_time"] * scale
    return times


def best_seconds(function, repeat, number=1):
    return min(timeit.repeat(function, repeat=repeat, number=number)) / number


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bench", default=os.path.join(here, "..", "build", "bin", "heli_bench"))
    parser.add_argument("--points", type=int, default=100000)
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()

    model = heli.Model()
    trim = model.trim(velocity=(5.0, 0.0, 0.0))
    rng = np.random.default_rng(42)
    n = args.points
    x = trim.state + 0.05 * rng.standard_normal((n, 17))
    u = trim.input + 0.02 * rng.standard_normal((n, 4))
    wind = np.zeros((n, 6))
    inflow = model.inflow(x, u, wind)  # the warm start: the solved value, as the C++ benchmark's

    cpp = cpp_times(args.bench, args.repeat)
    rows = []
    for label, name, call, one in (
            ("f, inflow solved", "BM_ModelDerivative/generated",
             lambda: model.derivative(x, u, wind, inflow=inflow),
             lambda: model.derivative(x[0], u[0], wind[0], inflow=inflow[0])),
            ("f, df/dx, df/du total", "BM_ModelJacobian/generated",
             lambda: model.linearize(x, u, wind, inflow=inflow, wrt=["x", "u"]),
             lambda: model.linearize(x[0], u[0], wind[0], inflow=inflow[0], wrt=["x", "u"]))):
        vector_ns = best_seconds(call, args.repeat) / n * 1e9
        scalar_ns = best_seconds(one, args.repeat, number=2000) * 1e9
        rows.append((label, cpp[name], vector_ns, scalar_ns))

    print("heli model from Python vs C++ (%d points per vectorised call; best of %d; C++: median of %d)" %
          (n, args.repeat, args.repeat))
    print("%-30s %12s %12s %8s %12s %14s" % ("function", "C++ ns/pt", "numpy ns/pt", "ratio", "Mpts/s numpy",
                                            "scalar ns/call"))
    for label, c, v, s in rows:
        print("%-30s %12.0f %12.0f %8.2f %12.2f %14.0f" % (label, c, v, v / c, 1e3 / v, s))
    print("per-call overhead of the scalar form: %s" % "; ".join("%.1f us (%s)" % ((s - c) / 1e3, label)
                                                                 for label, c, _, s in rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
