#!/bin/bash
# Measures the viewer in a real window (not a test: speed is measured, never asserted; issue 10
# (e), docs/viewer.md "The viewer's own cost"). Starts its own Xvfb, opens VOLUME in a 1280x800
# window (view 875x756), waits for the first final image, then drags across the view with
# xdotool (240 moves at ~120 Hz), releases, and waits 3 s. Prints, from --frame-log and
# /proc/PID/task/*/stat: the governed frames' display interval (median, p95), render time, scale
# and input-to-display latency; the frames after the release; and the CPU time of each of the
# viewer's threads during the drag (the UI thread is the process's main thread) and of Xvfb.
#   usage: tests/e2e/measure_drag.sh TAUVIEW [VOLUME] [OUTDIR]
set -u
TAUVIEW=$(readlink -f "$1")
VOLUME=$(readlink -f "${2:-../shared/data/bonsai_256x256x256_uint8.raw.gz}")
OUT=${3:-$(mktemp -d)}
mkdir -p "$OUT" && cd "$OUT" || exit 1
rm -f frames.csv
exec 3> displayfd
Xvfb -displayfd 3 -screen 0 1280x800x24 -nolisten tcp -noreset > xvfb.log 2>&1 &
xvfb=$!
for _ in $(seq 50); do [ -s displayfd ] && break; sleep 0.1; done
export DISPLAY=:$(head -n1 displayfd)
"$TAUVIEW" "$VOLUME" --no-ini --window 1280x800 --frame-log frames.csv > viewer.log 2>&1 &
viewer=$!
trap 'kill $viewer $xvfb 2> /dev/null' EXIT
wid=$(timeout 60 xdotool search --sync --name '^tauview' | head -n1)
for _ in $(seq 300); do case "$(xdotool getwindowname "$wid")" in "tauview — "*) break ;; esac; sleep 0.2; done
sleep 5  # the first final image
cpu() {
  for t in /proc/$viewer/task/*; do echo "$(basename "$t") $(awk '{print $14 + $15}' "$t/stat") $(tr -d ' ' < "$t/comm")"; done
  echo "xvfb $(awk '{print $14 + $15}' /proc/$xvfb/stat) Xvfb"  # the X server copies each swapped image
}
cpu > cpu_before.txt
moves="mousemove 300 400 mousedown 1"
for i in $(seq 240); do moves="$moves mousemove $((300 + i)) $((400 + i % 3)) sleep 0.0083"; done
t0=$(date +%s.%N)
# shellcheck disable=SC2086
xdotool $moves mouseup 1
t1=$(date +%s.%N)
cpu > cpu_drag.txt
sleep 3
python3 - "$viewer" "$t0" "$t1" << 'PY'
import csv, statistics as st, sys, os
pid, t0, t1 = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
hz = os.sysconf("SC_CLK_TCK")
rows = list(csv.DictReader(open("frames.csv")))
num = lambda s: float(s) if s else None
gov = [r for r in rows if r["pass"] == "interactive"]
t = [num(r["t_ms"]) for r in gov]
iv = sorted(b - a for a, b in zip(t, t[1:]))
if iv:
    print("drag %.2f s: %d governed frames, display interval p50 %.1f ms (%.1f fps), p95 %.1f ms" %
          (t1 - t0, len(gov), st.median(iv), 1000 / st.median(iv), iv[max(0, int(0.95 * len(iv)) - 1)]))
    print("  render ms p50 %.1f, scale p50 %.2f (min %.2f), latency p50 %.1f ms" % (
        st.median(num(r["render_ms"]) for r in gov), st.median(num(r["scale"]) for r in gov),
        min(num(r["scale"]) for r in gov), st.median(num(r["t_ms"]) - num(r["input_t_ms"]) for r in gov if r["input_t_ms"])))
last = t[-1] if t else 0
for r in [r for r in rows if r["pass"] != "interactive" and num(r["t_ms"]) > last][:8]:
    print("  after the last governed frame: %-7s +%6.1f ms (render %.1f ms)" % (r["pass"], num(r["t_ms"]) - last, num(r["render_ms"])))
load = lambda n: dict((l.split()[0], (int(l.split()[1]), l.split()[2])) for l in open(n))
a, b = load("cpu_before.txt"), load("cpu_drag.txt")
total = lp = 0
for tid in sorted((t for t in b if t != "xvfb"), key=int):
    ms = (b[tid][0] - a.get(tid, (0, ""))[0]) * 1000 / hz
    total += ms
    if b[tid][1].startswith("llvmpipe"): lp += ms  # Mesa's own rasteriser threads (LP_NUM_THREADS > 0)
    if ms > 0:
        print("  CPU during the drag, thread %s%s: %.0f ms (%.1f ms per governed frame)" % (
            tid, " (UI)" if tid == pid else " (%s)" % b[tid][1] if b[tid][1].startswith("llvmpipe") else "", ms, ms / max(1, len(gov))))
n = max(1, len(gov))
print("  CPU during the drag, the whole viewer: %.0f ms (%.1f ms per governed frame); llvmpipe's threads %.1f ms per governed frame" % (total, total / n, lp / n))
ms = (b["xvfb"][0] - a["xvfb"][0]) * 1000 / hz
print("  CPU during the drag, Xvfb (the X server): %.0f ms (%.1f ms per governed frame)" % (ms, ms / max(1, len(gov))))
PY
