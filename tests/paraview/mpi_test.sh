#!/usr/bin/env bash
# mpi_test.sh N MPIRUN PVBATCH SCRIPT ARGS...: runs SCRIPT on N pvbatch ranks under Xvfb and
# checks, besides its image checks, that the log shows ordered compositing on and N different
# piece extents (the mapper's TAUVIEW_PARAVIEW_LOG lines). --force-offscreen-rendering: no
# window is mapped on the shared Xvfb (started with -noreset, see xvfb.sh for the start-up
# failures that caused).
set -uo pipefail
n=$1 mpirun=$2 pvbatch=$3
shift 3
log=$(mktemp)
trap 'rm -f "$log"' EXIT
# A safety net only (the start-up hang's cause, Xvfb's reset, is gone): a run that has not
# finished in 150 s is killed and tried once more, while a wrong image still fails at once.
for attempt in 1 2; do
  TAUVIEW_PARAVIEW_LOG=1 PARAVIEW_LOG_RENDERING_VERBOSITY=INFO timeout -k 10 150 \
    "$(dirname "$0")/xvfb.sh" "$mpirun" --allow-run-as-root --oversubscribe -np "$n" "$pvbatch" \
    --force-offscreen-rendering "$@" >"$log" 2>&1
  rc=$?
  [ "$rc" -eq 124 ] || [ "$rc" -eq 137 ] || break
  echo "mpi_test: attempt $attempt timed out after 150 s (a start-up hang); $( [ $attempt = 1 ] && echo retrying || echo giving up )"
done
grep -E "^ranks|against|FAILED|passed" "$log"
extents=$(grep -o "tauview: extent [0-9 -]* own [0-9 -]*" "$log" | sort -u)
echo "$extents"
ordered=$(grep -c "use_ordered_compositing=1" "$log")
echo "use_ordered_compositing=1 logged $ordered times"
fail=0
if [ "$rc" -ne 0 ]; then echo "mpi_test: pvbatch exited with $rc"; tail -20 "$log"; fail=1; fi
if [ "$ordered" -eq 0 ]; then echo "mpi_test: ordered compositing was not on"; fail=1; fi
# TAUVIEW_EXPECT_EXTENTS: how many different extents (default N); TAUVIEW_EXPECT_EMPTY=1: a rank
# must report an empty piece (and the run must still pass).
expect=${TAUVIEW_EXPECT_EXTENTS:-$n}
if [ "$(echo "$extents" | grep -c extent)" -ne "$expect" ]; then echo "mpi_test: expected $expect different extents"; fail=1; fi
# TAUVIEW_EXPECT_PLANES=K: K different one-plane pieces must be reported.
if [ -n "${TAUVIEW_EXPECT_PLANES:-}" ]; then
  planes=$(grep -o "tauview: one-plane piece ([^)]*)" "$log" | sort -u)
  echo "$planes"
  if [ "$(echo "$planes" | grep -c one-plane)" -ne "$TAUVIEW_EXPECT_PLANES" ]; then
    echo "mpi_test: expected $TAUVIEW_EXPECT_PLANES different one-plane pieces"; fail=1
  fi
fi
if [ "${TAUVIEW_EXPECT_EMPTY:-0}" = "1" ]; then
  if grep -q "tauview: empty piece" "$log"; then grep -m1 "tauview: empty piece" "$log"
  else echo "mpi_test: no rank reported an empty piece"; fail=1; fi
fi
exit $fail
