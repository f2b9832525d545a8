#!/usr/bin/python3
"""A frequency sweep flown in hover, its frequency response with coherence, and a
frequency-domain fit of the lateral linkage gain (heli sim, freq-response, freq-fit).

    PYTHONPATH=build/python /usr/bin/python3 examples/frequency_sweep.py [OUT_DIR]
"""
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

import heli

out = sys.argv[1] if len(sys.argv) > 1 else "."

# Fly the sweep, writing its log as `heli sim --log` does: identification reads log files.
log_path = os.path.join(out, "sweep.csv")
heli.fly(heli.data_path("scenarios/sysid_hover_sweeps.yaml"), log=False, log_file=log_path)

mapping = heli.data_path("identification/mappings/heli_sim_log.yaml")
# The lateral sweep: 5 to 95 s.
fr = heli.freq_response(log_path, mapping, inputs="delta_lat", outputs="roll_rate",
                        time_range_s=(5, 95), json=os.path.join(out, "responses.json"))
fit = heli.freq_fit(fr, params="lat_linkage_gain")
print("lat_linkage_gain = %.4g +- %.2g (%s)" % (fit.estimates[0], fit.std[0], fit.units[0]))

measured, fitted = fr.pairs[0], fit.pairs[0]
fig, (mag, phase, coherence) = plt.subplots(3, 1, sharex=True, figsize=(7, 8))
mag.semilogx(measured["frequency_rad_s"], measured["magnitude_db"], ".", ms=3, label="measured")
mag.semilogx(fitted["frequency_rad_s"], fitted["model_magnitude_db"], "-", label="fitted model")
phase.semilogx(measured["frequency_rad_s"], measured["phase_deg"], ".", ms=3)
phase.semilogx(fitted["frequency_rad_s"], fitted["model_phase_deg"], "-")
coherence.semilogx(measured["frequency_rad_s"], measured["coherence"])
mag.set(ylabel="|roll_rate / delta_lat| [dB]", title="lateral sweep in hover")
phase.set(ylabel="phase [deg]")
coherence.set(ylabel="coherence", xlabel="frequency [rad/s]", ylim=(0, 1.05))
mag.legend()
fig.tight_layout()
fig.savefig(os.path.join(out, "frequency_sweep.png"), dpi=100)
