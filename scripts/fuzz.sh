#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, -fsanitize=fuzzer,address,undefined) in build/fuzz and
# runs each for a bounded time: scripts/fuzz.sh [seconds per target, default 30].
# Inputs come from the seed corpora in tests/fuzz/<target>/; new interesting inputs go to
# build/fuzz/corpus/<target>/ (the seeds stay untouched). A crash leaves its input in
# build/fuzz/ and fails the script: copy it into tests/fuzz/<target>/ as a regression test
# (io_fuzz_regress_test replays those folders).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
out=build/fuzz
mkdir -p "$out/obj" "$out/corpus"
cxx=${CXX_FUZZ:-clang++}
flags=(-std=c++20 -O1 -gline-tables-only -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined
       -fno-sanitize-recover=undefined -Irenderer -Irenderer/io -Iapp/settings -Itests -DTAUVIEW_HAVE_ITK=0 -DGLM_FORCE_CTOR_INIT)
# The parsers under test and what they need; ITK is left out (read_itk throws without it).
sources=(renderer/json.cpp renderer/transfer_function.cpp renderer/volume.cpp renderer/tables.cpp
         renderer/tables_full.cpp renderer/lighting.cpp renderer/builtin_look.cpp
         renderer/camera.cpp renderer/isa.cpp renderer/prepared_volume.cpp app/settings/settings.cpp
         renderer/io/volume_io.cpp renderer/io/header_probe.cpp renderer/io/dat_reader.cpp
         renderer/io/itk_reader.cpp renderer/io/paraview_tf.cpp app/settings/session.cpp tests/fuzz/fuzz_targets.cpp)
objs=()
pids=()
for s in "${sources[@]}"; do
  o="$out/obj/$(echo "$s" | tr '/' '_').o"
  objs+=("$o")
  if [ ! -f "$o" ] || [ "$s" -nt "$o" ] || [ -n "$(find renderer app/settings tests/fuzz -name '*.h' -newer "$o" -print -quit)" ]; then
    "$cxx" "${flags[@]}" -c "$s" -o "$o" &
    pids+=($!)
    if [ ${#pids[@]} -ge 2 ]; then wait "${pids[0]}"; pids=("${pids[@]:1}"); fi
  fi
done
for p in "${pids[@]}"; do wait "$p"; done

targets=(raw_dat tf_json paraview session headers)
status=0
for t in "${targets[@]}"; do
  "$cxx" "${flags[@]}" -fsanitize=fuzzer "tests/fuzz/${t}_fuzz.cpp" "${objs[@]}" -lz -o "$out/${t}_fuzz"
  mkdir -p "$out/corpus/$t"
  echo "fuzz: $t for ${seconds}s"
  # -rss_limit_mb and -max_len keep every run bounded; -timeout flags hangs.
  if ! (cd "$out" && "./${t}_fuzz" -max_total_time="$seconds" -max_len=4096 -timeout=10 -rss_limit_mb=2048 \
          -print_final_stats=0 "corpus/$t" "../../tests/fuzz/$t" > "$t.log" 2>&1); then
    echo "fuzz: $t FAILED; see $out/$t.log and the crash-* file in $out" >&2
    tail -30 "$out/$t.log" >&2
    status=1
  else
    grep -E "^#[0-9]+.*(DONE|pulse)" "$out/$t.log" | tail -1 || true
  fi
done
exit $status
