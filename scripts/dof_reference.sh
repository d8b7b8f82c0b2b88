#!/usr/bin/env bash
# Mitsuba 3 reference for the depth-of-field test (crates/lightcuts/tests/mdlc.rs): the exact
# command used for the committed file. Direct light only (path, max_depth 2), thinlens, box
# filter, 96×64, 65536 spp in two halves, scalar_rgb. Needs scripts/peers/setup-mitsuba.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
PY="${PY:-$HOME/.cache/lightcuts-peers/venv/bin/python}"
[ -x "$PY" ] || bash scripts/peers/setup-mitsuba.sh
mkdir -p scenes/references
nice "$PY" scripts/mitsuba_reference.py scenes/dof-spheres/scene.xml \
    -o scenes/references/dof-spheres-direct.exr \
    --variant scalar_rgb --max-depth 2 --box-filter --halves --seed 0 --spp "${SPP:-65536}"
