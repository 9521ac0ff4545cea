#!/bin/bash
# RMSE over RGB against `--method reference` as d shrinks (docs/lighting.md, "Convergence").
# usage: scripts/convergence.sh TAUVIEW OUTDIR [extra render options, e.g. --ert 0 --shade]
# Renders bonsai 512x512 view 0 of the large scene (threshold 32); the reference is rendered once
# per option set into OUTDIR (about 35 s unlit on the 2-core VM; longer lit).
# Environment: VOLUME, TFFILE (empty: the volume's default TF), SIZE, THRESHOLD (empty: none),
# AZIMUTH, ELEVATION, METHODS, STEPS. ct_head as in docs/lighting.md:
#   VOLUME=../shared/data/ct_head_256x256x113_uint16.raw.gz TFFILE= THRESHOLD= SIZE=256 AZIMUTH=30
set -euo pipefail
B=$1; OUT=$2; shift 2
V=${VOLUME:-../shared/data/bonsai_256x256x256_uint8.raw.gz}
TF=${TFFILE-../shared/tf/bonsai.json}
THR=${THRESHOLD-32}
mkdir -p "$OUT"
common=(--size "${SIZE:-512}" --azimuth "${AZIMUTH:-0}" --elevation "${ELEVATION:-20}")
[ -n "$TF" ] && common+=(--tf "$TF")
[ -n "$THR" ] && common+=(--threshold "$THR")
tag=$(echo "$*" | tr -c 'a-zA-Z0-9.\n' '_')
# The reference ignores ERT (it stops at a translucency of 1e-9) and the table size: one per
# lighting set-up.
args=("$@")
ref_args=()
while [ $# -gt 0 ]; do
  case "$1" in --ert|--table-size) shift 2 ;; *) ref_args+=("$1"); shift ;; esac
done
set -- ${args[@]+"${args[@]}"}
ref_tag=$(echo "${ref_args[*]:-}" | tr -c 'a-zA-Z0-9.\n' '_')
ref="$OUT/reference$ref_tag.pfm"
[ -f "$ref" ] || "$B" render "$V" "${common[@]}" --method reference ${ref_args[@]+"${ref_args[@]}"} -o "$ref" >/dev/null
rmse() {
  python3 - "$1" "$2" <<'PY'
import math, struct, sys
def read(p):
    data = open(p, 'rb').read()
    i = 0
    head = []
    for _ in range(3):
        j = data.index(b'\n', i); head.append(data[i:j]); i = j + 1
    w, h = map(int, head[1].split())
    return struct.unpack('<%df' % (w * h * 3), data[i:i + 12 * w * h])
a, b = read(sys.argv[1]), read(sys.argv[2])
print('%.6f' % math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)) / len(a)))
PY
}
for m in ${METHODS:-standard preint preint-full}; do
  line="$m"
  for d in ${STEPS:-2 1 0.5 0.25 0.125}; do
    img="$OUT/$m-$d$tag.pfm"
    "$B" render "$V" "${common[@]}" --method "$m" --step "$d" "$@" -o "$img" >/dev/null
    line="$line $(rmse "$img" "$ref")"
  done
  echo "$line"
done
