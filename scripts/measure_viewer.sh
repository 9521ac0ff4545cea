#!/usr/bin/env bash
# Measures what the viewer adds to a frame, in a real window under Xvfb (1280x800): opens VOLUME,
# renders N new views (the O key: perspective / orthographic, a new full frame each time) and reads
# each frame's render time from --frame-log, drags for 2 s in the view (governed frames, then
# refinement); then the viewer's CPU use while idle. Prints the
# median render_ms, the idle CPU (% of one core) and where the screenshot is.
# Usage: scripts/measure_viewer.sh TAUVIEW VOLUME OUTDIR [N] [extra viewer options...]
set -euo pipefail
TAUVIEW=$1 VOLUME=$2 OUT=$3 N=${4:-8}
shift 4 || shift $#
mkdir -p "$OUT"
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done; }
trap cleanup EXIT
exec 3> "$OUT/displayfd"
Xvfb -displayfd 3 -screen 0 1280x800x24 -nolisten tcp -noreset > "$OUT/xvfb.log" 2>&1 &
pids+=($!)
exec 3>&-
for _ in $(seq 100); do [ -s "$OUT/displayfd" ] && break; sleep 0.1; done
export DISPLAY=":$(head -n1 "$OUT/displayfd" | tr -d '[:space:]')"
rm -f "$OUT/frames.csv"
"$TAUVIEW" "$VOLUME" --no-ini --window 1280x800 --frame-log "$OUT/frames.csv" "$@" > "$OUT/viewer.log" 2>&1 &
viewer=$!
pids+=($viewer)
wid=$(timeout 30 xdotool search --sync --name '^tauview' | head -n1)
for _ in $(seq 300); do case "$(xdotool getwindowname "$wid")" in "tauview — "*) break ;; esac; sleep 0.2; done
rows() { echo $(( $(wc -l < "$OUT/frames.csv") - 1 )); }
wait_rows() { local want=$1; for _ in $(seq 600); do [ "$(rows)" -ge "$want" ] && return 0; sleep 0.1; done; echo "timeout waiting for frame $want" >&2; return 1; }
wait_rows 1
sleep 1
xdotool mousemove 300 400
# CPU seconds per thread group: the UI thread, Mesa's llvmpipe threads (the UI's GL), the rest
# (render thread, worker pool, loader).
cpu() {
  python3 - "$viewer" <<'PY'
import os, sys
pid = sys.argv[1]; hz = os.sysconf("SC_CLK_TCK"); g = {"ui": 0.0, "gl": 0.0, "render": 0.0}
for tid in os.listdir(f"/proc/{pid}/task"):
    try: st = open(f"/proc/{pid}/task/{tid}/stat").read()
    except OSError: continue
    name = st[st.index("(") + 1:st.rindex(")")]; f = st[st.rindex(")") + 2:].split()
    t = (int(f[11]) + int(f[12])) / hz
    g["ui" if tid == pid else "gl" if name.startswith("llvmpipe") else "render"] += t
print(g["ui"], g["gl"], g["render"])
PY
}
c0=$(cpu)
finals() { grep -c ',final,' "$OUT/frames.csv" || true; }
for i in $(seq "$N"); do
  have=$(finals)
  xdotool keydown o; sleep 0.05; xdotool keyup o
  for _ in $(seq 600); do [ "$(finals)" -gt "$have" ] && break; sleep 0.1; done
  sleep 0.3
done
c1=$(cpu)
sleep 1
import -window root "PNG24:$OUT/window.png"
# A 2 s drag in the view (xdotool moves as fast as it can spawn, ~60-100 Hz), then release.
drag_from=$(rows)
xdotool mousemove 250 400 mousedown 1
t_end=$(( $(date +%s%N) + 2000000000 ))
x=250
while [ "$(date +%s%N)" -lt "$t_end" ]; do x=$(( x >= 600 ? 250 : x + 4 )); xdotool mousemove $x 400; done
xdotool mouseup 1
# Until the refinement after the release is final (then the viewer is idle).
for _ in $(seq 600); do [ "$(tail -n1 "$OUT/frames.csv" | cut -d, -f6)" = final ] && break; sleep 0.1; done
sleep 1
xdotool mousemove 1279 799
sleep 1
# Idle: CPU seconds of the viewer over 5 s with nothing happening.
ticks() { awk '{print $14 + $15}' "/proc/$viewer/stat"; }
t0=$(ticks); sleep 5; t1=$(ticks)
hz=$(getconf CLK_TCK)
idle=$(python3 -c "print(f'{($t1 - $t0) / $hz / 5 * 100:.1f}')")
python3 - "$OUT/frames.csv" "$idle" "$c0" "$c1" "$N" "$drag_from" <<'PY'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
full = [float(r["render_ms"]) for r in rows[1:] if r["pass"] == "final"]
print(f"frames {len(rows)}; re-rendered full frames {len(full)}: render_ms median {statistics.median(full):.1f} "
      f"(min {min(full):.1f}, max {max(full):.1f}); idle CPU {sys.argv[2]}% of a core")
c0 = [float(x) for x in sys.argv[3].split()]; c1 = [float(x) for x in sys.argv[4].split()]; n = int(sys.argv[5])
d = [1000 * (b - a) / n for a, b in zip(c0, c1)]
print(f"CPU ms per re-rendered frame: UI thread {d[0]:.1f}, llvmpipe {d[1]:.1f}, render threads {d[2]:.1f}")
drag = rows[int(sys.argv[6]):]
inter = [r for r in drag if r["pass"] == "interactive"]
if len(inter) >= 2:
    t = [float(r["t_ms"]) for r in inter]
    gaps = sorted(b - a for a, b in zip(t, t[1:]))
    fps = (len(t) - 1) / (t[-1] - t[0]) * 1000
    scales = sorted(float(r["scale"]) for r in inter)
    print(f"drag: {len(inter)} interactive frames, {fps:.1f} fps displayed, frame interval p50 {statistics.median(gaps):.0f} ms "
          f"p95 {gaps[int(0.95 * (len(gaps) - 1))]:.0f} ms, scale median {statistics.median(scales):.2f} min {scales[0]:.2f}")
    last_input = max(float(r["input_t_ms"]) for r in inter)
    fin = [r for r in drag if r["pass"] == "final"]
    ref = [r for r in drag if r["pass"] == "refine" and float(r["t_ms"]) > t[-1]]
    if ref: print(f"  first refined image {float(ref[0]['t_ms']) - t[-1]:.0f} ms after the last interactive frame")
    if fin: print(f"  final image {float(fin[0]['t_ms']) - t[-1]:.0f} ms after the last interactive frame")
else:
    print(f"drag: {len(drag)} rows, passes {[r['pass'] for r in drag][:10]}")
PY
