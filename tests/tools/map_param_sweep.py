#!/usr/bin/env python3
"""One map parameter swept over the six 300 s drives (docs/pipeline.md "Measured" item 12, docs/map.md).

  map_param_sweep.py <build> <datasets-dir> <work-dir> --key <map key> --values a,b,c

Skyray mode on the six 300 s drives (medium and deep, seeds 1-3, named as
pipeline_results.py --keep-datasets leaves them: medium-s1-300s, ...), with
`map: {<key>: <value>}` as the only configuration change (e.g. --key
clearance_column_depth_voxels --values 0,40,80,120,160: the reflector leg's
look-down for unobserved column tops, 0 being the detection depth). Prints one row per value: CR/WLS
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
                sys.exit(f"map_param_sweep: {' '.join(cmd)}: {r.stderr.strip()}")
    with open(rep) as f:
        return json.load(f)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("build")
    ap.add_argument("datasets")
    ap.add_argument("work")
    ap.add_argument("--key", required=True, help="a key of the map: section, e.g. carve_beams_per_frame")
    ap.add_argument("--values", required=True, help="comma-separated values, one row each")
    ap.add_argument("--top-level", action="store_true", help="a pipeline key (top level of the YAML), not map.<key>")
    a = ap.parse_args()
    if not a.key.replace("_", "").isalnum():
        sys.exit(f"map_param_sweep: --key {a.key!r} is not a config key")
    values = a.values.split(",")
    build, data, work = (os.path.abspath(p) for p in (a.build, a.datasets, a.work))
    sky = os.path.join(build, "skyray")
    os.makedirs(work, exist_ok=True)
    print(f"| {'' if a.top_level else 'map.'}{a.key} | medium CR/WLS mean (median) | medium delay err [m] (pairs) | medium final FA 0-30 / 30-60 |"
          " deep CR/WLS mean (median) | deep delay err [m] (pairs) | deep final FA 30-60 |")
    print("|---:|---|---|---|---|---|---|")
    for v in values:
        cfg = os.path.join(work, f"{a.key}-{v}.yaml")
        with open(cfg, "w") as f:
            f.write(f"{a.key}: {v}\n" if a.top_level else f"map: {{{a.key}: {v}}}\n")
        cells = []
        for preset in ("medium", "deep"):
            reps = [report(sky, os.path.join(data, f"{preset}-s{s}-300s"), os.path.join(work, f"{preset}-s{s}-{a.key}-{v}"), cfg)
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
        print(f"| {v} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
