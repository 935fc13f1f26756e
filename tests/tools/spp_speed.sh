#!/usr/bin/env bash
# Times `skyray spp` against `rnx2rtkp` on the TST 2019 drive (1760 epochs, GPS+BDS,
# same settings), alternating A B A B ... as whole processes, and prints medians and
# the median of the per-pair ratios. Usage: tests/tools/spp_speed.sh [build-dir] [runs]
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=${1:-$ROOT/build}
RUNS=${2:-11}
D=${SKYRAY_SHARED_DATA:-$ROOT/../shared/data}/hk-tst-2019-m8t-drive
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
FILES=("$D/COM3_190428_124409.obs" "$D/hksc1180.19n" "$D/hksc1180.19b")
sky() { "$BUILD/skyray" spp "${FILES[@]}" --systems G,C --weighting rtklib --gate rtklib --out "$TMP/s.csv" 2>/dev/null; }
rtk() { rnx2rtkp -k "$D/spp.conf" -p 0 -m 15 -o "$TMP/r.pos" "${FILES[@]}" 2>/dev/null; }
now() { date +%s.%N; }
sky; rtk  # warm-up (page cache)
: > "$TMP/t"
for ((i = 0; i < RUNS; i++)); do
  a=$(now); sky; b=$(now); rtk; c=$(now)
  echo "$a $b $c" >> "$TMP/t"
done
python3 - "$TMP/t" "$RUNS" <<'PY'
import statistics, sys
rows = [list(map(float, l.split())) for l in open(sys.argv[1])]
sky = [b - a for a, b, c in rows]; rtk = [c - b for a, b, c in rows]
ratio = [s / r for s, r in zip(sky, rtk)]
print(f"| runs | skyray spp median [s] | rnx2rtkp median [s] | ratio skyray/rnx2rtkp (median of pairs) | min..max ratio |")
print(f"|---:|---:|---:|---:|---:|")
print(f"| {sys.argv[2]} | {statistics.median(sky):.3f} | {statistics.median(rtk):.3f} | {statistics.median(ratio):.3f} | {min(ratio):.3f}..{max(ratio):.3f} |")
PY
