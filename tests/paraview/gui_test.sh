#!/usr/bin/env bash
# gui_test.sh PLUGIN OUT_DIR [RAW]: the ParaView GUI under Xvfb loads the plugin and shows the
# tauview Volume representation; a screenshot of the screen goes to OUT_DIR/gui.png. Passes
# when the GUI reports the representation in use and the view holds coloured pixels.
set -uo pipefail
plugin=$1 out=$2 raw=${3:-}
mkdir -p "$out"
rm -f "$out/gui.txt" "$out/gui.png"
export TAUVIEW_PLUGIN=$plugin TAUVIEW_RAW=$raw TAUVIEW_GUI_OUT=$out/gui.txt
"$(dirname "$0")/xvfb.sh" bash -c '
  paraview --dr --script="'"$(dirname "$0")"'/gui_script.py" > "'"$out"'/gui.log" 2>&1 &
  pv=$!
  for _ in $(seq 120); do [ -s "$TAUVIEW_GUI_OUT" ] && break; sleep 1; done
  sleep 5  # let the GUI paint the view
  import -window root "'"$out"'/gui.png"
  kill $pv 2>/dev/null; wait $pv 2>/dev/null; true'
cat "$out/gui.txt" 2>/dev/null || { echo "gui_test: the GUI did not run the script"; tail -20 "$out/gui.log"; exit 1; }
grep -q "^representation='\?tauview Volume" "$out/gui.txt" || { echo "gui_test: representation not in use"; exit 1; }
grep -q "tauview Volume" <(grep "^available=" "$out/gui.txt") || { echo "gui_test: not offered"; exit 1; }
# Coloured (non-grey) pixels: the volume, not just the GUI's chrome.
coloured=$(convert "$out/gui.png" -colorspace HSL -channel G -separate -threshold 30% -format "%[fx:mean*w*h]" info:)
echo "gui_test: $coloured saturated pixels in the screenshot"
awk -v c="$coloured" 'BEGIN { exit !(c > 2000) }' || { echo "gui_test: no volume on screen"; exit 1; }
