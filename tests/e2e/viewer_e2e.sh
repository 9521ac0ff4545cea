#!/usr/bin/env bash
# End-to-end test of the viewer in a real window: starts its own Xvfb (a free display chosen by
# Xvfb itself via -displayfd), then
#   1. without DISPLAY the viewer fails with one clear line (exit 1);
#   2. `--screenshot` renders and saves the window; the UI chrome (side panel, menu bar, status
#      line) and the volume are on it; a method change on the command line changes the image;
#      `--table-size`, `--range` and `--session` reach the scene that is rendered (the line
#      --screenshot prints comes from the baked tables); bad scenes and volumes fail with one line;
#   3. the running viewer is driven with xdotool: a left drag in the view rotates the volume
#      (view area differs, panel unchanged) and --frame-log has its shape (a header, one row per
#      displayed frame, interactive frames during the drag, a final one after), a click in the TF
#      plot adds a point (image changes),
#      Ctrl+Z undoes it (image back); a volume that fails to open (File > Open, Ctrl+O) shows an
#      error and keeps the previous volume; a good one opens; a file dropped on the window (XDND)
#      opens; screenshots with `import -window root`;
#   4. HiDPI: with Xft.dpi 192 the window, fonts and panels are laid out at twice the scale.
# Usage: viewer_e2e.sh TAUVIEW UI_IMAGE_CHECK XDND_DROP OUTDIR. Everything is bounded by
# timeouts; Xvfb and the viewer are killed on exit. Works as root with no window manager.
set -euo pipefail
TAUVIEW=$1 CHECK=$2 DROP=$3 OUT=$4
# Mesa and X11 keep allocations until exit; LeakSanitizer (the ASan pass) would fail the viewer.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0}
rm -rf "$OUT" && mkdir -p "$OUT"
cd "$OUT"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
step() { echo "--- $*"; }

# The window: 800x560 at 0,0 (no window manager). Layout: view x < 395, side panel x >= 400,
# menu bar y < 24, status line at the bottom.
W=800 H=560
VIEW="10 40 385 520"
PANEL="410 40 790 520"
MENU="0 0 300 20"
common=(--no-ini --window ${W}x${H} --threads 2)

step "no DISPLAY: one clear line, exit 1"
set +e
msg=$(env -u DISPLAY -u WAYLAND_DISPLAY timeout 20 "$TAUVIEW" builtin:ramp 2>&1)
rc=$?
set -e
[ $rc -eq 1 ] || fail "exit code $rc without DISPLAY (want 1): $msg"
[ "$(printf '%s\n' "$msg" | wc -l)" -eq 1 ] || fail "more than one line: $msg"
case "$msg" in *DISPLAY*"tauview render"*) ;; *) fail "unclear message: $msg" ;; esac
echo "$msg"

step "start Xvfb"
exec 3> "$OUT/displayfd"
Xvfb -displayfd 3 -screen 0 1280x800x24 -nolisten tcp -noreset > "$OUT/xvfb.log" 2>&1 &
pids+=($!)
exec 3>&-
for _ in $(seq 100); do [ -s "$OUT/displayfd" ] && break; sleep 0.1; done
[ -s "$OUT/displayfd" ] || fail "Xvfb did not start: $(cat "$OUT/xvfb.log")"
export DISPLAY=":$(head -n1 "$OUT/displayfd" | tr -d '[:space:]')"
echo "DISPLAY=$DISPLAY"

shot() { import -window root "PNG24:$1"; }
check() { echo -n "  $1 ${*:2}: "; "$CHECK" "$@"; }

step "--screenshot: chrome and volume present"
timeout 120 "$TAUVIEW" builtin:marschner-lobb "${common[@]}" --step 1 --screenshot a.png --save-render a_render.png \
  --frames 3 || fail "--screenshot run failed"
check lit a.png $PANEL 100 0.02 || fail "side panel looks empty"
check lit a.png $MENU 100 0.01 || fail "menu bar looks empty"
check lit a.png 0 $((H - 16)) 380 $H 100 0.01 || fail "status line looks empty"
check lit a.png $VIEW 40 0.05 || fail "no volume in the view"
[ -s a_render.png ] || fail "--save-render wrote nothing"

step "--method standard changes the image"
timeout 120 "$TAUVIEW" builtin:marschner-lobb "${common[@]}" --step 1 --method standard --screenshot b.png \
  || fail "--screenshot run failed"
check differ a.png b.png $VIEW 0.3 || fail "method change did not change the image"
check same a.png b.png $PANEL 2 || fail "the panel changed more than the method combo"

# The line --screenshot prints describes the scene that was rendered (from its baked tables).
expect_line() {  # expect_line LOG PATTERN...
  local log=$1 p
  shift
  for p in "$@"; do grep -q -- "$p" "$log" || fail "'$p' not in: $(cat "$log")"; done
}
step "--table-size, --range and --session reach the rendered scene"
timeout 120 "$TAUVIEW" builtin:marschner-lobb "${common[@]}" --step 1 --method preint --table-size 4096 --range 40,200 \
  --screenshot c.png > c.log || fail "--table-size run failed: $(cat c.log)"
expect_line c.log "table 4096" "window 40\.\.200" "method preint"
check differ a.png c.png $VIEW 0.3 || fail "--range 40,200 did not change the image"
cat > s.json <<'JSON'
{"volume": "builtin:marschner-lobb", "method": "preint-exact", "step": 0.75, "table_size": 1024,
 "window": [20, 220], "camera": {"orientation": [0.92388, 0.0, 0.38268, 0.0], "zoom": 1.1}}
JSON
timeout 120 "$TAUVIEW" --session s.json "${common[@]}" --screenshot d.png > d.log || fail "--session run failed: $(cat d.log)"
expect_line d.log "volume builtin:marschner-lobb" "method preint-exact" "step 0.75" "table 1024" "window 20\.\.220"
timeout 120 "$TAUVIEW" --session s.json "${common[@]}" --method standard --screenshot e.png > e.log || fail "--session override failed"
expect_line e.log "method standard" "table 1024"

step "bad scenes and volumes: one line, exit 1, no waiting"
expect_fail() {  # expect_fail FRAGMENT ARGS...
  local frag=$1 msg rc
  shift
  set +e
  msg=$(timeout 60 "$TAUVIEW" "$@" 2>&1 >/dev/null)
  rc=$?
  set -e
  [ $rc -eq 1 ] || fail "exit code $rc for $* (want 1): $msg"
  [ "$(printf '%s\n' "$msg" | wc -l)" -eq 1 ] || fail "more than one line for $*: $msg"
  case "$msg" in "tauview: "*"$frag"*) echo "  $msg" ;; *) fail "unclear message for $*: $msg" ;; esac
}
expect_fail "preint-full needs a table size of 256 or 1024" builtin:ramp "${common[@]}" --method preint-full --table-size 4096 \
  --screenshot x.png
expect_fail "no such file" /nonexistent/v.raw --dims 4,4,4 "${common[@]}" --screenshot x.png
expect_fail "--range" builtin:ramp "${common[@]}" --range 9,3 --screenshot x.png
echo '{"opacity": [[0, 0.5], [10, 1.5]], "color": [[0, 1, 1, 1]]}' > bad_tf.json
expect_fail "opacity point 1 has opacity" builtin:ramp "${common[@]}" --tf bad_tf.json --screenshot x.png

step "no VOLUME opens the default built-in volume"
timeout 120 "$TAUVIEW" --no-ini --window ${W}x${H} --threads 2 --screenshot f.png > f.log || fail "default volume run failed"
expect_line f.log "volume builtin:knot"
check lit f.png $VIEW 40 0.05 || fail "no default volume in the view"

step "the window size persists in the layout file"
timeout 120 "$TAUVIEW" builtin:ramp --ini layout.ini --window 700x500 --threads 2 --screenshot g.png > /dev/null \
  || fail "--ini run failed"
grep -q "WindowSize=700,500" layout.ini || fail "layout.ini holds no window size: $(cat layout.ini)"
grep -q "PanelWidth=400" layout.ini || fail "layout.ini holds no side panel width: $(cat layout.ini)"
timeout 120 "$TAUVIEW" builtin:ramp --ini layout.ini --threads 2 --screenshot h.png > /dev/null || fail "second --ini run failed"
png_size() { python3 -c "import struct,sys;d=open(sys.argv[1],'rb').read(24);print(*struct.unpack('>II',d[16:24]),sep='x')" "$1"; }
[ "$(png_size h.png)" = "700x500" ] || fail "the saved window size was not restored: $(png_size h.png)"

step "interactive: drag rotates, TF click edits, Ctrl+Z undoes"
# TAUVIEW_UI_CHECK=1: each UI frame drawn from the cached panels is also drawn whole and compared
# (ui/window_composer.h); the check at the end of this run fails on any difference.
TAUVIEW_UI_CHECK=1 timeout 300 "$TAUVIEW" builtin:marschner-lobb "${common[@]}" --step 1 --frame-log frames.csv \
  > viewer.log 2>&1 &
viewer=$!
pids+=($viewer)
wid=$(timeout 30 xdotool search --sync --name '^tauview' | head -n1) || fail "no viewer window"
# The title names the volume once it has loaded (on a background thread).
for _ in $(seq 150); do
  title=$(xdotool getwindowname "$wid")
  case "$title" in "tauview — "*) break ;; esac
  sleep 0.2
done
echo "  window title: $title"
case "$title" in "tauview — "*marschner-lobb*) ;; *) fail "title '$title'" ;; esac

# Waits until the view area is unchanged across two screenshots 0.5 s apart (rendering done).
settle() {
  local prev="$1.prev.png" i
  shot "$prev"
  for i in $(seq 80); do
    sleep 0.5
    shot "$1"
    if "$CHECK" same "$prev" "$1" $VIEW 0 > /dev/null && "$CHECK" lit "$1" $VIEW 40 0.02 > /dev/null; then
      return 0
    fi
    mv "$1" "$prev"
  done
  fail "view did not settle ($1)"
}
settle before.png
xdotool mousemove 150 280 mousedown 1
for x in 170 190 210 230 250 270; do xdotool mousemove $x 285; sleep 0.05; done
xdotool mouseup 1
settle after_drag.png
check differ before.png after_drag.png $VIEW 0.5 || fail "drag did not rotate the volume"
check lit after_drag.png $PANEL 100 0.02 || fail "panel gone after the drag"

step "--frame-log: one row per displayed frame, the drag's frames carry its input"
# The shape, not the speed: the header, then rows whose fields parse, display times that grow,
# input times not after their frame, frames made while the drag moved, and a final image.
python3 - frames.csv <<'PY' || fail "frames.csv: $(head -c 2000 frames.csv)"
import sys
lines = open(sys.argv[1]).read().splitlines()
assert lines[0] == "t_ms,input_t_ms,render_ms,scale,step,pass,cancelled", lines[0]
rows = [l.split(",") for l in lines[1:]]
assert len(rows) >= 3, f"{len(rows)} rows"
prev = -1.0
for r in rows:
    assert len(r) == 7, r
    t, inp, ms, scale, step, pas, canc = r
    t = float(t); assert t > prev, f"t_ms {t} after {prev}"; prev = t
    if inp: assert 0 <= float(inp) <= t, r
    # A final row may take 0 ms: when the last governed frame was already full quality, the
    # loop shows it as the final image without rendering it again.
    assert (float(ms) > 0 or (pas == "final" and float(ms) == 0)) and 0 < float(scale) <= 1 and float(step) > 0, r
    assert pas in ("interactive", "refine", "final"), r
    assert int(canc) >= 0, r
assert rows[0][1] == "", "the first frame reflects no input"
with_input = [r for r in rows if r[1]]
assert with_input, "no frame reflects the drag"
assert any(r[5] == "interactive" for r in with_input), "no interactive frame during the drag"
assert rows[-1][5] == "final" and float(rows[-1][3]) == 1, f"last row {rows[-1]}"
print(f"  frames.csv: {len(rows)} rows, {len(with_input)} after input, "
      f"{sum(r[5] == 'interactive' for r in rows)} interactive, last {rows[-1][5]}")
PY

# A click high in the TF plot, at a low data value: adds an opaque opacity point.
# (Press and release in separate frames: under Xvfb a bare `click` can land in one poll.)
xdotool mousemove 520 235
sleep 0.3
xdotool mousedown 1
sleep 0.3
xdotool mouseup 1
xdotool mousemove 200 600  # off the window: no tooltip over the plot
settle after_tf.png
check differ after_drag.png after_tf.png $VIEW 0.5 || fail "TF click did not change the image"
# No window manager: keys go to the window under the pointer (X focus PointerRoot).
xdotool mousemove 200 300
sleep 0.2
# ImGui 1.86 samples key state per frame: hold the keys across frames.
xdotool keydown ctrl keydown z
sleep 0.3
xdotool keyup z keyup ctrl
settle after_undo.png
check same after_drag.png after_undo.png $VIEW 0.5 || fail "Ctrl+Z did not restore the image"

step "resizing the window resizes the layout and the render target"
xdotool windowsize "$wid" 1000 700
sleep 0.5
xdotool mousemove 1200 780  # off the window
VIEW="10 40 580 680"
settle after_resize.png
check lit after_resize.png 610 40 990 660 100 0.02 || fail "side panel did not follow the window"
# The new space: right of where the old view ended (x 385). Checked as a band the whole new
# height, since the volume's place in it moves with the method and the default TF.
check lit after_resize.png 386 40 580 680 40 0.05 || fail "the view did not grow into the new space"
PANEL="610 40 990 660"

# Keys held across frames (ImGui 1.86 samples key state once per frame).
press() { xdotool keydown "$@"; sleep 0.3; local k; for k in $(printf '%s\n' "$@" | tac); do xdotool keyup "$k"; done; sleep 0.2; }
wait_title() {  # wait_title GLOB: until the window title matches
  local i
  for i in $(seq 100); do
    title=$(xdotool getwindowname "$wid")
    case "$title" in $1) return 0 ;; esac
    sleep 0.2
  done
  fail "title '$title' never matched '$1'"
}
open_dialog() {  # File > Open through Ctrl+O: replace the path field and press Enter
  press ctrl o
  press ctrl a
  xdotool type --delay 30 "$1"
  press Return
}

step "a volume that fails to open shows an error and keeps the previous one"
open_dialog /nonexistent/missing_8x8x8_uint8.raw
sleep 1
shot error.png
check differ after_resize.png error.png 200 200 600 400 2 || fail "no error dialog"
title=$(xdotool getwindowname "$wid")
case "$title" in "tauview — "*marschner-lobb*) ;; *) fail "title changed to '$title' after a failed load" ;; esac
press Escape
xdotool mousemove 200 600
settle after_error.png
check same after_resize.png after_error.png $VIEW 0.5 || fail "the previous volume is not shown after the failed load"
check differ after_resize.png after_error.png $PANEL 0.05 || fail "the panel does not show the load error"

step "File > Open opens a good volume"
xdotool mousemove 200 300
open_dialog builtin:ramp
wait_title "tauview — *ramp*"
xdotool mousemove 200 600
settle after_open.png
check differ after_error.png after_open.png $VIEW 0.5 || fail "the opened volume is not shown"

step "a file dropped on the window opens"
# An 8^3 uint8 cube of 200s in 16^3 zeros, named so the viewer can guess dims and type.
python3 -c "
import sys
n=16
sys.stdout.buffer.write(bytes(200 if all(4<=c<12 for c in (x,y,z)) else 0 for z in range(n) for y in range(n) for x in range(n)))
" > "$OUT/cube_16x16x16_uint8.raw"
timeout 20 "$DROP" "$wid" 200 300 "$OUT/cube_16x16x16_uint8.raw" || fail "the window did not take the drop"
wait_title "tauview — cube_16x16x16_uint8.raw"
xdotool mousemove 200 600
settle after_drop.png
check differ after_open.png after_drop.png $VIEW 0.5 || fail "the dropped volume is not shown"

step "wheel zooms, R resets the view"
xdotool mousemove 200 300
sleep 0.2
xdotool click 4 && sleep 0.1 && xdotool click 4 && sleep 0.1 && xdotool click 4
settle after_zoom.png
check differ after_drop.png after_zoom.png $VIEW 0.5 || fail "the wheel did not zoom"
press r
settle after_reset.png
check same after_drop.png after_reset.png $VIEW 0.5 || fail "R did not reset the view"

step "O toggles the projection, a right drag pans, L changes only the histogram"
press o
settle after_ortho.png
check differ after_reset.png after_ortho.png $VIEW 0.5 || fail "O did not change the projection"
press o
settle after_persp.png
check same after_reset.png after_persp.png $VIEW 0.5 || fail "O twice did not restore the image"
xdotool mousemove 200 300 mousedown 3
for x in 220 240 260 280; do xdotool mousemove $x 300; sleep 0.05; done
xdotool mouseup 3
settle after_pan.png
check differ after_reset.png after_pan.png $VIEW 0.5 || fail "a right drag did not pan"
press r
settle after_reset2.png
check same after_reset.png after_reset2.png $VIEW 0.5 || fail "R did not undo the pan"
press l
xdotool mousemove 200 600
settle after_linear.png
# The cube has two values: one histogram bar changes height (log: 0.76 of the top; linear: 0.14).
check differ after_reset.png after_linear.png 610 210 980 410 0.01 || fail "L did not change the histogram"
check same after_reset.png after_linear.png $VIEW 0.5 || fail "L changed the rendered image"
xdotool mousemove 200 300
press l

step "Ctrl+P saves the render, F12 the window"
rm -f render.png tauview_window_001.png
press ctrl p
press Return  # default path render.png
press F12     # tauview_window_001.png
for _ in $(seq 50); do [ -s render.png ] && [ -s tauview_window_001.png ] && break; sleep 0.1; done
# The view is the window less the 400-unit side panel and the 5-unit splitter: 595 pixels wide.
case "$(png_size render.png)" in 595x*) ;; *) fail "render.png is $(png_size render.png) (want 595 wide)" ;; esac
[ "$(png_size tauview_window_001.png)" = "1000x700" ] || fail "the window PNG is $(png_size tauview_window_001.png)"

step "Ctrl+S saves the TF on screen"
rm -f transfer_function.json
press ctrl s
press Return  # the dialog's default path: transfer_function.json in the current folder
for _ in $(seq 50); do [ -s transfer_function.json ] && break; sleep 0.1; done
[ -s transfer_function.json ] || fail "Ctrl+S wrote no transfer_function.json"
# Nothing was edited since the drop: the saved TF renders as the volume's default TF does.
timeout 60 "$TAUVIEW" render "$OUT/cube_16x16x16_uint8.raw" --dims 16,16,16 --tf transfer_function.json --size 64 \
  -o tf_saved.png || fail "the saved TF does not load: $(cat transfer_function.json)"
timeout 60 "$TAUVIEW" render "$OUT/cube_16x16x16_uint8.raw" --dims 16,16,16 --size 64 -o tf_default.png
check lit tf_default.png 0 0 64 64 40 0.05 || fail "the default TF shows nothing"
check same tf_default.png tf_saved.png 0 0 64 64 0.5 || fail "the saved TF is not the one on screen"

step "the data window field changes the table's range; Ctrl+Z restores it"
xdotool mousemove 200 600
settle before_window.png
xdotool mousemove 660 471 mousedown 1
sleep 0.2
xdotool mouseup 1
press ctrl a
xdotool type --delay 30 100
press Return
xdotool mousemove 200 600
settle after_window.png
check differ before_window.png after_window.png $VIEW 0.5 || fail "a data window of 100..255 did not change the image"
xdotool mousemove 200 300
press ctrl z
xdotool mousemove 200 600
settle after_window_undo.png
check same before_window.png after_window_undo.png $VIEW 0.5 || fail "Ctrl+Z did not restore the data window"
xdotool mousemove 200 300

# The File menu at 1000x700: File at (25, 11); its items 21 pixels apart.
click_at() { xdotool mousemove "$1" "$2"; sleep 0.2; xdotool mousedown 1; sleep 0.2; xdotool mouseup 1; sleep 0.3; }
open_builtin_ramp() {  # File > Built-in volumes > ramp (sideways first, so the submenu stays open)
  click_at 25 11
  xdotool mousemove 67 61
  sleep 0.4
  xdotool mousemove 300 61
  sleep 0.3
  click_at 282 103
}
session_dialog() {  # session_dialog load|save PATH
  click_at 25 11
  if [ "$1" = load ]; then click_at 62 88; else click_at 62 109; fi
  press ctrl a
  xdotool type --delay 30 "$2"
  press Return
}

step "File > Built-in volumes opens one; a session whose volume fails changes nothing"
open_builtin_ramp
wait_title "tauview — *ramp*"
xdotool mousemove 200 600
settle after_builtin.png
check same after_open.png after_builtin.png $VIEW 0.5 || fail "builtin:ramp from the menu is not the ramp at its home view"
echo '{"volume": "/nonexistent/gone_8x8x8_uint8.raw", "camera": {"zoom": 3}}' > gone.json
session_dialog load gone.json
sleep 1
shot gone_error.png
check differ after_builtin.png gone_error.png 200 200 600 400 2 || fail "no error for the session's missing volume"
press Escape
xdotool mousemove 200 600
settle after_gone.png
check same after_builtin.png after_gone.png $VIEW 0.5 || fail "a session with a missing volume changed the view"
# The failed session is dropped: the next volume opens with its own defaults, not zoomed.
open_builtin_ramp
sleep 1
xdotool mousemove 200 600
settle after_builtin2.png
check same after_builtin.png after_builtin2.png $VIEW 0.5 || fail "the failed session was applied to the next volume"

step "File > Save session, then Load session restores it with its camera"
rm -f session.json
session_dialog save session.json
for _ in $(seq 50); do [ -s session.json ] && break; sleep 0.1; done
grep -q '"volume": *"builtin:ramp"' session.json || fail "session.json does not name the volume: $(cat session.json)"
python3 -c "
import json; s = json.load(open('session.json')); s['camera']['zoom'] = 2.5; json.dump(s, open('zoomed.json', 'w'))"
session_dialog load zoomed.json
sleep 1
xdotool mousemove 200 600
settle after_session.png
check differ after_builtin.png after_session.png $VIEW 0.5 || fail "loading a zoomed session did not zoom"
session_dialog load session.json
sleep 1
xdotool mousemove 200 600
settle after_session2.png
check same after_builtin.png after_session2.png $VIEW 0.5 || fail "loading the saved session did not restore the view"

step "F1 shows the keyboard and mouse help"
press F1
sleep 0.5
shot help.png
check differ after_session2.png help.png 250 150 750 550 2 || fail "F1 showed no help window"

kill -0 "$viewer" || fail "viewer died: $(cat viewer.log)"
kill "$viewer"
wait "$viewer" 2>/dev/null || true

step "the cached UI: every composed frame equals a whole redraw"
# Over everything above (drags, hovers, TF clicks, dialogs, menus, resize): a panel change the
# cache missed, or a view not drawn over it, would differ from the whole redraw.
if grep -q "pixels differ" viewer.log; then fail "composed UI frames differ: $(grep -m3 'pixels differ' viewer.log)"; fi
grep -q "ui check: .* composed frames, all equal" viewer.log || fail "no composed UI frame was checked: $(tail -5 viewer.log)"
echo "  $(grep 'ui check: .* composed frames' viewer.log | tail -1)"

step "a 512^3 uint16 volume loads on a background thread: the progress bar moves"
# 256 MiB of zeros as a sparse file (no disk used); the name gives dims and type.
truncate -s 268435456 big_512x512x512_uint16.raw
"$TAUVIEW" big_512x512x512_uint16.raw "${common[@]}" > big.log 2>&1 &
big=$!
pids+=($big)
# This process's own window: the interactive viewer's may not have closed yet (ASan exits slowly).
wid=$(timeout 30 xdotool search --sync --all --pid "$big" --name '^tauview' | head -n1) || fail "no viewer window for the large volume"
shots=0 moves=0
for i in $(seq 600); do
  title=$(xdotool getwindowname "$wid")
  case "$title" in "tauview — "*) break ;; esac
  shot "load_$i.png"
  shots=$((shots + 1))
  # The Volume section's progress bar (and its percentage) changed since the last screenshot.
  if [ "$i" -gt 1 ] && "$CHECK" differ "load_$((i - 1)).png" "load_$i.png" 410 83 775 105 0.5 > /dev/null; then
    moves=$((moves + 1))
  fi
done
case "$title" in "tauview — big_512x512x512_uint16.raw") ;; *) fail "the large volume did not open: '$title'" ;; esac
echo "  $shots screenshots while loading, the bar moved $moves times"
# A load on the UI thread would freeze the window: the bar would not move until it was over.
if [ "$shots" -ge 4 ]; then
  [ "$moves" -ge 2 ] || fail "the progress bar did not move while the large volume loaded"
else
  echo "  (loaded too fast to watch: not judged)"
fi
kill "$big"
rm -f big_512x512x512_uint16.raw

step "HiDPI: Xft.dpi 192 doubles the window, the fonts and the panels"
# GLFW reads the content scale from Xft.dpi in the root window's resources, as desktops set it.
xprop -root -f RESOURCE_MANAGER 8s -set RESOURCE_MANAGER "Xft.dpi: 192"
timeout 120 "$TAUVIEW" builtin:marschner-lobb --no-ini --window 640x400 --threads 2 --step 1 --screenshot hidpi.png \
  > hidpi.log || fail "HiDPI run failed: $(cat hidpi.log)"
xprop -root -remove RESOURCE_MANAGER
# 640x400 screen units at scale 2 are 1280x800 pixels; the side panel is 400 units = 800 px,
# clamped to 60% of the width (768 px), so the view is 1280 - 768 - 10 (splitter) = 502 px.
expect_line hidpi.log "ui scale 2" "render 502x"
size=$(png_size hidpi.png)
[ "$size" = "1280x800" ] || fail "HiDPI window is $size (want 1280x800)"
check lit hidpi.png 20 80 480 700 40 0.05 || fail "no volume in the HiDPI view"
check lit hidpi.png 530 60 1270 700 100 0.02 || fail "HiDPI side panel looks empty"
echo "PASS"
