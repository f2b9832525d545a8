#!/usr/bin/env bash
# Runs one of the paper's scenarios with every controller and draws the figures.
#
#   bash scripts/paper_scenario.sh simulation_1      (or simulation_2)
#
# Writes out/<scenario>/<controller>.csv (flight log), <controller>.json (summary) and
# the figures out/<scenario>/<scenario>_*.png with the controllers overlaid.
set -euo pipefail
cd "$(dirname "$0")/.."
scenario="${1:-simulation_1}"
file="scenarios/${scenario}.yaml"
[ -f "$file" ] || { echo "paper_scenario.sh: no scenario file $file" >&2; exit 2; }
out="out/${scenario}"
mkdir -p "$out"

# Controller runs: "name" or "name:derivative-source".  Afterwards the derivative study of
# the backstepping controller (what the command filter costs) and its figures.
runs=(pid backstepping:filter backstepping:analytic backstepping_full_weights)
logs=()
for run in "${runs[@]}"; do
  controller="${run%%:*}"
  label="${controller}"
  extra=()
  if [[ "$run" == *:* ]]; then
    label="${controller}_${run##*:}"
    extra=(--set "controller.derivatives=${run##*:}")
  fi
  build/bin/heli sim "$file" --controller "$controller" "${extra[@]}" \
    --log "$out/$label.csv" --summary "$out/$label.json"
  logs+=("$out/$label.csv")
done
/usr/bin/python3 scripts/plot_flight.py "${logs[@]}" --out "$out"

build/bin/heli derivatives "$file" --summary "$out/derivatives.json" --series "$out/derivatives.csv" > "$out/derivatives.txt"
/usr/bin/python3 scripts/plot_derivatives.py "$out/derivatives.json" "$out/derivatives.csv" --out "$out"
echo "figures, logs and the derivative study in $out/"
