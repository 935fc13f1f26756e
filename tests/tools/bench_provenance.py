"""Where a `./skyray.sh bench` run came from, as one sentence for docs/performance.md:
the commit, date, CPUs and load average that skyray.sh bench wrote to
build/bench/run_info.json next to the benchmark outputs."""
import json
import os


def provenance_line(bench_file):
    info_path = os.path.join(os.path.dirname(os.path.abspath(bench_file)), "run_info.json")
    if not os.path.exists(info_path):
        return "Run: no build/bench/run_info.json (an older `./skyray.sh bench`); commit and load unknown."
    with open(info_path) as f:
        i = json.load(f)
    dirty = " with uncommitted changes" if i.get("dirty") else ""
    # Runs before the flags were recorded were CMake Release builds (-O3).
    flags = i.get("flags", "-O3 -DNDEBUG")
    return (f"Run: `./skyray.sh bench` at {i.get('commit', '?')}{dirty}, {i.get('date', '?')}, "
            f"built with {flags}, "
            f"{i.get('cpus', '?')} CPUs, load average {i.get('load_before', '?')} before and "
            f"{i.get('load_after', '?')} after. Wall times on a shared VM vary by up to 2x between runs; "
            f"the ratios within one run are the figures to compare.")
