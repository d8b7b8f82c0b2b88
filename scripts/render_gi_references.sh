#!/usr/bin/env bash
# Mitsuba 3 references for global illumination (VPL indirect light), the exact commands used for
# the committed files under scenes/references/. `path` integrator, box filter, 128x128.
#   scripts/render_gi_references.sh            # both
#   scripts/render_gi_references.sh cornell    # one of: cornell bitterli glass
# The bundled box's own max_depth is 2 (direct only): full GI is asked for with max_depth -1.
# The Bitterli box keeps its own max_depth (30); its default integrator (a path-guiding one) is
# replaced by `path`, as scripts/mitsuba_reference.py always does. scenes/glass-depth keeps its
# max_depth 4 (path length behind the glass cube and the mirror).
set -euo pipefail
cd "$(dirname "$0")/.."
PY="${PY:-$HOME/.cache/lightcuts-peers/venv/bin/python}"
[ -x "$PY" ] || bash scripts/peers/setup-mitsuba.sh
REF="$PY scripts/mitsuba_reference.py"
COMMON=(--variant llvm_ad_rgb --box-filter --halves --seed 0 --width 128 --height 128 --spp 16384)
what="${1:-all}"
mkdir -p scenes/references
if [ "$what" = all ] || [ "$what" = cornell ]; then
    $REF scenes/cornell-box/scene.xml -o scenes/references/cornell-box-gi.exr "${COMMON[@]}" \
        --max-depth -1
fi
if [ "$what" = all ] || [ "$what" = bitterli ]; then
    BITTERLI="${SHARED_SCENES:-/work/shared/scenes}/bitterli-cornell-box/scenes/cornell-box/scene.xml"
    $REF "$BITTERLI" -o scenes/references/bitterli-cornell-box-gi.exr "${COMMON[@]}" --max-depth 30
fi
if [ "$what" = all ] || [ "$what" = glass ]; then
    $REF scenes/glass-depth/scene.xml -o scenes/references/glass-depth-gi.exr "${COMMON[@]}" \
        --max-depth 4
fi
