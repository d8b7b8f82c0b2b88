#!/usr/bin/env bash
# Sky acceptance check (see README.md here). Run from anywhere; writes into this folder.
#   1. our sky as a lat-long EXR, from scene_sunsky.xml's own emitter;
#   2. Mitsuba 3 renders scene_envmap.xml (that EXR as an envmap): the reference;
#   3. Mitsuba 3 renders scene_sunsky.xml with its own (Hosek-Wilkie) sky, for the model gap;
#   4. once the sky's directional lights are wired: our render of scene_sunsky.xml against 2.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$here/../.."
PY="${PY:-$HOME/.cache/lightcuts-peers/venv/bin/python}"
LC="${LC:-$root/target/release/lightcuts}"
SPP="${SPP:-4096}"
"$LC" sky --scene "$here/scene_sunsky.xml" --width 512 -o "$here/sky.exr"
REF=("$PY" "$root/scripts/mitsuba_reference.py" --variant llvm_ad_rgb --max-depth 2 --box-filter
     --seed 0 --width 128 --height 128 --spp "$SPP")
"${REF[@]}" "$here/scene_envmap.xml" -o "$here/reference_envmap.exr"
cp "$here/reference_envmap.exr" "$root/scenes/references/sky-check-envmap.exr"  # what tests/sunsky.rs reads
"${REF[@]}" "$here/scene_sunsky.xml" -o "$here/reference_mitsuba_sunsky.exr"
"$LC" compare "$here/reference_envmap.exr" "$here/reference_mitsuba_sunsky.exr"
if [ "${RENDER_OURS:-0}" = 1 ]; then
    "$LC" render "$here/scene_sunsky.xml" -o "$here/ours_sunsky.exr" --spp 4 --width 128 --height 128
    "$LC" compare "$here/ours_sunsky.exr" "$here/reference_envmap.exr"
fi
