#!/usr/bin/env bash
# The sky-lit room (scenes/sky-room): regenerates the sky, the scene, and the Mitsuba 3
# reference that crates/lightcuts/tests/sunsky.rs compares against (two 32768-spp renders with
# different seeds, averaged: 65536 spp; the windows make direct sky light slow to converge —
# two 8192-spp renders at 128x128 differ by 6% per pixel, these two by 1.9%).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
LC="${LC:-$root/target/release/lightcuts}"
PY="${PY:-$HOME/.cache/lightcuts-peers/venv/bin/python}"
d="$root/scenes/sky-room"
"$LC" sky --turbidity 3 --sun-elevation 40 --sun-azimuth 200 --y-up --width 256 -o "$d/sky.exr"
"$LC" generate room --kind sky --envmap "$d/sky.exr" --res 64 --spp 64 -o "$d/scene.xml"
t=$(mktemp -d); trap 'rm -rf "$t"' EXIT
for seed in 0 7; do
    "$PY" "$root/scripts/mitsuba_reference.py" --variant llvm_ad_rgb --max-depth 2 --box-filter \
        --seed "$seed" --width 64 --height 64 --spp 32768 "$d/scene.xml" -o "$t/ref$seed.exr"
done
"$LC" compare "$t/ref7.exr" "$t/ref0.exr"
"$PY" - "$t" "$root/scenes/references/sky-room-direct.exr" <<'PY'
import sys, numpy as np, mitsuba as mi
mi.set_variant("scalar_rgb")
t, out = sys.argv[1], sys.argv[2]
a, b = (np.array(mi.Bitmap(f"{t}/ref{s}.exr")) for s in (0, 7))
mi.Bitmap(((a + b) / 2).astype(np.float32)).write(out)
print("wrote", out)
PY
