#!/usr/bin/env python3
"""Checks the generators of docs/performance.md's benchmark sections on
synthetic benchmark outputs: the target verdicts follow the numbers (a figure
over its limit is "not met"), insert+evict is judged per 65 k points, and the
run's provenance is printed from run_info.json (or said to be missing).
Usage: test_bench_tables.py  (exit 0 = pass)."""
import io
import json
import os
import sys
import tempfile
from contextlib import redirect_stdout

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import map_bench_table  # noqa: E402
import pipeline_bench_table  # noqa: E402

FAILS = []


def check(cond, what):
    if not cond:
        FAILS.append(what)


def run(fn, path):
    buf = io.StringIO()
    with redirect_stdout(buf):
        fn(path)
    return buf.getvalue()


def map_summary(insert_ms, points_per_frame, los_us):
    grid = {"epoch_ms": 3.0, "los_us": los_us, "sweep_ms": 0.33, "insert_evict_ms": insert_ms,
            "memory_mb": 101.0, "carve_epoch_ms": 7.7, "points": 200 * points_per_frame, "frames": 200,
            "scene": "medium"}
    kd = {"epoch_ms": 4500.0, "los_us": 4.7, "sweep_ms": 1.4, "insert_evict_ms": 3800.0, "memory_mb": 222.0,
          "points": 200 * points_per_frame, "frames": 200, "scene": "medium"}
    return {"grid": grid, "nanoflann_rebuild": kd,
            "ratios_vs_nanoflann_rebuild": {k: grid[k] / kd[k] for k in ("epoch_ms", "los_us")},
            "grid_voxels": 82061}


with tempfile.TemporaryDirectory() as d:
    p = os.path.join(d, "summary.json")
    # 0.2 ms for 32.5 k points is 0.4 ms per 65 k: not met, although 0.2 <= 0.3.
    with open(p, "w") as f:
        json.dump(map_summary(0.2, 32500, 0.25), f)
    out = run(map_bench_table.main, p)
    check("insert+evict per 65 k stored points <= 0.3 ms: 0.4 (not met)" in out, "insert scaled to 65 k points: " + out)
    check("LOS per ray <= 0.3 us: 0.25 (met)" in out, "LOS verdict met")
    check("epoch queries <= 5 ms: 3 (met)" in out, "epoch verdict")
    check("360 deg sweep <= 0.2 ms: 0.33 (not met)" in out, "sweep verdict not met")
    check("fixed memory <= 110 MB: 101 (met)" in out, "memory verdict")
    check("| grid (skyray defaults) | 3 | 0.25 | 0.33 | 0.2 | 101 |" in out, "grid row: " + out)
    check("commit and load unknown" in out, "missing run_info.json is said")
    with open(p, "w") as f:
        json.dump(map_summary(0.1, 65000, 2.7), f)
    with open(os.path.join(d, "run_info.json"), "w") as f:
        json.dump({"commit": "abc1234", "dirty": True, "date": "2026-12-20", "cpus": 2, "load_before": "0.5",
                   "load_after": "1.9"}, f)
    out = run(map_bench_table.main, p)
    check("built with -O3 -DNDEBUG" in out, "a run_info.json without flags was a Release (-O3) build: " + out)
    with open(os.path.join(d, "run_info.json"), "w") as f:
        json.dump({"commit": "abc1234", "dirty": True, "date": "2026-12-20", "cpus": 2, "flags": "-O2 -DNDEBUG",
                   "load_before": "0.5", "load_after": "1.9"}, f)
    out = run(map_bench_table.main, p)
    check("built with -O2 -DNDEBUG, 2 CPUs" in out, "the recorded flags are printed: " + out)
    check("insert+evict per 65 k stored points <= 0.3 ms: 0.1 (met)" in out, "insert met at 65 k")
    check("LOS per ray <= 0.3 us: 2.7 (not met)" in out, "LOS not met")
    check("at abc1234 with uncommitted changes, 2026-12-20, built with -O2 -DNDEBUG, 2 CPUs, load average 0.5 before and 1.9 after" in out,
          "provenance: " + out)

    def bm(name, ms, **counters):
        b = {"name": name + "/iterations:5", "real_time": ms, "time_unit": "ms"}
        b.update(counters)
        return b

    for epoch_ms, verdict in ((14.0, "met"), (41.0, "NOT met")):
        j = os.path.join(d, "bench_pipeline_epoch.json")
        with open(j, "w") as f:
            json.dump({"context": {"num_cpus": 2}, "benchmarks": [
                bm("BM_PipelineWholeEpoch", epoch_ms, window_frames=200, points_per_frame=66000, sats=30,
                   marched_per_epoch=23, nlos_per_epoch=5.2, insert_ms_per_frame=1.0, process_epoch_ms=4.0),
                bm("BM_PipelineProcessEpoch", 2.5), bm("BM_WlsSolveSameEpoch", 0.05)]}, f)
        out = run(pipeline_bench_table.main, j)
        check(f"Target: whole epoch <= 15 ms: {verdict} ({epoch_ms:.1f} ms" in out, f"pipeline verdict {verdict}: {out}")
        check(f"| whole epoch: 10 frame inserts + process_epoch | {epoch_ms:.2f} | {epoch_ms / 0.05:.0f} |" in out,
              "pipeline ratio to WLS")
        check("at abc1234" in out, "pipeline provenance")

if FAILS:
    print("FAIL:\n  " + "\n  ".join(FAILS))
    sys.exit(1)
print("test_bench_tables: all checks passed")
