#!/usr/bin/env python3
"""Markdown table of the map benchmark (bench_map's summary.json, shape in
../shared/docs/cli.md): one row per engine, then the grid's ratios to each
kd-tree peer of the same run. Usage: map_bench_table.py build/bench/summary.json"""
import json
import sys

COLS = [("epoch_ms", "epoch ms"), ("los_us", "LOS us/ray"), ("sweep_ms", "sweep ms"),
        ("insert_evict_ms", "insert+evict ms"), ("memory_mb", "memory MB")]
NAMES = {"grid": "grid (skyray defaults)", "nanoflann_rebuild": "nanoflann rebuilt each epoch (paper)",
         "nanoflann_dynamic": "nanoflann dynamic index", "pcl": "PCL KdTreeFLANN"}


def cell(v):
    if v is None:
        return ""
    return f"{v:.3g}" if abs(v) < 100 else f"{v:.0f}"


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


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "build/bench/summary.json")
