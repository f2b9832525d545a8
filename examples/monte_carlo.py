#!/usr/bin/python3
"""A small Monte Carlo campaign built in Python — simulation 1 with the PID and the
backstepping controllers over take-off mass and a gust — flown on every core, and the
histogram of the position error (heli campaign).

    PYTHONPATH=build/python /usr/bin/python3 examples/monte_carlo.py [OUT_DIR] [SAMPLES] [DURATION_S]
"""
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

import heli

out = sys.argv[1] if len(sys.argv) > 1 else "."
samples = int(sys.argv[2]) if len(sys.argv) > 2 else 40
duration = float(sys.argv[3]) if len(sys.argv) > 3 else 50.0

result = heli.campaign({
    "name": "example_monte_carlo",
    "scenarios": [heli.data_path("scenarios/simulation_1.yaml")],
    "controllers": ["pid", "backstepping"],
    "samples": samples,
    "seed": 1,
    "set": {"duration_s": duration, "metrics.window_end_s": duration,
            "wind.gust": {"shape": "one_minus_cosine", "axes": "ned", "start_s": 5, "magnitude": 0,
                          "direction": [1, 0, 0], "duration_s": 3}},
    "dispersions": [
        {"key": "plant_parameters.mass", "distribution": "uniform", "min": 6.0, "max": 9.0},
        {"key": "wind.gust.magnitude", "distribution": "uniform", "min": 0, "max": 8},
        {"key": "wind.gust.direction", "distribution": "direction", "plane": "horizontal"},
    ],
    "failure": {"max_position_error_m": 3.0},
})
print(result)
runs = result.runs  # one row per run: the dispersed values and every metric, as numpy arrays
fig, ax = plt.subplots(figsize=(7, 4))
for controller in ("pid", "backstepping"):
    mine = runs["controller"] == controller
    ax.hist(runs["max_position_error_m"][mine], bins=15, alpha=0.6, label=controller)
    print("%-12s failure fraction %.3f" % (controller, runs["failed"][mine].mean()))
ax.set(xlabel="max position error [m]", ylabel="runs", title="simulation 1 over mass and gust")
ax.legend()
fig.tight_layout()
fig.savefig(out + "/monte_carlo.png", dpi=100)
