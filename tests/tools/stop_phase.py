#!/usr/bin/env python3
"""Stopped against moving epochs of simulated drives with stops (docs/results-pipeline.md "With stops").

  tests/tools/stop_phase.py <work-dir> <drive>[,<drive>...] <mode>[,<mode>...]

<work-dir> is a tests/tools/pipeline_results.py work folder run with --stops N: for
every drive name (e.g. deep-s2-300s-stops3) it holds the dataset and, per mode, the
run `<drive>-<mode>`. An epoch is stopped when the true LiDAR speed
(truth/lidar_poses.tum, central difference over 0.2 s) is below 0.5 m/s. Prints, per
mode and phase, pooled over the drives: epochs, mean 2D error of WLS and CR-WLS
(from the runs' wls.csv / cr-wls.csv against truth/truth.csv) and their ratio, and
the map's detection / false-alarm rate per elevation bin (the map's verdicts, as
`skyray eval` counts them: NLOS classes not owed to the residual test, plus the map
NLOS the residual clearing turned LOS).
"""
import bisect
import csv
import math
import sys

STOP_SPEED_MPS = 0.5
BINS = ("0-30", "30-60", "60-90")


def speeds(ds):
    poses = [list(map(float, l.split()[:4])) for l in open(f"{ds}/truth/lidar_poses.tum") if l[:1].isdigit()]
    times = [p[0] for p in poses]

    def at(t):
        i = min(max(bisect.bisect_left(times, t), 1), len(poses) - 2)
        a, b = poses[i - 1], poses[i + 1]
        return math.dist(a[1:3], b[1:3]) / (b[0] - a[0])
    return at


def err_2d_m(lat, lon, lat0, lon0):
    # Local tangent plane; metre-level errors over a few km, far below what is compared.
    dn = math.radians(lat - lat0) * 6378137.0
    de = math.radians(lon - lon0) * 6378137.0 * math.cos(math.radians(lat0))
    return math.hypot(dn, de)


def phase_of(speed_at, t):
    return "stopped" if speed_at(t) < STOP_SPEED_MPS else "moving"


def add_run(ds, run, acc):
    speed_at = speeds(ds)
    truth = {r["t"]: (float(r["lat_deg"]), float(r["lon_deg"])) for r in csv.DictReader(open(f"{ds}/truth/truth.csv"))}
    for method in ("wls", "cr-wls"):
        for r in csv.DictReader(open(f"{run}/{method}.csv")):
            if r["status"] != "ok" or r["t"] not in truth:
                continue
            e = err_2d_m(float(r["lat_deg"]), float(r["lon_deg"]), *truth[r["t"]])
            acc.setdefault((phase_of(speed_at, float(r["t"])), method), []).append(e)
    los = {(r["t"], r["sat"]): r["los"] == "1" for r in csv.DictReader(open(f"{ds}/truth/nlos.csv"))}
    src = {(r["t"], r["sat"]): r["source"] for r in csv.DictReader(open(f"{run}/sats_source.csv"))}
    for r in csv.DictReader(open(f"{run}/sats.csv")):
        k = (r["t"], r["sat"])
        if k not in los or r["class"] in ("BELOW_MASK", "NO_EPHEMERIS"):
            continue
        s = src.get(k, "")
        map_nlos = (r["class"] not in ("LOS", "LOS_DEFAULT") and s != "residual") or s == "cleared"
        b = min(2, int(float(r["el_deg"]) // 30))
        c = acc.setdefault((phase_of(speed_at, float(r["t"])), b), [0, 0, 0, 0])  # NLOS, detected, LOS, false alarms
        if los[k]:
            c[2] += 1
            c[3] += map_nlos
        else:
            c[0] += 1
            c[1] += map_nlos


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    work, drives, modes = sys.argv[1], sys.argv[2].split(","), sys.argv[3].split(",")
    print("| mode | phase | epochs | WLS mean [m] | CR-WLS mean [m] | CR/WLS | "
          + " | ".join(f"map det. / FA {b} deg" for b in BINS) + " |")
    print("|---|---|---:|---:|---:|---:|" + "---|" * len(BINS))
    for mode in modes:
        acc = {}
        for d in drives:
            add_run(f"{work}/{d}", f"{work}/{d}-{mode}", acc)
        for ph in ("stopped", "moving"):
            w, c = acc.get((ph, "wls"), []), acc.get((ph, "cr-wls"), [])
            mw = sum(w) / len(w) if w else float("nan")
            mc = sum(c) / len(c) if c else float("nan")
            cells = []
            for b in range(len(BINS)):
                n, det, l, fa = acc.get((ph, b), [0, 0, 0, 0])
                cells.append(f"{100.0 * det / n:.1f} / {100.0 * fa / l:.1f} % ({n}, {l})" if n and l else
                             f"{100.0 * det / n:.1f} / - % ({n}, 0)" if n else f"- / {100.0 * fa / l:.1f} % (0, {l})" if l
                             else "-")
            print(f"| {mode} | {ph} | {len(w)} | {mw:.2f} | {mc:.2f} | {mc / mw:.3f} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
