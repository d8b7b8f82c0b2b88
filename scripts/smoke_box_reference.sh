#!/usr/bin/env bash
# Mitsuba 3 `volpath` references of the smoke room (scenes/smoke-box) that
# crates/lightcuts/tests/media.rs compares against: 64x64, box filter, two halves averaged
# (scripts/mitsuba_reference.py --halves prints their noise). max_depth 2 = direct light on
# surfaces and single scattering in the smoke.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
PY="${PY:-$HOME/.cache/lightcuts-peers/venv/bin/python}"
SPP="${SPP:-16384}"
"$PY" "$root/scripts/mitsuba_reference.py" --integrator volpath --max-depth 2 --box-filter \
    --halves --width 64 --height 64 --spp "$SPP" "$root/scenes/smoke-box/scene.xml" \
    -o "$root/scenes/references/smoke-box-direct.exr"
