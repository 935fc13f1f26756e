#!/usr/bin/env python3
"""Summaries for grid_sensitivity.sh (docs/registration.md "Grid sensitivity: where it is").

  grid_sensitivity.py summary <dataset> <gs-dir>...   one line per grid_shift_agreement.sh work dir
  grid_sensitivity.py mirror <run-a.err> <run-b.err>  reflector found in one run only: mirror errors
  grid_sensitivity.py bands <dataset> <run.err>       delay error of the best-aligned candidate by mirror error
  grid_sensitivity.py normals <run.err>               the winners' normals and mirror-error parts (NRM lines)
  grid_sensitivity.py mechanisms <run-a.err> <run-b.err>  why the run without a reflector rejected the winner's azimuth

`summary`: pairwise class agreement of the four exact-pose runs (true poses and
three sub-voxel grid shifts), true poses vs built-in registration, CR-WLS/WLS of
both, and the kinds of class differences over all pairs. `mirror`: from the DBG
lines the patch prints (one per blocked satellite: blocked rays, candidates,
specular rejections, found, delay and mirror error of the winner or else of the
best-aligned candidate), the satellite-epochs where one run found a reflector and
the other did not. `bands`: blocked satellite-epochs by outcome (found, else the
best-aligned candidate's mirror error band, or no candidate) with the truth's kind
and, for the truly reflected, |estimated - true delay| of that candidate.
"""
import collections
import csv
import json
import os
import re
import subprocess
import sys


def classes(run):
    with open(os.path.join(run, "sats.csv")) as f:
        return {(r["t"], r["sat"]): r["class"] for r in csv.DictReader(f)}


def summary(sky, ds, gs):
    with open(gs + ".txt") as f:
        pairs = re.findall(r"(\w+)\s+vs (\w+)\s+.*same class ([\d.]+) %, same LOS/NLOS ([\d.]+)", f.read())
    exact = [float(p[2]) for p in pairs if "builtin" not in p[:2]]
    tb = next(p for p in pairs if p[:2] == ("truth", "builtin"))
    names = ["truth", "shifta", "shiftb", "shiftc", "builtin"]
    runs = {n: classes(os.path.join(gs, "run_" + n)) for n in names}
    kinds = collections.Counter()
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            for k, ca in runs[a].items():
                if ca != runs[b][k]:
                    kinds["/".join(sorted((ca, runs[b][k])))] += 1
    ratio = []
    for n in ("truth", "builtin"):
        rep = os.path.join(gs, "rep_" + n)
        subprocess.run([sky, "eval", ds, os.path.join(gs, "run_" + n), "--out", rep], check=True, capture_output=True)
        with open(os.path.join(rep, "report.json")) as f:
            m = json.load(f)["methods"]
        ratio.append(m["cr-wls"]["mean_2d_m"] / m["wls"]["mean_2d_m"])
    print(f"{os.path.basename(gs)}: exact-pose pairs {min(exact):.2f}-{max(exact):.2f} % (mean {sum(exact) / len(exact):.2f}), "
          f"true vs built-in {tb[2]} % (LOS/NLOS {tb[3]} %), CR/WLS {ratio[0]:.3f} / {ratio[1]:.3f}, "
          f"differences over the 10 pairs {dict(kinds)}")


def tagged(path, tag):
    """Fields of the patch's stderr lines that start with tag (DBG, NRM, AZ)."""
    with open(path) as f:
        for line in f:
            p = line.split()
            if p and p[0] == tag:
                yield p


def dbg(path):
    # t, system, prn -> blocked rays, candidates, rejected, found, delay, mirror error, winner azimuth
    return {tuple(p[1:4]): p[4:] for p in tagged(path, "DBG")}


def mirror(a_err, b_err):
    a, b = dbg(a_err), dbg(b_err)
    found, other = [], []
    for k, va in a.items():
        vb = b.get(k)
        if vb is None or va[3] == vb[3]:
            continue
        f, n = (va, vb) if va[3] == "1" else (vb, va)
        found.append(float(f[5]))
        other.append(float(n[5]))
    q = lambda xs: ", ".join(f"{x:.1f}" for x in sorted(xs))
    print(f"reflector found in one run only: {len(found)} satellite-epochs")
    print(f"  winner's mirror error where found [deg]: {q(found)}")
    print(f"  best candidate's mirror error where not found [deg]: {q(other)}")


def normals(err):
    rows = [(abs(float(p[4])), abs(float(p[5])), abs(float(p[6]))) for p in tagged(err, "NRM") if float(p[5]) != -99]
    q = lambda i: " / ".join(f"{sorted(r[i] for r in rows)[int(len(rows) * f)]:.3g}" for f in (0.25, 0.5, 0.75, 0.9))
    print(f"{len(rows)} winners, quartiles and p90: |n_z| {q(0)}; mirror error against the sweep ray, "
          f"vertical {q(1)} deg, horizontal {q(2)} deg")


def sweeps(path):
    # per azimuth: "az:<march L/N/U><clearance c/n/u/->:<mirror error, -1 none, 180 no plane>"
    return {tuple(p[1:4]): {int(t.split(":")[0]): t.split(":")[1:] for t in p[4:]} for p in tagged(path, "AZ")}


def mechanisms(a_err, b_err):
    """Satellite-epochs with a reflector in one run only: what the other run saw at the winner's azimuth."""
    da, db = dbg(a_err), dbg(b_err)
    sa, sb = sweeps(a_err), sweeps(b_err)
    count = collections.Counter()
    for k, va in da.items():
        vb = db.get(k)
        if vb is None or va[3] == vb[3]:
            continue
        winner, other = (va, sb) if va[3] == "1" else (vb, sa)
        seen = other.get(k, {}).get(int(float(winner[6]) + 0.5) % 360)
        if seen is None:
            count["winner's azimuth not swept"] += 1
        elif seen[0][0] in "LU":
            count["sweep ray not blocked there"] += 1
        elif seen[0][1] == "n":
            count["leg to the satellite blocked there"] += 1
        elif seen[0][1] == "u":
            count["leg to the satellite unobserved there"] += 1
        elif float(seen[1]) >= 179.9:
            count["no valid plane there"] += 1
        else:
            count["mirror error above the tolerance there"] += 1
    print(f"why the other run rejected the winner's azimuth: {dict(count)}")


SYSTEMS = {"1": "G", "2": "R", "3": "E", "4": "C", "5": "J"}


def bands(ds, err):
    with open(os.path.join(ds, "truth", "nlos.csv")) as f:
        truth = {(round(float(r["t"]), 1), r["sat"]): r for r in csv.DictReader(f)}
    groups = collections.defaultdict(list)
    for (t, system, prn), v in dbg(err).items():
        tr = truth.get((round(float(t), 1), f"{SYSTEMS.get(system, '?')}{int(prn):02d}"))
        if tr is None:
            continue
        found, delay, mirror_deg = v[3] == "1", float(v[4]), float(v[5])
        if found:
            band = "found (<= 5 deg)"
        elif delay < 0:
            band = "no candidate"
        else:
            band = next(f"best candidate {lo}-{hi} deg" for lo, hi in ((5, 7.5), (7.5, 10), (10, 15), (15, 180))
                        if mirror_deg <= hi)
        groups[band].append(abs(delay - float(tr["delay_m"])) if tr["kind"] == "reflected" else None)
    for band in sorted(groups):
        errs = sorted(e for e in groups[band] if e is not None)
        med = f"{errs[len(errs) // 2]:.2f} m" if errs else "-"
        print(f"{band}: {len(groups[band])} satellite-epochs, {len(errs)} truly reflected, median |delay error| {med}, "
              f"within 1 m {sum(e < 1 for e in errs)}")


if __name__ == "__main__":
    if sys.argv[1] == "summary":
        sky = os.environ.get("SKYRAY", "skyray")
        for gs in sys.argv[3:]:
            summary(sky, sys.argv[2], gs)
    elif sys.argv[1] == "mirror":
        mirror(sys.argv[2], sys.argv[3])
    elif sys.argv[1] == "mechanisms":
        mechanisms(sys.argv[2], sys.argv[3])
    elif sys.argv[1] == "normals":
        normals(sys.argv[2])
    elif sys.argv[1] == "bands":
        bands(sys.argv[2], sys.argv[3])
    else:
        sys.exit(__doc__)
