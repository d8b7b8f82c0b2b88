#!/usr/bin/env bash
# Lightcuts vs Mitsuba 3 at equal CPU time on a generated room with 10k point lights, direct
# light only. Reference: our brute force (exact sum over all lights) at 64 spp, box filter.
# Results of the last run are in docs/equal-time/. Needs scripts/peers/setup-mitsuba.sh once.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
L="$root/target/release/lightcuts"
PY="$HOME/.cache/lightcuts-peers/venv/bin/python"
out="${1:-$root/docs/equal-time}"
tmp="$(mktemp -d)"
mkdir -p "$out"
cargo build --release -p lightcuts-cli --manifest-path "$root/Cargo.toml"
"$L" generate room --lights 10000 --res 64 -o "$tmp/room10k.xml"
"$L" render "$tmp/room10k.xml" -o "$out/room10k-brute-64spp.exr" --integrator brute --spp 64 --seed 100 --quiet
for spp in 4 16; do
  "$L" render "$tmp/room10k.xml" -o "$tmp/lc$spp.exr" --integrator lightcuts --spp $spp --seed 1 \
      --stats "$tmp/lc$spp.json" --quiet
  "$L" compare "$tmp/lc$spp.exr" "$out/room10k-brute-64spp.exr" --json > "$out/lightcuts-${spp}spp-vs-ref.json"
  budget=$(python3 -c "import json;print(round(json.load(open('$tmp/lc$spp.json'))['cpu_seconds'],2))")
  echo "lightcuts ${spp} spp: ${budget} CPU s"
  "$PY" "$root/scripts/mitsuba_equal_time.py" "$tmp/room10k.xml" "$out/room10k-brute-64spp.exr" \
      --budget "$budget" --json "$out/mitsuba-${budget}s.json"
done
