#!/usr/bin/env bash
# Mitsuba 3 references for the environment-map tests (crates/lightcuts/tests/environment.rs);
# the exact commands used for the committed files. Direct light only (path, max_depth 2), box
# filter, 16384 spp, llvm_ad_rgb. Needs scripts/peers/setup-mitsuba.sh first.
#   scripts/envmap_references.sh            # all
#   scripts/envmap_references.sh matpreview # one of: matpreview spheres
set -euo pipefail
cd "$(dirname "$0")/.."
PY="${PY:-$HOME/.cache/lightcuts-peers/venv/bin/python}"
[ -x "$PY" ] || bash scripts/peers/setup-mitsuba.sh
SHARED="${LIGHTCUTS_SCENES:-/work/shared/scenes}"
REF="$PY scripts/mitsuba_reference.py"
COMMON=(--variant llvm_ad_rgb --max-depth 2 --box-filter --halves --seed 0 --spp 16384)
what="${1:-all}"
mkdir -p scenes/references
if [ "$what" = all ] || [ "$what" = matpreview ]; then
    # 683×512 in the file; 128×96 keeps the aspect and the CPU time (~100 s) small.
    $REF "$SHARED/mitsuba3-matpreview/scenes/matpreview/matpreview.xml" \
        -o scenes/references/matpreview-direct.exr "${COMMON[@]}" --width 128 --height 96
fi
if [ "$what" = all ] || [ "$what" = spheres ]; then
    $REF scenes/envmap-spheres/scene.xml -o scenes/references/envmap-spheres-direct.exr "${COMMON[@]}" \
        -D envmap="$SHARED/envmaps-hdr/examples/textures/equirectangular/royal_esplanade_1k.hdr"
fi
