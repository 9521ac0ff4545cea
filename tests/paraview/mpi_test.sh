#!/usr/bin/env bash
# mpi_test.sh N MPIRUN PVBATCH SCRIPT ARGS...: runs SCRIPT on N pvbatch ranks under Xvfb and
# checks, besides its image checks, that the log shows ordered compositing on and N different
# piece extents (the mapper's TAUVIEW_PARAVIEW_LOG lines). --force-offscreen-rendering: without
# it 4 ranks on one Xvfb found "remote rendering not available" and hung in a barrier.
set -uo pipefail
n=$1 mpirun=$2 pvbatch=$3
shift 3
log=$(mktemp)
trap 'rm -f "$log"' EXIT
TAUVIEW_PARAVIEW_LOG=1 PARAVIEW_LOG_RENDERING_VERBOSITY=INFO \
  "$(dirname "$0")/xvfb.sh" "$mpirun" --allow-run-as-root --oversubscribe -np "$n" "$pvbatch" \
  --force-offscreen-rendering "$@" >"$log" 2>&1
rc=$?
grep -E "^ranks|against|FAILED|passed" "$log"
extents=$(grep -o "tauview: extent [0-9 -]* own [0-9 -]*" "$log" | sort -u)
echo "$extents"
ordered=$(grep -c "use_ordered_compositing=1" "$log")
echo "use_ordered_compositing=1 logged $ordered times"
fail=0
if [ "$rc" -ne 0 ]; then echo "mpi_test: pvbatch exited with $rc"; tail -20 "$log"; fail=1; fi
if [ "$ordered" -eq 0 ]; then echo "mpi_test: ordered compositing was not on"; fail=1; fi
if [ "$(echo "$extents" | grep -c extent)" -ne "$n" ]; then echo "mpi_test: expected $n different extents"; fail=1; fi
exit $fail
