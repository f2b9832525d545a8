#!/usr/bin/python3
"""The backstepping controller's virtual-control derivatives from its three sources — the
command filter, the analytic design-model derivative and the full model — against the exact
ones along simulation 1, and the tracking flown with each (heli derivatives).

    PYTHONPATH=build/python /usr/bin/python3 examples/derivative_sources.py [OUT_DIR] [DURATION_S]
"""
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

import heli

out = sys.argv[1] if len(sys.argv) > 1 else "."
duration = float(sys.argv[2]) if len(sys.argv) > 2 else 50.0
study = heli.derivative_study(heli.data_path("scenarios/simulation_1.yaml"), series=True,
                              set={"duration_s": duration, "metrics.window_end_s": duration})

sources = ("filter", "analytic", "model")
print("%-9s %22s %22s" % ("source", "position rms [m] flown", "alpha_v_north rel. error"))
for source in sources:
    run = study[source + "_run"]
    print("%-9s %22.4f %22.3g" % (source, run["rms_position_error_m"],
                                  run["derivative_errors"]["alpha_v_north"][source]["relative"]))

series = study.series  # flown with the filter: the exact derivative and every estimate
fig, ax = plt.subplots(figsize=(9, 4))
ax.plot(series["time"], series["filter_run_alpha_v_north_exact"], "k", lw=2, label="exact")
for source in sources:
    ax.plot(series["time"], series["filter_run_alpha_v_north_" + source], lw=0.9, label=source)
ax.set(xlabel="time [s]", ylabel="d alpha_v_north / dt [%s]" % series.units["filter_run_alpha_v_north_exact"],
       title="virtual-control derivative along simulation 1 (flown with the filter)")
ax.legend()
fig.tight_layout()
fig.savefig(out + "/derivative_sources.png", dpi=100)
