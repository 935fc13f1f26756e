#!/usr/bin/env python3
"""Worst-case stack depth from GCC -fcallgraph-info=su files (.ci, VCG format).

Usage: firmware_stack_depth.py <dir-with-.ci-files> <root-substring>... [--indirect CALLER=TARGET,...]

Sums each function's static frame along the deepest call chain below a root.
Calls through a pointer (GCC's "__indirect_call" node) are resolved with the
--indirect map (caller substring -> target substrings); a call cycle is cut
and reported; callees without a .su frame (newlib, libgcc) count as 0 and
are listed, so the figure is a lower bound for those leaves only.
"""
import os
import re
import sys

node_re = re.compile(r'node: \{ title: "([^"]+)" label: "([^"]*)"')
edge_re = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')


def load(folder):
    size, name, calls, dynamic = {}, {}, {}, set()
    for dirpath, _, files in os.walk(folder):
        for f in files:
            if not f.endswith(".ci"):
                continue
            text = open(os.path.join(dirpath, f), errors="replace").read()
            for m in node_re.finditer(text):
                title, label = m.group(1), m.group(2)
                parts = label.split("\\n")
                name.setdefault(title, parts[0])
                for p in parts:
                    s = re.match(r"(\d+) bytes \(([^)]*)\)", p)
                    if s:
                        size[title] = max(size.get(title, 0), int(s.group(1)))
                        if "dynamic" in s.group(2) and "bounded" not in s.group(2):
                            dynamic.add(title)
            for m in edge_re.finditer(text):
                calls.setdefault(m.group(1), set()).add(m.group(2))
    return size, name, calls, dynamic


def main():
    args = sys.argv[1:]
    indirect = {}
    if "--indirect" in args:
        i = args.index("--indirect")
        for item in args[i + 1].split(";"):
            if item:
                caller, targets = item.split("=")
                indirect[caller] = targets.split(",")
        args = args[:i] + args[i + 2:]
    folder, roots = args[0], args[1:]
    size, name, calls, dynamic = load(folder)
    by_name = {}
    for t, n in name.items():
        by_name.setdefault(n, []).append(t)

    def resolve_indirect(caller):
        cname = name.get(caller, caller)
        out = []
        for key, targets in indirect.items():
            if key in cname:
                for tgt in targets:
                    out += [t for t, n in name.items() if tgt in n and t in size]
        return out

    unknown, unresolved, cycles = set(), set(), set()
    memo = {}

    def depth(t, stack):
        if t in memo:
            return memo[t]
        if t in stack:
            cycles.add(name.get(t, t))
            return (0, [])
        callees = set(calls.get(t, ()))
        if "__indirect_call" in callees:
            callees.discard("__indirect_call")
            r = resolve_indirect(t)
            if not r:
                unresolved.add(name.get(t, t))
            callees |= set(r)
        best = (0, [])
        for c in callees:
            if c not in size:
                unknown.add(name.get(c, c))
                continue
            d = depth(c, stack | {t})
            if d[0] > best[0]:
                best = d
        res = (size.get(t, 0) + best[0], [t] + best[1])
        memo[t] = res
        return res

    for root in roots:
        cands = [t for t, n in name.items() if root in n and t in size]
        if not cands:
            print(f"| {root} | not found | |")
            continue
        worst = max((depth(t, frozenset()) for t in cands), key=lambda d: d[0])
        chain = " → ".join(f"{name.get(t, t).split('(')[0]} ({size.get(t, 0)})" for t in worst[1])
        print(f"| `{root}` | {worst[0]} | {chain} |")
    print()
    if dynamic:
        print("Functions with unbounded dynamic stack: " + ", ".join(sorted(name.get(t, t) for t in dynamic)))
    if cycles:
        print("Call cycles cut: " + ", ".join(sorted(cycles)))
    if unresolved:
        print("Unresolved indirect calls (counted as 0): " + ", ".join(sorted(unresolved)))
    ext = sorted(u for u in unknown if not u.startswith(("__builtin", "/", ")")) and "::" not in u.split("(")[0][-3:])
    print("Callees without a stack figure (newlib/libgcc/libm, counted as 0): " + (", ".join(ext[:40]) or "none"))
    top = sorted(((s, name.get(t, t)) for t, s in size.items()), reverse=True)[:12]
    print()
    print("| largest frames | bytes |\n|---|---:|")
    for s, n in top:
        print(f"| `{n.split('(')[0]}` | {s} |")


if __name__ == "__main__":
    main()
