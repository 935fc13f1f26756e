#!/usr/bin/env python3
"""Delay errors of the corrected satellite-epochs of one `skyray run` against the
simulator's truth (truth/nlos.csv: t,sat,los,delay_m,kind,...).

  delay_errors.py <dataset-dir> <run-dir> [--list]

Prints how many satellite-epochs were corrected (by true kind), and for the truly
reflected ones the median |estimated - true| delay, the mean signed error and the
share within 1 m, also split by the reflector (a seen face, or a wall extended
into unobserved space: the `reflector` column of sats_source.csv, map (d));
--list prints every corrected satellite-epoch.
"""
import csv
import statistics
import sys


def key(row):
    return (round(float(row["t"]), 1), row["sat"])


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    ds, run = sys.argv[1], sys.argv[2]
    truth = {key(r): r for r in csv.DictReader(open(ds + "/truth/nlos.csv"))}
    extended = set()
    try:
        for r in csv.DictReader(open(run + "/sats_source.csv")):
            if r.get("reflector") == "extended_wall":
                extended.add(key(r))
    except FileNotFoundError:
        pass
    kinds, err, split = {}, [], {"seen face": [], "extended wall": []}
    for r in csv.DictReader(open(run + "/sats.csv")):
        if r["class"] != "NLOS_CORRECTED":
            continue
        tr = truth.get(key(r))
        if tr is None:
            continue
        kind = tr.get("kind", "?")
        kinds[kind] = kinds.get(kind, 0) + 1
        if "--list" in sys.argv:
            print(r["t"], r["sat"], "el", r["el_deg"], "est", r["delay_m"], "true", tr["delay_m"], kind)
        if kind == "reflected" and tr["delay_m"]:
            e = float(r["delay_m"]) - float(tr["delay_m"])
            err.append(e)
            split["extended wall" if key(r) in extended else "seen face"].append(e)
    print("corrected", sum(kinds.values()), dict(sorted(kinds.items())))
    for name, e in [("reflected", err)] + sorted(split.items()):
        if not e:
            continue
        a = [abs(x) for x in e]
        print("%s: n %d, median |err| %.2f m, mean err %+.2f m, within 1 m %.0f %%" %
              (name, len(e), statistics.median(a), statistics.mean(e), 100.0 * sum(x < 1 for x in a) / len(a)))


if __name__ == "__main__":
    main()
