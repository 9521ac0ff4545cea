#!/usr/bin/env bash
# Set up, build (Release, warnings as errors) and run the whole test suite with ctest.
# TAUVIEW_SANITIZE=1 also builds and runs the suite under ASan+UBSan and the renderer tests
# under TSan. TAUVIEW_PARAVIEW=1 installs ParaView and adds the plugin and its tests (docs/paraview.md).
# `scripts/test.sh build-asan`, after scripts/setup.sh, only configures and builds the ASan+UBSan
# tree, which needs no ParaView: .ci/run does that while the ParaView packages install, and the
# full run then finds that tree up to date.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)

build_asan() {
  cmake -S . -B build/asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTAUVIEW_SANITIZER=address -DTAUVIEW_WERROR=ON
  cmake --build build/asan -j"$jobs"
}
if [ "${1:-}" = "build-asan" ]; then
  build_asan
  exit 0
fi

scripts/setup.sh
# TAUVIEW_PARAVIEW=1: the Release tree also builds the ParaView plugin and runs its pvbatch tests
# (label paraview; the sanitizer trees never build it).
paraview=OFF
if [ "${TAUVIEW_PARAVIEW:-0}" = "1" ]; then paraview=ON; fi
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DTAUVIEW_WERROR=ON -DTAUVIEW_PARAVIEW=$paraview
cmake --build build/release -j"$jobs"
ctest --test-dir build/release --output-on-failure -j"$jobs"
if [ "${TAUVIEW_SANITIZE:-0}" = "1" ]; then
  start=$(date +%s)
  build_asan
  # The window e2e (label e2e, minutes under ASan) runs in the Release pass only: the viewer's
  # GL-free controller and model tests cover its code under ASan within CI's time.
  ctest --test-dir build/asan --output-on-failure -j"$jobs" -LE 'slow|e2e'
  cmake -S . -B build/tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTAUVIEW_SANITIZER=thread -DTAUVIEW_BUILD_UI=OFF
  # Only what `ctest -L threads` runs (tests_threads, top-level CMakeLists.txt): the other half
  # of the tree would be compiled under TSan for nothing.
  cmake --build build/tsan -j"$jobs" --target tests_threads
  ctest --test-dir build/tsan --output-on-failure -j"$jobs" -L threads
  echo "sanitizer runs took $(( $(date +%s) - start )) s"
fi
