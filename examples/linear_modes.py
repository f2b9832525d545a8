#!/usr/bin/python3
"""Trim the helicopter at several forward speeds, linearise it there (the total Jacobians
through the inflow) and plot how its modes move (heli trim).

    PYTHONPATH=build/python /usr/bin/python3 examples/linear_modes.py [OUT_DIR]
"""
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import heli

out = sys.argv[1] if len(sys.argv) > 1 else "."
model = heli.Model("trex550_assumed")
speeds = np.arange(0.0, 12.1, 2.0)  # forward speed [m/s]
trims = [model.trim(velocity=(v, 0.0, 0.0)) for v in speeds]
all_modes = heli.modes(np.stack([t.df_dx for t in trims]))  # (N, 17, 17) in, one list of modes per speed

fig, ax = plt.subplots(figsize=(7, 5))
colors = plt.cm.viridis(speeds / speeds.max())
for v, modes, color in zip(speeds, all_modes, colors):
    eig = np.array([m["eigenvalue"] for m in modes])
    ax.plot(eig.real, eig.imag, "x", color=color, label="%.0f m/s" % v)
    slowest = [m for m in modes if m["complex_pair"] and m["imag_rad_s"] > 0][-1]
    print("%4.1f m/s: collective %.3f, slowest oscillatory mode %.2f rad/s, damping %.2f (%s)" %
          (v, trims[int(v / 2)].input[heli.INPUT_NAMES.index("delta_col")], slowest["natural_frequency_rad_s"],
           slowest["damping_ratio"], ", ".join(slowest["dominant_states"])))
ax.set(xlabel="real [1/s]", ylabel="imaginary [rad/s]", xlim=(-40, 5), title="modes over forward speed")
ax.axvline(0, color="k", lw=0.5)
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(out + "/linear_modes.png", dpi=100)
