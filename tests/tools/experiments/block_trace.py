#!/usr/bin/env python3
"""Where the map's false alarms are blocked (block_trace.sh; not part of the product).

  block_trace.py <dataset> <run-dir> <stderr of the patched run>

The patched classifier prints one DBG line per marched ray, in the order of the
run's sats.csv rows (classes other than BELOW_MASK / NO_EPHEMERIS). For every
map false alarm (truth LOS; NLOS not owed to the residual test) prints the
epoch, satellite, elevation, outcome (1 blocked, 2 unobserved space), the block's
horizontal distance and height from the antenna (the step point of the march),
and the blocking centroid relative to the antenna (map frame). Last line: how
many are blocks within 2.5 m horizontally of the antenna.
"""
import csv
import math
import sys

ds, run, dbg = sys.argv[1:4]
lines = [l.split() for l in open(dbg) if l.startswith("DBG")]
rows = [r for r in csv.DictReader(open(f"{run}/sats.csv")) if r["class"] not in ("BELOW_MASK", "NO_EPHEMERIS")]
if len(lines) != len(rows):
    sys.exit(f"block_trace: {len(lines)} DBG lines but {len(rows)} marched rows: not the same run")
truth = {(r["t"], r["sat"]): r["los"] == "1" for r in csv.DictReader(open(f"{ds}/truth/nlos.csv"))}
src = {(r["t"], r["sat"]): r["source"] for r in csv.DictReader(open(f"{run}/sats_source.csv"))}
near = total = 0
for r, d in zip(rows, lines):
    k = (r["t"], r["sat"])
    if not truth.get(k) or r["class"] in ("LOS", "LOS_DEFAULT") or src.get(k, "") == "residual":
        continue
    el = math.radians(float(r["el_deg"]))
    dist = float(d[6])
    hd, h = dist * math.cos(el), dist * math.sin(el)
    total += 1
    near += d[4] == "1" and hd < 2.5
    print(f"{r['t']} {r['sat']} el {r['el_deg']} outcome {d[4]} block {hd:.2f} m out, {h:.2f} m up; "
          f"centroid - antenna {d[10]} {d[11]} {d[12]}")
print(f"map false alarms {total}, blocked within 2.5 m horizontally of the antenna {near}")
