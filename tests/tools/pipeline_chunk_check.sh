#!/usr/bin/env bash
# The LiDAR-aided runner's output must not depend on how its byte streams are
# chunked: the simulated drive (tests/tools/sim_streams.sh) through this build's
# pipeline_replay with 4096-byte and with 7-byte reads, compared bit for bit.
# In the ASan+UBSan build (skyray.sh) this is also the runner's sanitizer run.
#   tests/tools/pipeline_chunk_check.sh <build>
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
B=${1:-$ROOT/build}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
read -r -a S <<< "$("$ROOT/tests/tools/sim_streams.sh" "$B" "$TMP")"
"$B/pipeline_replay" "${S[@]}" --model VLP-16 > "$TMP/a.txt" 2> "$TMP/a.log"
"$B/pipeline_replay" "${S[@]}" --model VLP-16 --chunk 7 > "$TMP/b.txt" 2> /dev/null
n=$(grep -c '^classes' "$TMP/a.txt" || true)
[ "$n" -ge 8 ] || { echo "pipeline_chunk_check: only $n epochs" >&2; cat "$TMP/a.log" >&2; exit 1; }
if ! cmp -s "$TMP/a.txt" "$TMP/b.txt"; then
  echo "pipeline_chunk_check: output depends on the read size" >&2
  diff "$TMP/a.txt" "$TMP/b.txt" | head -6 >&2
  exit 1
fi
echo "pipeline_chunk_check: $n epochs, 7-byte reads == 4096-byte reads bit for bit"
