#!/usr/bin/env bash
# Runs a command under a private Xvfb (Debian's ParaView is X11-only: pvbatch needs a display
# even offscreen). -displayfd picks a free display, so parallel tests do not race for one.
set -euo pipefail
dir=$(mktemp -d)
Xvfb -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp 3>"$dir/display" 2>"$dir/xvfb.log" &
xpid=$!
trap 'kill $xpid 2>/dev/null || true; rm -rf "$dir"' EXIT
for _ in $(seq 100); do [ -s "$dir/display" ] && break; sleep 0.1; done
[ -s "$dir/display" ] || { echo "xvfb.sh: Xvfb did not start"; cat "$dir/xvfb.log"; exit 1; }
export DISPLAY=":$(head -1 "$dir/display")"
"$@"
