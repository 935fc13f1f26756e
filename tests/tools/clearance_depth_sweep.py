#!/usr/bin/env python3
"""The sweep behind map.clearance_column_depth_voxels (docs/pipeline.md "Measured" item 12).

  clearance_depth_sweep.py <build> <datasets-dir> <work-dir> [--depths 0,40,80,120,160]

Skyray mode on the six 300 s drives (medium and deep, seeds 1-3, named as
pipeline_results.py --keep-datasets leaves them: medium-s1-300s, ...), with the
reflector leg's look-down for unobserved column tops at each depth (0: the
detection depth, unobserved_column_depth = 16). Prints one row per depth: CR/WLS
pooled as docs/results-pipeline.md pools (per-seed means summed), the median
|estimated - true| delay per seed and the corrections scored, and the final
false-alarm rates. About 15 s per run; runs already in <work-dir> are reused.
"""
import argparse
import json
import os
import subprocess
import sys


def report(sky, ds, out, cfg):
    rep = os.path.join(out, "rep", "report.json")
    if not os.path.exists(rep):
        for cmd in ([sky, "run", ds, "--config", cfg, "--out", out], [sky, "eval", ds, out, "--out", os.path.join(out, "rep")]):
            r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
            if r.returncode != 0:
                sys.exit(f"clearance_depth_sweep: {' '.join(cmd)}: {r.stderr.strip()}")
    with open(rep) as f:
        return json.load(f)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("build")
    ap.add_argument("datasets")
    ap.add_argument("work")
    ap.add_argument("--depths", default="0,40,80,120,160")
    a = ap.parse_args()
    depths = [int(d) for d in a.depths.split(",")]
    build, data, work = (os.path.abspath(p) for p in (a.build, a.datasets, a.work))
    sky = os.path.join(build, "skyray")
    os.makedirs(work, exist_ok=True)
    print("| leg look-down [voxels] | medium CR/WLS mean (median) | medium delay err [m] (pairs) | medium final FA 0-30 / 30-60 |"
          " deep CR/WLS mean (median) | deep delay err [m] (pairs) | deep final FA 30-60 |")
    print("|---:|---|---|---|---|---|---|")
    for d in depths:
        cfg = os.path.join(work, f"depth{d}.yaml")
        with open(cfg, "w") as f:
            f.write(f"map: {{clearance_column_depth_voxels: {d}}}\n")
        cells = []
        for preset in ("medium", "deep"):
            reps = [report(sky, os.path.join(data, f"{preset}-s{s}-300s"), os.path.join(work, f"{preset}-s{s}-d{d}"), cfg)
                    for s in (1, 2, 3)]
            w = sum(r["methods"]["wls"]["mean_2d_m"] for r in reps)
            c = sum(r["methods"]["cr-wls"]["mean_2d_m"] for r in reps)
            wm = sum(r["methods"]["wls"]["median_2d_m"] for r in reps)
            cm = sum(r["methods"]["cr-wls"]["median_2d_m"] for r in reps)
            cells.append(f"{c / w:.3f} ({cm / wm:.3f})")
            cells.append(" / ".join(f"{r['delay']['median_abs_error_m']:.2f}" for r in reps) + " (" +
                         " / ".join(str(r["delay"]["pairs"]) for r in reps) + ")")

            def fa(k):
                n = sum(r["nlos_detection"][k]["true_los"] for r in reps)
                a = sum(r["nlos_detection"][k]["false_alarms"] for r in reps)
                return f"{100.0 * a / n:.1f} %" if n else "-"
            cells.append(f"{fa(0)} / {fa(1)}" if preset == "medium" else fa(1))
        print(f"| {d} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
