#!/usr/bin/python3
"""Fly the paper's simulation 1 (the square with the airdrop) with two controllers and plot
the track and the position error.

    PYTHONPATH=build/python /usr/bin/python3 examples/fly_simulation_1.py [OUT_DIR]
"""
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

import heli

out = sys.argv[1] if len(sys.argv) > 1 else "."
scenario = heli.data_path("scenarios/simulation_1.yaml")

fig, (track, error) = plt.subplots(1, 2, figsize=(11, 4.5))
for controller in ("pid", "backstepping"):
    flight = heli.fly(scenario, controller=controller)
    print(flight)  # the summary's headline: tracking errors, and any divergence, oscillation or saturation
    log = flight.log  # a heli.Table: numpy columns by name, units in log.units
    track.plot(log["east"], log["north"], label=controller)
    error.plot(log["time"], log["position_error"], label=controller)
track.plot(log["ref_east"], log["ref_north"], "k--", lw=0.8, label="reference")
track.set(xlabel="east [%s]" % log.units["east"], ylabel="north [%s]" % log.units["north"], aspect="equal")
error.set(xlabel="time [s]", ylabel="position error [%s]" % log.units["position_error"])
track.legend()
error.legend()
fig.tight_layout()
fig.savefig(out + "/simulation_1.png", dpi=100)
