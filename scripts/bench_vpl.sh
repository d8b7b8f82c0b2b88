#!/usr/bin/env bash
# Lightcuts against brute force over the same VPLs (indirect light) on the bundled Cornell box,
# full GI (--max-depth -1), for 5k, 50k and 500k particle paths (about 10k, 100k and 1M VPLs).
# Brute force costs one shadow ray per VPL per pixel, so both render the same centred crop.
#   scripts/bench_vpl.sh [CROP=16]   (CPU seconds are the render only, not VPL tracing)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
L="${LC:-$root/target/release/lightcuts}"
C=${1:-16}
t=$(mktemp -d); trap 'rm -rf "$t"' EXIT
X=$(( (128 - C) / 2 ))
common=(--max-depth -1 --width 128 --height 128 --crop "$X,$X,$C,$C" --spp 1 --rfilter box
        --area-samples 1024 --quiet)
echo "bundled Cornell box, full GI, ${C}x$C crop of 128x128, 1 spp; load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "paths | VPLs | lightcuts CPU s | avg cut | brute CPU s | speedup | mean rel err | pixels > 2% | bias | clamped"
for p in 5000 50000 500000; do
    "$L" render "$root/scenes/cornell-box/scene.xml" -o "$t/lc.exr" "${common[@]}" --vpls "$p" \
        --integrator lightcuts --stats "$t/lc.json"
    "$L" render "$root/scenes/cornell-box/scene.xml" -o "$t/bf.exr" "${common[@]}" --vpls "$p" \
        --integrator brute --stats "$t/bf.json"
    "$L" compare "$t/lc.exr" "$t/bf.exr" --json > "$t/c.json"
    python3 - "$p" "$t" <<'PY'
import json, sys
p, t = sys.argv[1], sys.argv[2]
lc, bf, c = (json.load(open(f"{t}/{n}.json")) for n in ("lc", "bf", "c"))
ind = lc.get("indirect", {})
print(f"{p} | {lc['point_lights']['indirect']} | {lc['cpu_seconds']:.2f} | {lc['avg_cut_size']:.0f} | "
      f"{bf['cpu_seconds']:.1f} | {bf['cpu_seconds']/lc['cpu_seconds']:.0f}x | {100*c['mean_rel_error']:.2f}% | "
      f"{100*c['frac_over_2pct']:.1f}% | "
      f"{100*c['brightness_bias']:+.2f}% | {100*ind.get('clamped_fraction', float('nan')):.2f}%")
PY
done
