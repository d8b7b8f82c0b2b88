#!/usr/bin/env bash
# Lightcuts and Multidimensional Lightcuts vs Mitsuba 3 at equal CPU time on public and
# bundled scenes with few lights, the kind users bring: Mitsuba's material preview under an
# HDR map (direct light), Bitterli's Cornell box (full GI at its max_depth 30) and
# scenes/glass-depth (GI at max_depth 4 behind glass and a mirror). The references are the
# committed Mitsuba 16384-spp renders (scenes/references/, their noise in the .json beside
# each); Mitsuba gets the CPU seconds of our mdlc render (scripts/mitsuba_equal_time.py,
# llvm_ad_rgb, `path` at the same max_depth, box filter). Our renders use the references'
# size and a box filter. Results of the last run: docs/equal-time-public/.
#
#     scripts/equal_time_public.sh [OUT_DIR]
#
# Needs scripts/peers/setup-mitsuba.sh once (llvm needs libLLVM 19, see
# ../shared/docs/PEERS.md) and the shared scenes (SHARED_SCENES, default ../shared/scenes).
# About 5 minutes on 2 cores.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
L="$root/target/release/lightcuts"
PY="$HOME/.cache/lightcuts-peers/venv/bin/python"
shared="${SHARED_SCENES:-$root/../shared/scenes}"
out="${1:-$root/docs/equal-time-public}"
tmp="$(mktemp -d)"
mkdir -p "$out"
cargo build --release -p lightcuts-cli --manifest-path "$root/Cargo.toml"
# name | scene | reference | max_depth | spp (ours) | size
cases=(
  "matpreview|$shared/mitsuba3-matpreview/scenes/matpreview/matpreview.xml|matpreview-direct|2|32|128x96"
  "bitterli-cornell-box|$shared/bitterli-cornell-box/scenes/cornell-box/scene.xml|bitterli-cornell-box-gi|30|8|128x128"
  "glass-depth|$root/scenes/glass-depth/scene.xml|glass-depth-gi|4|8|128x128"
)
for c in "${cases[@]}"; do
  IFS='|' read -r name scene refname depth spp size <<< "$c"
  ref="$root/scenes/references/$refname.exr"
  w="${size%x*}"; h="${size#*x}"
  for integrator in mdlc lightcuts; do
    o="$out/$name-$integrator-${spp}spp"
    "$L" render "$scene" -o "$tmp/$name-$integrator.exr" --integrator $integrator --spp "$spp" \
        --width "$w" --height "$h" --rfilter box --max-depth "$depth" --seed 1 \
        --stats "$o-stats.json" --quiet
    "$L" compare "$tmp/$name-$integrator.exr" "$ref" --json > "$o-vs-ref.json"
    python3 -c "import json;s=json.load(open('$o-stats.json'));c=json.load(open('$o-vs-ref.json'));print('$name $integrator $spp spp: %.2f CPU s, rel. RMSE %.4f, mean rel. error %.4f, bias %+.4f' % (s['cpu_seconds'], c['rel_rmse'], c['mean_rel_error'], c['brightness_bias']))"
  done
  budget=$(python3 -c "import json;print(round(json.load(open('$out/$name-mdlc-${spp}spp-stats.json'))['cpu_seconds'],2))")
  "$PY" "$root/scripts/mitsuba_equal_time.py" "$scene" "$ref" --variant llvm_ad_rgb \
      --max-depth "$depth" --budget "$budget" --json "$out/$name-mitsuba-llvm-budget.json"
done
