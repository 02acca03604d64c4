#!/bin/sh
# demo.sh PTSIM - the main job on shipped defaults (run by `make demo`): the default vehicle
# (data/vehicles/compact_gasoline.yaml) over WLTC class 3b: a summary table and the plots.
set -eu
ptsim=${1:-build/ptsim}
root=$(cd "$(dirname "$0")/.." && pwd)
out=${PTSIM_DEMO_OUT:-$root/out/demo}
vehicle=$root/data/vehicles/compact_gasoline.yaml
echo "== ptsim check $vehicle"
"$ptsim" check "$vehicle"
echo
echo "== ptsim run compact_gasoline.yaml --cycle wltc3b --out $out"
"$ptsim" run "$vehicle" --cycle wltc3b --out "$out"
echo
echo "== summary over wltc3b (backward and forward methods, shift strategies, a battery-electric car, a hybrid)"
printf '%-34s %10s %9s %9s %11s %11s\n' "run" "L/100km" "mpg_us" "CO2_g/km" "kWh/100km" "misses"
row() {
    label=$1
    shift
    "$ptsim" run "$@" --json 2>/dev/null | python3 -c '
import json, sys
d = json.load(sys.stdin)
kwh = d["battery_kwh_per_km"] * 100 if d["battery_kwh_per_km"] else 0.0
mpg = d["mpg_us"] if d["mpg_us"] is not None else d["mpgge"]
print("%-34s %10.3f %9.2f %9.1f %11.2f %11d" % (sys.argv[1], d["fuel_l_per_100km"], mpg, d["co2_g_per_km"], kwh,
      d["trace_miss_steps"]))' "$label"
}
row "compact gasoline, backward" "$vehicle" --cycle wltc3b
row "compact gasoline, forward" "$vehicle" --cycle wltc3b --method forward
row "compact gasoline, EFCC shifting" "$vehicle" --cycle wltc3b --shift efcc
row "compact gasoline, start/stop" "$vehicle" --cycle wltc3b --start-stop
row "compact, 4-speed automatic" "$root/data/vehicles/compact_automatic.yaml" --cycle wltc3b
row "compact, 6-speed dual-clutch" "$root/data/vehicles/compact_dct.yaml" --cycle wltc3b
row "diesel compact" "$root/data/vehicles/diesel_car.yaml" --cycle wltc3b
row "BEV compact (mpg column: mpgge)" "$root/data/vehicles/bev_compact.yaml" --cycle wltc3b
row "Prius power-split hybrid, ECMS" "$root/data/vehicles/prius_hybrid.yaml" --cycle wltc3b --controller ecms
echo
echo "plots and CSV are in $out: run.csv, run_speed, run_bsfc_map, run_energy (.svg, .png)"
