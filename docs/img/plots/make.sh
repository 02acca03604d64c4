#!/bin/sh
# make.sh - regenerates the images of docs/plots.md from the shipped vehicles and cycles.
# usage: docs/img/plots/make.sh [PATH/TO/ptsim]   (default build/ptsim; run from the repository)
# Each figure is the SVG the command writes with --out, rendered 520 px wide by rsvg-convert
# (librsvg) when it is installed, else the command's own 900 x 600 PNG.
set -e
PTSIM=${1:-build/ptsim}
V=data/vehicles
OUT=docs/img/plots
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

fig() { # fig DIR NAME [AS]: TMP/DIR/NAME as OUT/AS.png
    dst="$OUT/${3:-$2}.png"
    if command -v rsvg-convert >/dev/null 2>&1; then
        rsvg-convert -w 520 -b white "$TMP/$1/$2.svg" -o "$dst"
    else
        cp "$TMP/$1/$2.png" "$dst"
    fi
}

"$PTSIM" run $V/compact_gasoline.yaml --cycle wltc3b --out "$TMP/gas" >/dev/null
fig gas run_speed run_speed_gasoline_wltc3b
fig gas run_bsfc_map run_bsfc_map_gasoline_wltc3b
fig gas run_energy run_energy_gasoline_wltc3b
"$PTSIM" run $V/prius_hybrid.yaml --cycle us06 --out "$TMP/hev" >/dev/null
fig hev run_speed run_speed_prius_us06
fig hev run_battery run_battery_prius_us06
fig hev run_energy run_energy_prius_us06
"$PTSIM" run $V/bev_compact.yaml --cycle udds --out "$TMP/bev" >/dev/null
fig bev run_speed run_speed_bev_udds
fig bev run_motor_map run_motor_map_bev_udds
"$PTSIM" perf $V/compact_gasoline.yaml --out "$TMP/perf" >/dev/null
for f in perf_speed perf_accel perf_engine_speed traction_diagram gradeability; do fig perf $f; done
"$PTSIM" roadload $V/compact_gasoline.yaml --out "$TMP/rl" >/dev/null
fig rl roadload_forces
fig rl roadload_power
"$PTSIM" gears design $V/compact_gasoline.yaml --out "$TMP/gears" --no-compare >/dev/null
fig gears gears_sawtooth
fig gears gears_traction
"$PTSIM" engine map $V/compact_gasoline.yaml --out "$TMP/map" >/dev/null
fig map torque_family
fig map torque_map_contour
"$PTSIM" engine kinematics $V/compact_gasoline.yaml --speed-rpm 3000 --out "$TMP/kin" >/dev/null
for f in piston_kinematics piston_position conrod_kinematics; do fig kin $f; done
"$PTSIM" engine torque $V/compact_gasoline.yaml --speed-rpm 3000 --out "$TMP/tq" >/dev/null
for f in cylinder_torque cylinder_pressure bearing_loads pv_diagram; do fig tq $f; done
"$PTSIM" engine multi $V/compact_gasoline.yaml --speed-rpm 3000 --out "$TMP/multi" >/dev/null
fig multi multi_torque
fig multi shaking_forces
"$PTSIM" engine flywheel $V/compact_gasoline.yaml --speed-rpm 2000 --fluctuation 0.02 --out "$TMP/fw" >/dev/null
fig fw flywheel_speed
"$PTSIM" engine net $V/compact_gasoline.yaml --out "$TMP/net" >/dev/null
fig net net_power
"$PTSIM" cycle stats us06 --out "$TMP/cyc" >/dev/null
fig cyc cycle_speed
"$PTSIM" clutch engage $V/compact_gasoline.yaml --gear 1 --out "$TMP/cl" >/dev/null
fig cl clutch_engage
"$PTSIM" driveline $V/compact_gasoline.yaml --model full --gear 1 --out "$TMP/dl" >/dev/null
for f in bode tip_in mode_shapes; do fig dl $f; done
"$PTSIM" shift $V/compact_automatic.yaml --type at --from 1 --to 2 --out "$TMP/sh" >/dev/null
for f in shift_output_torque shift_engine_speed shift_clutch_torques; do fig sh $f; done
"$PTSIM" hybrid compare $V/prius_hybrid.yaml --cycle udds --out "$TMP/hc" >/dev/null
for f in compare_soc compare_fuel compare_engine_points; do fig hc $f; done
"$PTSIM" coastdown $V/compact_gasoline.yaml --out "$TMP/cd" >/dev/null
fig cd coastdown
"$PTSIM" bondgraph examples/bondgraph/mass_spring_damper.yaml --simulate --out "$TMP/bg" >/dev/null
fig bg simulation
"$PTSIM" engine efcc $V/compact_gasoline.yaml --out "$TMP/efcc" >/dev/null
fig efcc efcc
"$PTSIM" hybrid dp --problem dpm-jn1015 --out "$TMP/dp" >/dev/null
fig dp dp_soc
"$PTSIM" hybrid psd --sun-teeth 30 --ring-teeth 78 --engine-rpm 2000 --ring-rpm 1500 --out "$TMP/psd" >/dev/null
fig psd psd_lever
"$PTSIM" import fastsim $V/fastsim/FASTSim_py_veh_db.csv --id 1 -o "$TMP/corolla.yaml" >/dev/null
"$PTSIM" fastsim run "$TMP/corolla.yaml" --cycle udds --out "$TMP/fs" >/dev/null
fig fs fastsim_power
"$PTSIM" sweep examples/sweeps/compact_final_drive.yaml --out "$TMP/sw.sqlite" --pareto fuel_l_per_100km,t_0_100_kmh_s \
    --out-dir "$TMP/sw" >/dev/null
fig sw pareto
"$PTSIM" mechanics examples/mechanics/coupled_clutches.yaml --out "$TMP/mech" >/dev/null
fig mech outputs
"$PTSIM" bondgraph examples/bondgraph/mass_spring_damper.yaml --frf force:m.f --out "$TMP/bgf" >/dev/null
fig bgf frf
fig bgf graph
