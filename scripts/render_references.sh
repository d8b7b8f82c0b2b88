#!/usr/bin/env bash
# Regenerate the bundled scenes' Mitsuba 3 references (exact commands used for the committed files).
#   scripts/render_references.sh            # all
#   scripts/render_references.sh cornell    # one of: cornell many bitterli veach glossy ortho instances principled anisotropic rfilters
# Renders run one at a time (the machine is shared). Needs scripts/peers/setup-mitsuba.sh first.
set -euo pipefail
cd "$(dirname "$0")/.."
PY="${PY:-$HOME/.cache/lightcuts-peers/venv/bin/python}"
[ -x "$PY" ] || bash scripts/peers/setup-mitsuba.sh
REF="$PY scripts/mitsuba_reference.py"
COMMON=(--variant llvm_ad_rgb --max-depth 2 --box-filter --halves --seed 0 --width 256 --height 256)
what="${1:-all}"

if [ "$what" = all ] || [ "$what" = cornell ]; then
    $REF scenes/cornell-box/scene.xml -o scenes/cornell-box/reference.exr "${COMMON[@]}" --spp 16384
fi
if [ "$what" = all ] || [ "$what" = many ]; then
    python3 scripts/gen_many_lights.py
    # Power-proportional light selection: same expected image, less noise than uniform.
    # 32768 spp: ~9 CPU-minutes, the cap; the noise left is ~1% (see scenes/README.md).
    $REF scenes/many-lights/scene.xml -o scenes/many-lights/reference.exr "${COMMON[@]}" \
        --spp 32768 --power-weights
fi
if [ "$what" = all ] || [ "$what" = bitterli ]; then
    BITTERLI="${SHARED_SCENES:-/work/shared/scenes}/bitterli-cornell-box/scenes/cornell-box/scene.xml"
    mkdir -p scenes/references
    $REF "$BITTERLI" -o scenes/references/bitterli-cornell-box-direct.exr "${COMMON[@]}" --spp 16384
fi
if [ "$what" = all ] || [ "$what" = veach ]; then
    # Veach's MIS plates (sharp glossy highlights, tests/glossy_highlights.rs).
    VEACH="${SHARED_SCENES:-/work/shared/scenes}/mitsuba3-veach-mis/docs/scenes/integrator_direct_both.xml"
    mkdir -p scenes/references
    $REF "$VEACH" -o scenes/references/veach-mis-direct.exr --variant llvm_ad_rgb --max-depth 2 \
        --box-filter --halves --seed 0 --width 192 --height 128 --spp 16384
fi
if [ "$what" = all ] || [ "$what" = glossy ]; then
    # A gold sphere reflecting an HDR environment (tests/glossy_highlights.rs).
    $REF scenes/glossy-envmap/scene.xml -o scenes/references/glossy-envmap-direct.exr \
        --variant llvm_ad_rgb --max-depth 2 --box-filter --halves --seed 0 --spp 16384
fi
# Small direct-light scenes of the plugins they are named after (tests/mitsuba_references.rs):
# scenes/NAME/scene.xml -> scenes/references/NAME-direct.exr, 96x64 or 128x64 as written.
for pair in ortho:orthographic instances:instances principled:principled anisotropic:anisotropic; do
    key="${pair%%:*}" name="${pair#*:}"
    if [ "$what" = all ] || [ "$what" = "$key" ]; then
        $REF "scenes/$name/scene.xml" -o "scenes/references/$name-direct.exr" \
            --variant llvm_ad_rgb --max-depth 2 --box-filter --halves --seed 0 --spp 16384
    fi
done
if [ "$what" = all ] || [ "$what" = rfilters ]; then
    # Mitsuba's reconstruction filters with negative lobes (tests/mitsuba_references.rs).
    for f in mitchell lanczos; do
        $REF scenes/orthographic/scene.xml -o scenes/references/orthographic-$f.exr \
            --variant llvm_ad_rgb --max-depth 2 -D rfilter=$f --halves --seed 0 --spp 16384
    done
fi
