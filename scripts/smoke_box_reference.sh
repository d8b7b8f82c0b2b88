#!/usr/bin/env bash
# Mitsuba 3 `volpath` references of the smoke rooms (scenes/smoke-box: a cube of smoke;
# scenes/smoke-fog: fog as the camera's medium) that
# crates/lightcuts/tests/media.rs compares against: 64x64, box filter, two halves averaged
# (scripts/mitsuba_reference.py --halves prints their noise). max_depth 2 = direct light on
# surfaces and single scattering in the smoke. The last two are indirect light (max_depth 4):
# through the smoke made a pure absorber (albedo 0), and through the scattering smoke (albedo
# 0.8), where light scattered by the smoke reaches surfaces and other smoke points (our
# volume VPLs, lights/vpl.rs).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
PY="${PY:-$HOME/.cache/lightcuts-peers/venv/bin/python}"
# The fog is lit only inside the spot's beam, so it needs more samples for the same noise.
for scene_spp in smoke-box:16384 smoke-fog:65536; do
    scene="${scene_spp%%:*}"
    spp="${scene_spp##*:}"
    "$PY" "$root/scripts/mitsuba_reference.py" --integrator volpath --max-depth 2 --box-filter \
        --halves --width 64 --height 64 --spp "$spp" "$root/scenes/$scene/scene.xml" \
        -o "$root/scenes/references/$scene-direct.exr"
done
"$PY" "$root/scripts/mitsuba_reference.py" --integrator volpath --max-depth 4 --box-filter \
    --halves --width 64 --height 64 --spp 8192 -D albedo=0 "$root/scenes/smoke-box/scene.xml" \
    -o "$root/scenes/references/smoke-box-absorbing-gi.exr"
"$PY" "$root/scripts/mitsuba_reference.py" --integrator volpath --max-depth 4 --box-filter \
    --halves --width 64 --height 64 --spp 16384 "$root/scenes/smoke-box/scene.xml" \
    -o "$root/scenes/references/smoke-box-gi.exr"
