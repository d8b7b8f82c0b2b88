#!/usr/bin/env bash
# Multidimensional Lightcuts vs Mitsuba 3 at equal CPU time, with anti-aliasing and depth of
# field over many lights: scenes/many-lights (1000 point lights and 4 spots) seen through a
# thinlens (aperture 0.06, focus 3.5 m), 64×64, direct light only.
#
#     scripts/equal_time_dof_room.sh [dof|fog] [OUT_DIR]
#
# `fog` also fills the room with the sensor's medium (homogeneous, sigma_t 0.08, albedo 0.85,
# isotropic; Mitsuba's `volpath`), with volume gather points along the eye rays.
# Reference: our brute force (the exact sum over all lights, which are the scene's own point
# and spot emitters) at 2 × 512 spp (2 × 256 with fog), its two halves averaged; their
# difference estimates its noise. Mitsuba renders (llvm_ad_rgb and scalar_rgb) with
# power-weighted emitter selection, spp raised until the budget (scripts/mitsuba_equal_time.py;
# llvm needs libLLVM 19, see ../shared/docs/PEERS.md). Results of the last run are in
# docs/equal-time-dof/ and docs/equal-time-fog/. Needs scripts/peers/setup-mitsuba.sh once.
# About 15 minutes on 2 cores.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
L="$root/target/release/lightcuts"
PY="$HOME/.cache/lightcuts-peers/venv/bin/python"
what="${1:-dof}"
out="${2:-$root/docs/equal-time-$what}"
tmp="$(mktemp -d)"
mkdir -p "$out"
cargo build --release -p lightcuts-cli --manifest-path "$root/Cargo.toml"
# The bundled room with a thinlens instead of its pinhole (the same file otherwise).
sed 's|<sensor type="perspective">|<sensor type="thinlens">\n        <float name="aperture_radius" value="0.06"/>\n        <float name="focus_distance" value="3.5"/>|' \
    "$root/scenes/many-lights/scene.xml" > "$tmp/dof-room.xml"
half_spp=512
integrator_mi=path
case "$what" in
  dof) ;;
  fog)
    half_spp=256
    integrator_mi=volpath
    sed -i -e 's|<integrator type="path">|<integrator type="volpath">|' \
        -e 's|<film type="hdrfilm">|<medium type="homogeneous" name="exterior">\n            <float name="sigma_t" value="0.08"/>\n            <rgb name="albedo" value="0.85 0.85 0.85"/>\n            <phase type="isotropic"/>\n        </medium>\n        <film type="hdrfilm">|' \
        "$tmp/dof-room.xml" ;;
  *) echo "usage: $0 [dof|fog] [OUT_DIR]" >&2; exit 2 ;;
esac
# Rendered once (15 minutes): delete it to render it again after changing the scene.
ref="$out/$what-room-brute-$((2 * half_spp))spp.exr"
if [ ! -f "$ref" ]; then
  for s in 11 12; do
    "$L" render "$tmp/dof-room.xml" -o "$tmp/half$s.exr" --integrator brute --spp $half_spp \
        -D res=64 --seed $s --quiet
  done
  # The halves' mean, and its noise as mitsuba_reference.py --halves reports it.
  PYTHONPATH="$root/scripts" "$PY" - "$tmp/half11.exr" "$tmp/half12.exr" "$ref" <<'EOF'
import sys
import mitsuba as mi
from mitsuba_equal_time import read_rgb_exr
from mitsuba_reference import rel_rmse, write_exr
a, b = (read_rgb_exr(p) for p in sys.argv[1:3])
mean = 0.5 * (a + b)
print(f"reference: two halves, noise of their mean (rel. RMSE) {rel_rmse(a, b, mean) / 2:.4f}")
mi.set_variant("scalar_rgb")
write_exr(mi, sys.argv[3], mean)
EOF
fi
for spp in 16 64; do
  for integrator in mdlc lightcuts; do
    "$L" render "$tmp/dof-room.xml" -o "$tmp/$integrator$spp.exr" --integrator $integrator \
        --spp $spp -D res=64 --seed 1 --stats "$out/$integrator-${spp}spp-stats.json" --quiet
    "$L" compare "$tmp/$integrator$spp.exr" "$ref" --json > "$out/$integrator-${spp}spp-vs-ref.json"
    python3 -c "import json;s=json.load(open('$out/$integrator-${spp}spp-stats.json'));c=json.load(open('$out/$integrator-${spp}spp-vs-ref.json'));print('$integrator $spp spp: %.2f CPU s, rel. RMSE %.4f, mean rel. error %.4f, cut %.1f' % (s['cpu_seconds'], c['rel_rmse'], c['mean_rel_error'], s['avg_cut_size']))"
  done
  budget=$(python3 -c "import json;print(round(json.load(open('$out/mdlc-${spp}spp-stats.json'))['cpu_seconds'],2))")
  # Mitsuba's fastest variant (LLVM JIT) and its reference one (scalar).
  for variant in llvm_ad_rgb scalar_rgb; do
    "$PY" "$root/scripts/mitsuba_equal_time.py" "$tmp/dof-room.xml" "$ref" --variant $variant \
        --integrator "$integrator_mi" --budget "$budget" \
        --json "$out/mitsuba-$variant-${spp}spp-budget.json"
  done
done
