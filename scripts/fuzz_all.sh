#!/usr/bin/env bash
# Runs every cargo-fuzz target for SECONDS (default 600) one after another, on one core, and
# prints libFuzzer's final line (executions, time) per target. Needs the nightly toolchain and
# cargo-fuzz. Logs go to ${LOGDIR:-fuzz/logs}/<target>.log.
set -euo pipefail
SECONDS_PER_TARGET=${1:-600}
cd "$(dirname "$0")/../fuzz"
LOGDIR=${LOGDIR:-logs}
mkdir -p "$LOGDIR"
[ -d seeds/xml_scene ] || (cd seeds && python3 gen_seeds.py)
# ASan keeps freed memory (quarantine, size-class caches): with image decoders allocating tens
# of MB per input, RSS creeps past -rss_limit_mb while the live heap stays ~30 MB (image
# target, 7 minutes in). Let it hand memory back, so that the limit catches real hogs only.
export ASAN_OPTIONS="${ASAN_OPTIONS:-quarantine_size_mb=64:allocator_release_to_os_interval_ms=500}"
TARGETS=${TARGETS:-"xml_scene obj ply serialized image"}
for t in $TARGETS; do
    mkdir -p "corpus/$t"
    start=$(date +%s)
    rc=0
    cargo +nightly fuzz run -O "$t" "corpus/$t" "seeds/$t" -- \
        -max_total_time="$SECONDS_PER_TARGET" -rss_limit_mb=2048 -timeout=10 -max_len=8192 \
        >"$LOGDIR/$t.log" 2>&1 || rc=$?
    end=$(date +%s)
    last=$(grep -E "^#[0-9]+" "$LOGDIR/$t.log" | tail -1 || true)
    echo "$t: rc=$rc wall=$((end - start))s last: $last"
done
