#!/usr/bin/env python3
"""Markdown table of the map benchmark (bench_map's summary.json, shape in
../shared/docs/cli.md): one row per engine, then the grid's ratios to each
kd-tree peer of the same run, then issue 3's targets judged from the same
numbers and where the run came from (build/bench/run_info.json, written by
`./skyray.sh bench`). Usage: map_bench_table.py build/bench/summary.json

Everything printed is computed from those two files, so `./skyray.sh results`
can regenerate docs/performance.md without losing anything; what each change
gave (paired A/B runs, instruction counts) lives in docs/map.md "Measured"."""
import json
import sys

from bench_provenance import provenance_line

COLS = [("epoch_ms", "epoch ms"), ("los_us", "LOS us/ray"), ("sweep_ms", "sweep ms"),
        ("insert_evict_ms", "insert+evict ms"), ("memory_mb", "memory MB")]
NAMES = {"grid": "grid (skyray defaults)", "nanoflann_rebuild": "nanoflann rebuilt each epoch (paper)",
         "nanoflann_dynamic": "nanoflann dynamic index", "pcl": "PCL KdTreeFLANN"}


def cell(v):
    if v is None:
        return ""
    return f"{v:.3g}" if abs(v) < 100 else f"{v:.0f}"


# Issue 3, Done-when 3: the grid's targets on one core. insert+evict is per
# 65 k points, counted as the points the window stores (returns after the ground
# band and range filters: conservative, the insert also reads the dropped ones), so
# its figure is scaled to 65 k before judging.
TARGETS = [("epoch_ms", "epoch queries", 5.0, "ms"), ("los_us", "LOS per ray", 0.3, "us"),
           ("sweep_ms", "360 deg sweep", 0.2, "ms"), ("insert_evict_65k_ms", "insert+evict per 65 k stored points", 0.3, "ms"),
           ("carve_epoch_ms", "carving per 1 Hz epoch", 10.0, "ms"), ("memory_mb", "fixed memory", 110.0, "MB")]


def targets_line(g):
    per_frame = g.get("points", 0) / g["frames"] if g.get("frames") else 0
    vals = dict(g)
    if per_frame > 0 and g.get("insert_evict_ms") is not None:
        vals["insert_evict_65k_ms"] = g["insert_evict_ms"] * 65000.0 / per_frame
    parts = []
    for key, what, limit, unit in TARGETS:
        v = vals.get(key)
        if v is None:
            parts.append(f"{what} <= {limit:g} {unit} (not measured)")
        else:
            parts.append(f"{what} <= {limit:g} {unit}: {cell(v)} ({'met' if v <= limit else 'not met'})")
    return "Targets for the grid (issue 3): " + "; ".join(parts) + "."


def main(path):
    with open(path) as f:
        s = json.load(f)
    engines = [e for e in ("grid", "nanoflann_rebuild", "nanoflann_dynamic", "pcl") if e in s]
    g = s["grid"]
    print(f"Scene: `{g.get('scene', '?')}`, {g.get('frames', 0)} frames, {g.get('points', 0) / 1e6:.2f} M points "
          f"in the window, {s.get('grid_voxels', 0)} voxels. Grid extras: LOS paper mode "
          f"{cell(g.get('los_us_paper_mode'))} us, DDA {cell(g.get('los_us_dda'))} us; carving "
          f"{cell(g.get('carve_epoch_ms'))} ms per 1 Hz epoch (10 frames).")
    print()
    print("| engine | " + " | ".join(c[1] for c in COLS) + " |")
    print("|---|" + "---:|" * len(COLS))
    for e in engines:
        print(f"| {NAMES.get(e, e)} | " + " | ".join(cell(s[e].get(k)) for k, _ in COLS) + " |")
    for peer in ("nanoflann_rebuild", "nanoflann_dynamic", "pcl"):
        r = s.get(f"ratios_vs_{peer}")
        if r:
            print(f"| grid / {NAMES.get(peer, peer)} | " + " | ".join(cell(r.get(k)) for k, _ in COLS) + " |")
    print()
    print(targets_line(g))
    print()
    print(provenance_line(path))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "build/bench/summary.json")
