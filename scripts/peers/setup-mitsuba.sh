#!/usr/bin/env bash
# Install Mitsuba 3 (pinned) into a private venv, as /work/shared/docs/PEERS.md describes.
# Idempotent: re-running only checks that everything is present.
#   scripts/peers/setup-mitsuba.sh            # install / verify
#   VENV=/some/where scripts/peers/setup-mitsuba.sh
# Then use "$HOME/.cache/lightcuts-peers/venv/bin/python" scripts/mitsuba_reference.py ...
set -euo pipefail

VENV="${VENV:-$HOME/.cache/lightcuts-peers/venv}"
PKGS=(mitsuba==3.9.1 drjit==1.5.0 numpy openexr==3.5.3 flip-evaluator==1.7)

# libLLVM 19 for the llvm_* variants (Debian's default LLVM 14 is too old; 15/16 abort).
if ! ldconfig -p 2>/dev/null | grep -q 'libLLVM.so.19\|libLLVM-19'; then
    if command -v apt-get >/dev/null && [ "$(id -u)" = 0 ]; then
        apt-get update
        apt-get install -y libllvm19 || echo "warning: libllvm19 not installed; only scalar_* variants will work" >&2
    else
        echo "warning: libLLVM 19 missing and cannot apt-get it; only scalar_* variants will work" >&2
    fi
fi

if [ ! -x "$VENV/bin/python" ]; then
    mkdir -p "$(dirname "$VENV")"
    python3 -m venv "$VENV"
fi

if ! "$VENV/bin/python" - <<'PY' 2>/dev/null
import importlib.metadata as m, sys
want = {"mitsuba": "3.9.1", "drjit": "1.5.0", "openexr": "3.5.3", "flip-evaluator": "1.7"}
for k, v in want.items():
    if m.version(k) != v:
        sys.exit(1)
import numpy, OpenEXR, mitsuba  # noqa
PY
then
    "$VENV/bin/pip" install --upgrade pip >/dev/null
    "$VENV/bin/pip" install "${PKGS[@]}"
fi

# Point drjit at libLLVM 19 explicitly when it is installed in Debian's versioned path.
LLVM19="$(ls /usr/lib/llvm-19/lib/libLLVM.so* /usr/lib/*/libLLVM.so.19* /usr/lib/*/libLLVM-19.so* 2>/dev/null | head -n1 || true)"

"$VENV/bin/python" - "$LLVM19" <<'PY'
import sys, os
if sys.argv[1]:
    os.environ.setdefault("DRJIT_LIBLLVM_PATH", sys.argv[1])
import mitsuba as mi
print("mitsuba", mi.__version__, "variants:", ", ".join(mi.variants()))
try:
    mi.set_variant("llvm_ad_rgb")
    print("llvm_ad_rgb: OK")
except Exception as e:
    print("llvm_ad_rgb: unavailable (", e, ")")
PY
echo "venv: $VENV"
[ -n "$LLVM19" ] && echo "export DRJIT_LIBLLVM_PATH=$LLVM19   # if drjit does not find it by itself"
exit 0
