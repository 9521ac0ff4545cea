#!/usr/bin/env bash
# Installs tauview's build and test dependencies from Debian 12 packages. Idempotent: installs
# only what is missing. Works as root or through sudo.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  zlib1g-dev libpng-dev libgtest-dev libcli11-dev
  libglfw3-dev libgl-dev libglm-dev libimgui-dev libosmesa6-dev
  xvfb xdotool imagemagick x11-utils
)
# Extra package groups for later work are appended by the scripts/setup.d/*.list files; the
# ParaView plugin's (about 250 packages, 4 min) only with TAUVIEW_PARAVIEW=1 (scripts/paraview.list).
lists=("$(dirname "$0")"/setup.d/*.list)
if [ "${TAUVIEW_PARAVIEW:-0}" = "1" ]; then lists+=("$(dirname "$0")/paraview.list"); fi
for list in "${lists[@]}"; do
  [ -f "$list" ] || continue
  while read -r p; do
    case "$p" in ''|'#'*) ;; *) packages+=("$p") ;; esac
  done < "$list"
done

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
