#!/usr/bin/env bash
# Set up, build (Release, warnings as errors) and run the whole test suite with ctest.
# TAUVIEW_SANITIZE=1 also builds and runs the suite under ASan+UBSan and the renderer tests
# under TSan. TAUVIEW_PARAVIEW=1 installs ParaView and adds the plugin and its tests (docs/paraview.md).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
jobs=$(nproc)
# TAUVIEW_PARAVIEW=1: the Release tree also builds the ParaView plugin and runs its pvbatch tests
# (label paraview; the sanitizer trees never build it).
paraview=OFF
if [ "${TAUVIEW_PARAVIEW:-0}" = "1" ]; then paraview=ON; fi
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DTAUVIEW_WERROR=ON -DTAUVIEW_PARAVIEW=$paraview
cmake --build build/release -j"$jobs"
ctest --test-dir build/release --output-on-failure -j"$jobs"
if [ "${TAUVIEW_SANITIZE:-0}" = "1" ]; then
  start=$(date +%s)
  cmake -S . -B build/asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTAUVIEW_SANITIZER=address -DTAUVIEW_WERROR=ON
  cmake --build build/asan -j"$jobs"
  # The window e2e (label e2e, minutes under ASan) runs in the Release pass only: the viewer's
  # GL-free controller and model tests cover its code under ASan within CI's time.
  ctest --test-dir build/asan --output-on-failure -j"$jobs" -LE 'slow|e2e'
  cmake -S . -B build/tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTAUVIEW_SANITIZER=thread -DTAUVIEW_BUILD_UI=OFF
  cmake --build build/tsan -j"$jobs"
  ctest --test-dir build/tsan --output-on-failure -j"$jobs" -L threads
  echo "sanitizer runs took $(( $(date +%s) - start )) s"
fi
