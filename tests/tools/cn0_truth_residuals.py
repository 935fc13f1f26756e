#!/usr/bin/env python3
"""How much C/N0 says about a satellite's range error, on a real or simulated drive.

  cn0_truth_residuals.py <truth> <sats.csv> [--label NAME]

<sats.csv> is `skyray spp --sats` output (t,sat,az_deg,el_deg,cn0_dbhz,residual_m,
leverage,x_m,y_m,z_m at each fix). <truth> is a UrbanNav ground truth (GPS week,
TOW, lat, lon, height; no header) or a dataset's truth/truth.csv (t,lat_deg,...).

Each residual is moved from the fix to the true position (r + e.(x_true - x_fix),
e the unit vector to the satellite), and each constellation's receiver clock is
taken out as the median of those residuals in the epoch (systems with >= 4
satellites). What remains is the range error, NLOS delay included. The C/N0
deficit of a satellite is how far it lies below the envelope: per 10 deg of
elevation, the highest C/N0 of any satellite in the last 60 s (the expectation
an online rule could learn, with no receiver or antenna model).

Prints one markdown row: the deficit percentiles (10/25/50/75/90) of the
satellites with |error| < 3 m (mostly direct signals) and of those with
error > 10 m (mostly NLOS), and the share of each a deficit threshold flags.
docs/simulator.md "C/N0 realism" compares the TST 2019 drive with the
simulator's clean and urban C/N0 models (tests/tools/cn0_realism.sh).
"""
import argparse
import collections
import csv
import math
import statistics
import sys

A_M = 6378137.0
E2 = (1.0 / 298.257223563) * (2.0 - 1.0 / 298.257223563)
THRESHOLDS_DB = (5, 10, 15, 20)


def llh_to_ecef(lat_deg, lon_deg, h_m):
    la, lo = math.radians(lat_deg), math.radians(lon_deg)
    n = A_M / math.sqrt(1.0 - E2 * math.sin(la) ** 2)
    return ((n + h_m) * math.cos(la) * math.cos(lo), (n + h_m) * math.cos(la) * math.sin(lo),
            (n * (1.0 - E2) + h_m) * math.sin(la))


def ecef_lat_lon(x, y, z):
    lo = math.atan2(y, x)
    p = math.hypot(x, y)
    la = math.atan2(z, p * (1.0 - E2))
    for _ in range(6):
        n = A_M / math.sqrt(1.0 - E2 * math.sin(la) ** 2)
        h = p / math.cos(la) - n
        la = math.atan2(z, p * (1.0 - E2 * n / (n + h)))
    return la, lo


def read_truth(path):
    truth = {}
    with open(path) as f:
        for row in csv.reader(f):
            if not row or row[0].strip().lower() == "t":
                continue
            if len(row) >= 5:  # UrbanNav: week, tow, lat, lon, h
                t = int(row[0]) * 604800 + float(row[1])
                lat, lon, h = row[2:5]
            else:  # dataset truth.csv: t, lat, lon, h
                t = float(row[0])
                lat, lon, h = row[1:4]
            truth[round(t)] = llh_to_ecef(float(lat), float(lon), float(h))
    return truth


def range_errors(truth, sats_path):
    """(t, el_deg, cn0, error_m) of every satellite in an epoch with a truth point."""
    epochs = collections.defaultdict(list)
    with open(sats_path) as f:
        for r in csv.DictReader(f):
            epochs[round(float(r["t"]))].append(r)
    out = []
    for t, rows in sorted(epochs.items()):
        if t not in truth:
            continue
        xt = truth[t]
        xs = (float(rows[0]["x_m"]), float(rows[0]["y_m"]), float(rows[0]["z_m"]))
        la, lo = ecef_lat_lon(*xs)
        d = [xt[i] - xs[i] for i in range(3)]
        de = -math.sin(lo) * d[0] + math.cos(lo) * d[1]
        dn = -math.sin(la) * math.cos(lo) * d[0] - math.sin(la) * math.sin(lo) * d[1] + math.cos(la) * d[2]
        du = math.cos(la) * math.cos(lo) * d[0] + math.cos(la) * math.sin(lo) * d[1] + math.sin(la) * d[2]
        by_sys = collections.defaultdict(list)
        for r in rows:
            az, el = math.radians(float(r["az_deg"])), math.radians(float(r["el_deg"]))
            e = (math.cos(el) * math.sin(az), math.cos(el) * math.cos(az), math.sin(el))
            res = float(r["residual_m"]) + e[0] * de + e[1] * dn + e[2] * du
            by_sys[r["sat"][0]].append((res, float(r["el_deg"]), float(r["cn0_dbhz"])))
        for items in by_sys.values():
            if len(items) < 4:
                continue
            clock = statistics.median(v for v, _, _ in items)
            out.extend((t, el, cn0, v - clock) for v, el, cn0 in items)
    return out


def deficits(samples, window_s=60.0):
    """(deficit_db, error_m) per sample against the running per-bin envelope."""
    by_t = collections.defaultdict(list)
    for s in samples:
        by_t[s[0]].append(s)
    window = collections.deque()
    out = []
    for t in sorted(by_t):
        top = {}
        for _, el, cn0, _ in by_t[t]:
            b = min(int(el // 10), 8)
            top[b] = max(top.get(b, -1.0), cn0)
        window.append((t, top))
        while window[0][0] < t - window_s:
            window.popleft()
        for _, el, cn0, err in by_t[t]:
            for b in range(min(int(el // 10), 8), -1, -1):
                env = max((w.get(b, -1.0) for _, w in window), default=-1.0)
                if env > 0.0:
                    out.append((env - cn0, err))
                    break
    return out


def pct(values, q):
    v = sorted(values)
    return v[int(q * (len(v) - 1))] if v else float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("truth")
    ap.add_argument("sats")
    ap.add_argument("--label", default=None)
    a = ap.parse_args()
    d = deficits(range_errors(read_truth(a.truth), a.sats))
    good = [x for x, e in d if abs(e) < 3.0]
    bad = [x for x, e in d if e > 10.0]
    if not good or not bad:
        sys.exit(f"{a.sats}: too few satellites with |error| < 3 m or > 10 m ({len(good)}, {len(bad)})")
    qs = (0.1, 0.25, 0.5, 0.75, 0.9)
    cells = [a.label or a.sats, str(len(d)), " / ".join(f"{pct(good, q):.1f}" for q in qs),
             " / ".join(f"{pct(bad, q):.1f}" for q in qs)]
    for th in THRESHOLDS_DB:
        cells.append(f"{100 * sum(x >= th for x in good) / len(good):.0f} / {100 * sum(x >= th for x in bad) / len(bad):.0f}")
    print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
