#!/bin/bash
# mdlc against its exact pairs on nine 8x8 windows of six public scenes lit by VPLs (each
# scene's own max_depth, 100,000 particle paths, 96x64, 16 spp):
#   scripts/gi_windows.sh [extra mdlc args]
# Prints per window: mean relative error, share of pixels over 2%, brightness bias, CPU s,
# average cut, shadow rays per pixel, share of pixels at the cut budget; then the means.
# The exact sums (mdlc-brute, ~10 s a window) are cached in $OUT (default target/gi-windows).
# LC: the binary (default target/release/lightcuts); scenes from LIGHTCUTS_SCENES or
# ../shared/scenes.
set -e
ROOT=$(cd "$(dirname "$0")/.." && pwd)
L=${LC:-$ROOT/target/release/lightcuts}
S=${LIGHTCUTS_SCENES:-$ROOT/../shared/scenes}
OUT=${OUT:-$ROOT/target/gi-windows}
mkdir -p "$OUT"
CROPS="vb1:bitterli-veach-bidir/scenes/veach-bidir/scene.xml:20,20
vb2:bitterli-veach-bidir/scenes/veach-bidir/scene.xml:30,40
vb3:bitterli-veach-bidir/scenes/veach-bidir/scene.xml:62,18
st1:bitterli-staircase2/staircase2/scene.xml:40,54
st2:bitterli-staircase2/staircase2/scene.xml:70,10
st3:bitterli-staircase2/staircase2/scene.xml:20,30
cb1:bitterli-cornell-box/scenes/cornell-box/scene.xml:40,30
cbx:mitsuba3-cbox/scenes/cbox/cbox.xml:44,20
mp1:mitsuba3-matpreview/scenes/matpreview/matpreview.xml:48,32"
for c in $CROPS; do
  IFS=: read -r n s xy <<<"$c"
  A="--spp 16 --width 96 --height 64 --crop $xy,8,8 --quiet"
  dir=$(dirname "$S/$s"); file=$(basename "$s")
  [ -f "$OUT/$n.exr" ] || (cd "$dir" && "$L" render "$file" -o "$OUT/$n.exr" --integrator mdlc-brute $A)
  (cd "$dir" && "$L" render "$file" -o "$OUT/m-$n.exr" --integrator mdlc $A --stats "$OUT/st-$n.json" "$@")
  "$L" compare "$OUT/m-$n.exr" "$OUT/$n.exr" --json | python3 -c "
import json, sys
d = json.load(sys.stdin); s = json.load(open('$OUT/st-$n.json')); m = s['render']['mdlc']
print('$n', round(d['mean_rel_error'], 4), round(d['frac_over_2pct'], 4), round(d['brightness_bias'], 4),
      round(s['cpu_seconds'], 2), round(m['avg_cut_size']), round(m['shadow_rays_per_pixel']),
      round(m['frac_max_cut_hit'], 3))"
done | tee "$OUT/last.txt" | awk '{m+=$2; o+=$3; c+=$5; n++} END {printf "windows %d: mean %.4f, over 2%% %.4f, cpu %.2f s\n", n, m/n, o/n, c}'
