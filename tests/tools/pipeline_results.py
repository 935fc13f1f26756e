#!/usr/bin/env python3
"""Issue-5 evaluation of the LiDAR-aided pipeline on simulated drives.

For every preset and seed: simulate (cached), `skyray run` in skyray mode, paper
mode, with the truth labels (--nlos-oracle) and in skyray mode with the true
poses (`truthpose`: noise-free AHRS and odometry, to show what the simulator's
odometry drift and AHRS heading bias cost) and the delay oracle (`delays`: true
labels and true delays, --nlos-oracle-delays: the bound of perfect correction;
its WLS column is the skyray run's, since every method of that run sees the
corrected pseudoranges) and `resonly` (every satellite labelled LOS through
--nlos-oracle: no map verdict, only the CR-WLS residual tests, i.e. what the
pipeline does without LiDAR), `skyray eval` each, and print a
markdown section with the per-seed and pooled figures the issue asks for.

  tests/tools/pipeline_results.py [--build build] [--presets medium,deep]
      [--seeds 1,2,3] [--duration-s 300] [--work build/pipeline_eval] [--out FILE]
      [--modes skyray,...] [--config params.yaml] [--stops N]
      [--cn0-model urban [--lidar-from WORK]]

Every number in docs/results-pipeline.md comes from this command (fixed seeds).
A 300 s drive writes ~4 GB of PCD frames; --keep-datasets keeps them for reruns.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys

SIM_EXTRA = []  # skyray sim arguments every simulation of this command gets (--stops N)

MODES = [("skyray", []), ("paper", ["--mode", "paper"]), ("oracle", None), ("truthpose", []), ("delays", None),
         ("resonly", None)]


def run(cmd, log):
    with open(log, "w") as f:
        r = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT)
    if r.returncode != 0:
        sys.exit(f"pipeline_results: {' '.join(cmd)} failed (exit {r.returncode}), see {log}")


def evaluate(sky, ds, out_dir, extra):
    if not os.path.exists(os.path.join(out_dir, "rep", "report.json")):
        run([sky, "run", ds] + extra + ["--out", out_dir], out_dir + ".run.log")
        run([sky, "eval", ds, out_dir, "--out", os.path.join(out_dir, "rep")], out_dir + ".eval.log")
    with open(os.path.join(out_dir, "rep", "report.json")) as f:
        return json.load(f)


def ensure_observed_labels(sky, ds, preset, seed, duration_s):
    """Datasets simulated before sim/nlos_observed.csv existed get it from a GNSS-only rerun (same seed, same signals)."""
    label = os.path.join(ds, "sim", "nlos_observed.csv")
    if os.path.exists(label):
        return
    tmp = ds + "-labels"
    shutil.rmtree(tmp, ignore_errors=True)
    run([sky, "sim", preset, "--seed", seed, "--duration-s", str(duration_s), "--no-lidar", "--out", tmp] + SIM_EXTRA,
        tmp + ".log")
    with open(os.path.join(tmp, "truth", "nlos.csv")) as f1, open(os.path.join(ds, "truth", "nlos.csv")) as f2:
        if f1.read() != f2.read():
            sys.exit(f"pipeline_results: {ds}: the GNSS-only rerun gives other signals; resimulate the dataset")
    os.makedirs(os.path.join(ds, "sim"), exist_ok=True)
    shutil.copy(os.path.join(tmp, "sim", "nlos_observed.csv"), label)
    shutil.rmtree(tmp, ignore_errors=True)


def link_lidar(sky, ds, clean, preset, seed, duration_s):
    """ds as a GNSS-only simulation (SIM_EXTRA, e.g. another C/N0 model) of the drive whose LiDAR
    frames the dataset `clean` holds, linked in: the LiDAR, AHRS and odometry streams do not
    depend on the GNSS options, which the equal truth tracks confirm."""
    shutil.rmtree(ds, ignore_errors=True)
    run([sky, "sim", preset, "--seed", seed, "--duration-s", str(duration_s), "--no-lidar", "--out", ds] + SIM_EXTRA,
        ds + ".sim.log")
    for f in ("truth/truth.csv", "odom/poses.tum", "ahrs/attitude.csv"):
        with open(os.path.join(ds, f)) as f1, open(os.path.join(clean, f)) as f2:
            if f1.read() != f2.read():
                sys.exit(f"pipeline_results: {clean}: {f} differs from the GNSS-only run; not the same drive")
    os.symlink(os.path.abspath(os.path.join(clean, "lidar")), os.path.join(ds, "lidar"))
    shutil.copy(os.path.join(clean, "dataset.yaml"), os.path.join(ds, "dataset.yaml"))


def truth_pose_view(sky, ds, preset, seed, duration_s):
    """The dataset with noise-free attitude.csv and poses.tum (a pose-only noise-free simulation of the same drive)."""
    poses = ds + "-poses"
    view = ds + "-truthpose-view"
    if not os.path.exists(os.path.join(poses, "odom", "poses.tum")):
        run([sky, "sim", preset, "--seed", seed, "--duration-s", str(duration_s), "--no-lidar", "--no-gnss",
             "--no-noise", "--out", poses] + SIM_EXTRA, poses + ".log")
    shutil.rmtree(view, ignore_errors=True)
    os.makedirs(view)
    for d in ("gnss", "lidar", "truth", "sim"):
        os.symlink(os.path.join(ds, d), os.path.join(view, d))
    for d in ("ahrs", "odom"):
        os.symlink(os.path.join(poses, d), os.path.join(view, d))
    shutil.copy(os.path.join(ds, "dataset.yaml"), os.path.join(view, "dataset.yaml"))
    return view


def all_los_labels(ds, work_name):
    """Every satellite-epoch of truth/nlos.csv labelled LOS: with --nlos-oracle, no map verdict is
    used and only the CR-WLS residual tests act (the pipeline without LiDAR, a baseline)."""
    out = work_name + "-alllos.csv"
    with open(os.path.join(ds, "truth", "nlos.csv")) as f, open(out, "w") as g:
        for i, line in enumerate(f):
            if i == 0:
                g.write(line)
                continue
            w = line.rstrip("\n").split(",")
            if len(w) >= 4:
                w[2], w[3] = "1", "0.000"
            g.write(",".join(w) + "\n")
    return out


def observed_detection(rep):
    """(NLOS blocked inside observed space, detected by the map alone) over all bins."""
    bins = rep.get("nlos_detection_observed") or []
    return sum(b["true_nlos"] for b in bins), sum(b["detected_map"] for b in bins)


def pct(x):
    return "-" if x is None else f"{100.0 * x:.1f} %"


def pooled_bins(reports, key="nlos_detection_map"):
    bins = {}
    for rep in reports:
        for b in rep.get(key) or rep["nlos_detection"]:
            k = (b["lo_deg"], b["hi_deg"])
            acc = bins.setdefault(k, [0, 0, 0, 0])
            acc[0] += b["true_nlos"]
            acc[1] += b["detected"]
            acc[2] += b["true_los"]
            acc[3] += b["false_alarms"]
    return bins


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default="build")
    ap.add_argument("--presets", default="medium,deep")
    ap.add_argument("--seeds", default="1,2,3")
    ap.add_argument("--duration-s", type=int, default=300)
    ap.add_argument("--work", default=None)
    ap.add_argument("--out", default="-")
    ap.add_argument("--keep-datasets", action="store_true")
    ap.add_argument("--modes", default="skyray,paper,oracle,truthpose,delays,resonly")
    ap.add_argument("--stops", type=int, default=0,
                    help="skyray sim --stops N: N standstills of 20 s per drive (the datasets are named ...-stopsN)")
    ap.add_argument("--cn0-model", default="clean", choices=["clean", "urban"],
                    help="skyray sim --cn0-model (docs/simulator.md \"C/N0 realism\"; datasets named ...-cn0urban)")
    ap.add_argument("--lidar-from", default=None,
                    help="a --work folder holding the clean datasets of the same drives: an urban-C/N0 dataset is "
                         "then a GNSS-only simulation with their LiDAR frames linked in (same seed, same drive; "
                         "saves the 4 GB of PCD frames per drive)")
    ap.add_argument("--config", default=None,
                    help="params.yaml given to every skyray run (a parameter sweep: use its own --work, "
                         "runs are cached by their output folder)")
    a = ap.parse_args()
    if a.stops:
        SIM_EXTRA.extend(["--stops", str(a.stops)])
    tag = f"-stops{a.stops}" if a.stops else ""
    clean_tag = tag
    if a.cn0_model != "clean":
        SIM_EXTRA.extend(["--cn0-model", a.cn0_model])
        tag += f"-cn0{a.cn0_model}"
    modes = [m for m in MODES if m[0] in a.modes.split(",")]
    sky = os.path.abspath(os.path.join(a.build, "skyray"))
    work = os.path.abspath(a.work or os.path.join(a.build, "pipeline_eval"))
    os.makedirs(work, exist_ok=True)
    lines = []
    for preset in a.presets.split(","):
        per = {m: [] for m, _ in modes}
        rows = []
        for seed in a.seeds.split(","):
            ds = os.path.join(work, f"{preset}-s{seed}-{a.duration_s}s{tag}")
            clean = os.path.join(a.lidar_from, f"{preset}-s{seed}-{a.duration_s}s{clean_tag}") if (
                a.lidar_from and a.cn0_model != "clean") else None
            if not os.path.exists(os.path.join(ds, "dataset.yaml")):
                if clean and os.path.exists(os.path.join(clean, "dataset.yaml")):
                    link_lidar(sky, ds, clean, preset, seed, a.duration_s)
                else:
                    run([sky, "sim", preset, "--seed", seed, "--duration-s", str(a.duration_s), "--out", ds] + SIM_EXTRA,
                        ds + ".sim.log")
            ensure_observed_labels(sky, ds, preset, seed, a.duration_s)
            for mode, extra in modes:
                if extra is None and mode == "resonly":
                    extra = ["--nlos-oracle", all_los_labels(ds, os.path.join(work, f"{preset}-s{seed}-{a.duration_s}s{tag}"))]
                elif extra is None:
                    extra = ["--nlos-oracle", os.path.join(ds, "truth", "nlos.csv")]
                    if mode == "delays":
                        extra = extra + ["--nlos-oracle-delays"]
                if a.config:
                    extra = extra + ["--config", os.path.abspath(a.config)]
                src = truth_pose_view(sky, ds, preset, seed, a.duration_s) if mode == "truthpose" else ds
                rep = evaluate(sky, src, os.path.join(work, f"{preset}-s{seed}-{a.duration_s}s{tag}-{mode}"), extra)
                per[mode].append(rep)
                m = rep["methods"]
                w, c = m["wls"], m["cr-wls"]
                if mode == "delays" and per.get("skyray"):
                    w = per["skyray"][-1]["methods"]["wls"]  # this run's own WLS used corrected pseudoranges
                total = {(b["lo_deg"], b["hi_deg"]): b for b in rep["nlos_detection"]}
                # The map's own verdicts when the run marked residual-test de-weightings.
                bins = {(b["lo_deg"], b["hi_deg"]): b for b in (rep.get("nlos_detection_map") or rep["nlos_detection"])}
                on, od = observed_detection(rep)
                tdet = lambda lo, hi: total[(lo, hi)]["detection_rate"] if total[(lo, hi)]["true_nlos"] else None
                tfar = lambda lo, hi: total[(lo, hi)]["false_alarm_rate"] if total[(lo, hi)]["true_los"] else None
                det = lambda lo, hi: bins[(lo, hi)]["detection_rate"] if bins[(lo, hi)]["true_nlos"] else None
                far = lambda lo, hi: bins[(lo, hi)]["false_alarm_rate"] if bins[(lo, hi)]["true_los"] else None
                rows.append(
                    f"| {seed} | {mode} | {w['mean_2d_m']:.2f} | {m['r-wls']['mean_2d_m']:.2f} | {c['mean_2d_m']:.2f} | "
                    f"{c['mean_2d_m'] / w['mean_2d_m']:.3f} | {w['median_2d_m']:.2f} | {c['median_2d_m']:.2f} | "
                    f"{c['median_2d_m'] / w['median_2d_m']:.3f} | {pct(c['availability'])} | "
                    f"{pct(det(0, 30))} / {pct(far(0, 30))} | {pct(det(30, 60))} / {pct(far(30, 60))} | "
                    f"{pct(det(60, 90))} / {pct(far(60, 90))} | "
                    f"{pct(tdet(0, 30))} / {pct(tfar(0, 30))}, {pct(tdet(30, 60))} / {pct(tfar(30, 60))}, "
                    f"{pct(tdet(60, 90))} / {pct(tfar(60, 90))} | "
                    f"{pct(od / on if on else None)} of {on} | {rep['delay']['pairs']} | "
                    f"{rep['delay']['median_abs_error_m']:.2f} |")
            if not a.keep_datasets:
                for d in (ds, ds + "-poses", ds + "-truthpose-view"):
                    shutil.rmtree(d, ignore_errors=True)
        stops = f", {a.stops} stops of 20 s" if a.stops else ""
        cn0 = f", {a.cn0_model} C/N0" if a.cn0_model != "clean" else ""
        lines.append(f"### `{preset}`, {a.duration_s} s{stops}{cn0}, seeds {a.seeds}")
        lines.append("")
        lines.append("| seed | run | WLS mean | R-WLS mean | CR-WLS mean | CR/WLS | WLS median | CR-WLS median | "
                     "CR/WLS median | avail. | map det. / FA 0-30° | map det. / FA 30-60° | map det. / FA 60-90° | "
                     "final det. / FA 0-30°, 30-60°, 60-90° (with the residual tests) | "
                     "map det. of NLOS blocked in observed space | delay pairs | "
                     "median abs delay err [m] |")
        lines.append("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---|---|---|---|---:|---:|")
        lines += rows
        lines.append("")
        lines.append("Pooled over the seeds (detection / false alarm per elevation bin, final verdicts and the map's "
                     "alone; CR-WLS / WLS mean of the per-seed means):")
        lines.append("")
        lines.append("| run | CR/WLS mean | CR/WLS median | final 0-30° | final 30-60° | final 60-90° | map 0-30° | "
                     "map 30-60° | map 60-90° | observed-space det. | gain vs oracle gain |")
        lines.append("|---|---:|---:|---|---|---|---|---|---|---|---:|")
        gain = {}
        for mode, _ in modes:
            reps = per[mode]
            wreps = per["skyray"] if mode == "delays" and per.get("skyray") else reps
            wm = sum(r["methods"]["wls"]["mean_2d_m"] for r in wreps) / len(wreps)
            cm = sum(r["methods"]["cr-wls"]["mean_2d_m"] for r in reps) / len(reps)
            wmed = sum(r["methods"]["wls"]["median_2d_m"] for r in wreps) / len(wreps)
            cmed = sum(r["methods"]["cr-wls"]["median_2d_m"] for r in reps) / len(reps)
            gain[mode] = wm - cm
            cells = []
            for key in ("nlos_detection", "nlos_detection_map"):
                b = pooled_bins(reps, key)
                for k in ((0, 30), (30, 60), (60, 90)):
                    n, d, los, fa = b.get(k, [0, 0, 0, 0])
                    cells.append(f"{pct(d / n if n else None)} / {pct(fa / los if los else None)}"
                                 + (f" ({n} NLOS, {los} LOS)" if key == "nlos_detection" else ""))
            on = sum(observed_detection(r)[0] for r in reps)
            od = sum(observed_detection(r)[1] for r in reps)
            lines.append(f"| {mode} | {cm / wm:.3f} | {cmed / wmed:.3f} | " + " | ".join(cells) + " | "
                         f"{pct(od / on if on else None)} of {on} | {{rel_{mode}}} |")
        og = gain.get("oracle", 0.0)
        lines = [l.replace("{rel_delays}", f"{gain.get('delays', 0.0) / og:.2f}" if og > 0 else "-")
                 .replace("{rel_skyray}", f"{gain.get('skyray', 0.0) / og:.2f}" if og > 0 else "-")
                 .replace("{rel_paper}", f"{gain.get('paper', 0.0) / og:.2f}" if og > 0 else "-")
                 .replace("{rel_truthpose}", f"{gain.get('truthpose', 0.0) / og:.2f}" if og > 0 else "-")
                 .replace("{rel_resonly}", f"{gain.get('resonly', 0.0) / og:.2f}" if og > 0 else "-")
                 .replace("{rel_oracle}", "1.00" if og > 0 else "-") for l in lines]
        lines.append("")
    text = "\n".join(lines) + "\n"
    if a.out == "-":
        sys.stdout.write(text)
    else:
        with open(a.out, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
