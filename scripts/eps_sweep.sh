#!/usr/bin/env bash
# Error and cost of lightcuts against brute force over the whole image (no crop), for several
# --max-error values, on the generated room: one brute-force render, then one lightcuts render
# per threshold. Prints CPU seconds, speedup, cut sizes and the error statistics per row.
# An EPS entry may carry options of its own after commas, e.g. "0.005,--estimate-depth=0".
#   [EXTRA="--estimate-depth 0"] scripts/eps_sweep.sh [LIGHTS=100000] [RES=128] [EPS="0.02 0.015 0.01 0.005"]
set -euo pipefail
N=${1:-100000}; RES=${2:-128}; EPS=${3:-"0.02 0.015 0.01 0.005"}
L=${LIGHTCUTS:-$(dirname "$0")/../target/release/lightcuts}
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
H=$((RES * 3 / 4))
"$L" generate room --lights "$N" --res "$RES" -o "$T/room.xml" >/dev/null
common=(--spp 1 --width "$RES" --height "$H" --quiet)
"$L" render "$T/room.xml" -o "$T/bf.exr" "${common[@]}" --integrator brute --stats "$T/bf.json" 2>/dev/null
echo "lights $N, ${RES}x$H, 1 spp, load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "max_error | lightcuts CPU s | brute CPU s | speedup | avg cut | max-cut share | mean rel err | p99 | pixels > 2% | bias"
for item in $EPS; do
    IFS=, read -r e own <<< "$item"
    # shellcheck disable=SC2086 # the options are words
    "$L" render "$T/room.xml" -o "$T/lc.exr" "${common[@]}" --integrator lightcuts --max-error "$e" ${EXTRA:-} ${own//,/ } --stats "$T/lc.json" 2>/dev/null
    "$L" compare "$T/lc.exr" "$T/bf.exr" --json > "$T/cmp.json"
    python3 - "$item" "$T" <<'PY'
import json, sys
e, t = sys.argv[1], sys.argv[2]
lc, bf, c = (json.load(open(f"{t}/{n}.json")) for n in ("lc", "bf", "cmp"))
print(f"{e} | {lc['cpu_seconds']:.2f} | {bf['cpu_seconds']:.1f} | {bf['cpu_seconds']/lc['cpu_seconds']:.0f}x | "
      f"{lc['avg_cut_size']:.0f} | {100*lc['frac_max_cut_hit']:.2f}% | {100*c['mean_rel_error']:.2f}% | "
      f"{100*c['p99_rel_error']:.1f}% | {100*c['frac_over_2pct']:.2f}% | {100*c['brightness_bias']:+.2f}%")
PY
done
