#!/usr/bin/env bash
# Runs the same SPP job on x86-64 and on aarch64 (qemu-user) and requires
# bit-identical ECEF positions (%.17g round-trips doubles). Both builds use
# -fno-associative-math -ffp-contract=off, so IEEE results must not differ.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
HOST=${1:-$ROOT/build}
A64=${2:-$ROOT/build/_a64}
D=${SKYRAY_SHARED_DATA:-$ROOT/../shared/data}/hk-tst-2019-m8t-drive
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
FILES=("$D/COM3_190428_124409.obs" "$D/hksc1180.19n" "$D/hksc1180.19b")
for mode in "rtklib rtklib" "gogps none"; do
  set -- $mode
  "$HOST/skyray" spp "${FILES[@]}" --systems G,C --weighting "$1" --gate "$2" --out "$TMP/h.csv" --ecef "$TMP/h.e" 2>/dev/null
  qemu-aarch64 -L /usr/aarch64-linux-gnu "$A64/skyray" spp "${FILES[@]}" --systems G,C --weighting "$1" --gate "$2" \
    --out "$TMP/a.csv" --ecef "$TMP/a.e" 2>/dev/null
  n=$(($(wc -l < "$TMP/h.e") - 1))
  if ! cmp -s "$TMP/h.e" "$TMP/a.e"; then
    echo "cross_compare: aarch64 and x86-64 positions differ (--weighting $1 --gate $2)" >&2
    diff "$TMP/h.e" "$TMP/a.e" | head -5 >&2
    exit 1
  fi
  echo "cross_compare: --weighting $1 --gate $2: $n epochs, aarch64 == x86-64 bit for bit"
done
