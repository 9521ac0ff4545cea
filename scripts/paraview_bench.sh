#!/usr/bin/env bash
# The ParaView plugin's benchmark: bonsai 256^3 at 512x512 with ../shared/tf/bonsai.json, the
# tauview Volume representation against ParaView's CPU ray-cast mapper in the same pvbatch run,
# for 1, 2 and 4 MPI ranks. Usage: scripts/paraview_bench.sh [BUILD_DIR] (a TAUVIEW_PARAVIEW=ON
# tree, default build/release). Prints per-rank render times (TAUVIEW_PARAVIEW_LOG) so that the
# compositing share of a frame can be read off. Each rank renders with nproc / ranks threads (at
# least 1), so ranks do not oversubscribe the cores. Speed is measured here, never asserted.
# --shade (passed on to paraview_bench.py): both mappers shaded, from the same volume property.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
if [ $# -gt 0 ]; then shift; fi  # the rest goes to paraview_bench.py (e.g. --step 0.5)
plugin=$(find "$build" -name TauviewVolume.so | head -1)
[ -n "$plugin" ] || { echo "paraview_bench: no TauviewVolume.so under $build (configure with -DTAUVIEW_PARAVIEW=ON)"; exit 1; }
data=../shared/data/bonsai_256x256x256_uint8.raw.gz
[ -f "$data" ] || { echo "paraview_bench: $data is missing"; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
gunzip -c "$data" > "$tmp/bonsai.raw"
for n in ${TAUVIEW_BENCH_RANKS:-1 2 4}; do
  echo "== $n rank(s)"
  TAUVIEW_PARAVIEW_LOG=1 timeout 900 tests/paraview/xvfb.sh mpirun --allow-run-as-root --oversubscribe -np "$n" \
    pvbatch --force-offscreen-rendering scripts/paraview_bench.py --plugin "$plugin" --raw "$tmp/bonsai.raw" \
    --tf ../shared/tf/bonsai.json --threads $(( $(nproc) / n > 0 ? $(nproc) / n : 1 )) "$@" > "$tmp/log_$n" 2>&1 || echo "(rank count $n: pvbatch failed or timed out)"
  grep "^BENCH" "$tmp/log_$n" || grep -E "ERR|rror" "$tmp/log_$n" | head -3 || true
  # The slowest rank's tauview render per frame (median): the rest of a frame is ParaView's
  # pipeline, IceT's compositing and the read-back.
  grep -o "render [0-9.]* ms" "$tmp/log_$n" | awk '{print $2}' | sort -n |
    awk '{a[NR]=$1} END {if (NR) printf "tauview render per rank and frame: median %.1f ms (%d renders)\n", a[int((NR+1)/2)], NR}' || true
done
