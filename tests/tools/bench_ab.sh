#!/bin/bash
# bench_ab.sh <rounds> <benchmark-filter> <binary-a> <binary-b>
#
# Wall-time A/B of one Google Benchmark between two builds of the same
# benchmark binary (e.g. bench_map of two commits): the two run alternately,
# one process at a time, <rounds> times each, and it prints every pair, the
# per-pair ratio b/a and the medians. On the shared 2-core VM a single run
# varies by up to 2x; a pair run back to back sees nearly the same machine, so
# the median of the pair ratios is the figure to quote (callgrind_ab.sh gives
# the deterministic instruction counts next to it). docs/map.md quotes it.
# Both run pinned to the last CPU (taskset, when present): unpinned, one
# binary's whole-epoch time spread 26-57 ms on session 21's VM, pinned 26-37.
# Interference only adds time, so the minima are printed next to the medians.
set -euo pipefail
[ $# -eq 4 ] || { echo "usage: $0 <rounds> <filter> <binary-a> <binary-b>" >&2; exit 2; }
rounds=$1; filter=$2; a=$3; b=$4
pin=()
command -v taskset >/dev/null && pin=(taskset -c "$(($(nproc) - 1))")
first_time() {  # first_time <binary>: the first benchmark line's time column
  "${pin[@]}" "$1" --benchmark_filter="$filter" 2>/dev/null | awk '/^BM_/ {print $2; exit}'
}
pairs=()
for _ in $(seq "$rounds"); do
  ta=$(first_time "$a"); tb=$(first_time "$b")
  [ -n "$ta" ] && [ -n "$tb" ] || { echo "bench_ab: no result for filter '$filter'" >&2; exit 1; }
  echo "a $ta  b $tb  b/a $(awk -v x="$ta" -v y="$tb" 'BEGIN {printf "%.3f", y / x}')"
  pairs+=("$ta $tb")
done
printf '%s\n' "${pairs[@]}" | awk '
  function median(v, n,   i, j, t) {
    for (i = 1; i <= n; ++i) for (j = i + 1; j <= n; ++j) if (v[j] < v[i]) { t = v[i]; v[i] = v[j]; v[j] = t }
    return n % 2 ? v[(n + 1) / 2] : (v[n / 2] + v[n / 2 + 1]) / 2
  }
  { ++n; a[n] = $1; b[n] = $2; r[n] = $2 / $1; if (n == 1 || $1 < ma) ma = $1; if (n == 1 || $2 < mb) mb = $2 }
  END { printf "rounds %d: median a %.3f, median b %.3f, median of pair ratios b/a %.3f; min a %.3f, min b %.3f, min ratio b/a %.3f\n", n, median(a, n), median(b, n), median(r, n), ma, mb, mb / ma }'
