#!/usr/bin/env python3
"""The K_w sweep behind skyray mode's K_w = 0.1 (docs/pipeline.md "K_w").

For each K_w, `skyray run --config` (skyray mode with only k_w changed) on the
simulated drives that tests/tools/pipeline_results.py made (same --work folder,
datasets kept with --keep-datasets), `skyray eval`, and one markdown row per
preset: CR-WLS / WLS mean and median (ratio of the seeds' averages, as
pipeline_results.py pools them) and R-WLS / WLS mean.

  tests/tools/kw_sweep.py [--build build] [--work build/pipeline_eval]
      [--presets medium,deep] [--seeds 1,2,3] [--duration-s 300] [--kw 0.75,0.3,0.1,0.02]
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pipeline_results import evaluate  # noqa: E402  (same run/eval/cache rules)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default="build")
    ap.add_argument("--work", default=None)
    ap.add_argument("--presets", default="medium,deep")
    ap.add_argument("--seeds", default="1,2,3")
    ap.add_argument("--duration-s", type=int, default=300)
    ap.add_argument("--kw", default="0.75,0.5,0.3,0.2,0.1,0.05,0.02")
    a = ap.parse_args()
    sky = os.path.abspath(os.path.join(a.build, "skyray"))
    work = os.path.abspath(a.work or os.path.join(a.build, "pipeline_eval"))
    print("| preset | K_w | CR/WLS mean | CR/WLS median | R-WLS/WLS mean |")
    print("|---|---:|---:|---:|---:|")
    for preset in a.presets.split(","):
        for kw in a.kw.split(","):
            cfg = os.path.join(work, f"kw{kw}.yaml")
            with open(cfg, "w") as f:
                f.write(f"k_w: {kw}\n")
            sums = [0.0] * 5
            for seed in a.seeds.split(","):
                ds = os.path.join(work, f"{preset}-s{seed}-{a.duration_s}s")
                if not os.path.exists(os.path.join(ds, "dataset.yaml")):
                    sys.exit(f"kw_sweep: {ds} missing; run pipeline_results.py --keep-datasets first")
                m = evaluate(sky, ds, os.path.join(work, f"{preset}-s{seed}-{a.duration_s}s-kw{kw}"),
                             ["--config", cfg])["methods"]
                for i, v in enumerate((m["wls"]["mean_2d_m"], m["cr-wls"]["mean_2d_m"], m["wls"]["median_2d_m"],
                                       m["cr-wls"]["median_2d_m"], m["r-wls"]["mean_2d_m"])):
                    sums[i] += v
            print(f"| {preset} | {kw} | {sums[1] / sums[0]:.3f} | {sums[3] / sums[2]:.3f} | {sums[4] / sums[0]:.3f} |")


if __name__ == "__main__":
    main()
