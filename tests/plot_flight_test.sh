#!/usr/bin/env bash
# scripts/plot_flight.py draws every figure from real heli logs (two controllers'
# logs overlaid), scripts/plot_derivatives.py those of the derivative study, and a file
# that is not a flight log is rejected.
set -euo pipefail
heli="$1"
root="$(cd "$(dirname "$0")/.." && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$heli" sim "$root/scenarios/simulation_1.yaml" --set duration_s=8 --log "$work/a.csv" > /dev/null
"$heli" sim "$root/scenarios/simulation_1.yaml" --set duration_s=8 --set controller.gains.pid.file=gains/pid_start.yaml \
  --log "$work/b.csv" > /dev/null
/usr/bin/python3 "$root/scripts/plot_flight.py" "$work/a.csv" "$work/b.csv" --out "$work/figures"
for figure in tracking attitude inputs errors path3d; do
  f="$work/figures/simulation_1_$figure.png"
  [ -s "$f" ] || { echo "missing $f"; exit 1; }
  head -c 8 "$f" | od -An -c | grep -q "P   N   G" || { echo "$f is not a PNG"; exit 1; }
done
# The derivative study's figures.
"$heli" derivatives "$root/scenarios/simulation_1.yaml" --set duration_s=8 --frequency-scales 0.5,1 \
  --summary "$work/d.json" --series "$work/d.csv" > /dev/null
/usr/bin/python3 "$root/scripts/plot_derivatives.py" "$work/d.json" "$work/d.csv" --out "$work/figures"
for figure in derivatives_time derivatives_sweep; do
  [ -s "$work/figures/simulation_1_$figure.png" ] || { echo "missing $figure"; exit 1; }
done
echo "time,x" > "$work/not_a_log.csv"
if /usr/bin/python3 "$root/scripts/plot_flight.py" "$work/not_a_log.csv" --out "$work/bad" 2> "$work/err"; then
  echo "a non-log was accepted"; exit 1
fi
grep -q "not a heli flight log" "$work/err"
echo "ok"
