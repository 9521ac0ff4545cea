#!/usr/bin/env bash
# Runs a command under a private Xvfb (Debian's ParaView is X11-only: pvbatch needs a display
# even offscreen). -displayfd picks a free display, so parallel tests do not race for one; the
# server is checked with xdpyinfo before use, and started afresh (up to 3 times) if it does not
# answer. -noreset: by default Xvfb resets whenever its last client disconnects, and a client
# connecting during the reset is refused. MPI ranks open and close test connections at start-up
# (ParaView's rendering-capability check) at unrelated moments, so with 4 ranks one of them now
# and then met a reset: "bad X server connection" and SIGABRT, or a rank reporting no rendering
# ("remote rendering not available") and the others waiting for it in a barrier.
set -euo pipefail
dir=$(mktemp -d)
xpid=
trap '[ -n "$xpid" ] && kill $xpid 2>/dev/null; rm -rf "$dir"' EXIT
for attempt in 1 2 3; do
  : > "$dir/display"
  Xvfb -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp -noreset 3>"$dir/display" 2>"$dir/xvfb.log" &
  xpid=$!
  for _ in $(seq 100); do [ -s "$dir/display" ] && break; sleep 0.1; done
  if [ -s "$dir/display" ]; then
    export DISPLAY=":$(head -1 "$dir/display")"
    for _ in $(seq 50); do xdpyinfo >/dev/null 2>&1 && break 2; sleep 0.1; done
  fi
  kill $xpid 2>/dev/null || true
  xpid=
done
if [ -z "$xpid" ]; then echo "xvfb.sh: Xvfb did not start"; cat "$dir/xvfb.log"; exit 1; fi
"$@"
