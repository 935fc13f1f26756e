#!/usr/bin/env python3
"""Markdown section of docs/performance.md for the whole-epoch pipeline benchmark
(issue 5, Done-when 3) from the Google Benchmark JSON that `./skyray.sh bench` writes:
    tests/tools/pipeline_bench_table.py build/bench/bench_pipeline_epoch.json
Times are thread CPU time (manual timing in tests/bench/pipeline/bench_pipeline_epoch.cpp);
the ratios compare benchmarks of the same run."""
import json
import sys

from bench_provenance import provenance_line

TARGET_MS = 15.0


def main(path):
    with open(path) as f:
        data = json.load(f)
    bench = {b["name"].split("/")[0]: b for b in data["benchmarks"]}
    scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}

    def ms(name):
        b = bench[name]
        return b["real_time"] * scale[b["time_unit"]]

    whole = bench["BM_PipelineWholeEpoch"]
    epoch_ms, process_ms, wls_ms = ms("BM_PipelineWholeEpoch"), ms("BM_PipelineProcessEpoch"), ms("BM_WlsSolveSameEpoch")
    print(f"Scene: the simulator's `medium` street, {int(whole['window_frames'])} frames in the window "
          f"({whole['points_per_frame'] / 1e3:.1f} k returns per frame, real HDL-32E density), "
          f"carving on, {int(whole['sats'])} satellites ({whole['marched_per_epoch']:.0f} above the mask marched, "
          f"{whole['nlos_per_epoch']:.1f} NLOS per epoch), `hdl32-full` capacities. Thread CPU time, one core, "
          f"{data['context'].get('num_cpus', '?')}-CPU host.")
    print()
    print("| part | ms | / plain WLS of the same epoch |")
    print("|---|---:|---:|")
    print(f"| whole epoch: 10 frame inserts + process_epoch | {epoch_ms:.2f} | {epoch_ms / wls_ms:.0f} |")
    print(f"| of which: one frame insert (voxelise, evict, carve) | {whole['insert_ms_per_frame']:.2f} | "
          f"{whole['insert_ms_per_frame'] / wls_ms:.0f} |")
    print(f"| of which: process_epoch (WLS, 30 rays, reflectors, 3 more solves) | {whole['process_epoch_ms']:.2f} | "
          f"{whole['process_epoch_ms'] / wls_ms:.0f} |")
    print(f"| process_epoch alone, full window, 50 repeats | {process_ms:.2f} | {process_ms / wls_ms:.0f} |")
    print(f"| peer: plain WLS solve (goGPS weights) | {wls_ms:.3f} | 1 |")
    print()
    verdict = "met" if epoch_ms <= TARGET_MS else "NOT met"
    print(f"Target: whole epoch <= {TARGET_MS:.0f} ms: {verdict} ({epoch_ms:.1f} ms; "
          f"{10 * whole['insert_ms_per_frame']:.1f} ms of it is inserting the 10 sweeps). "
          f"A 300 s drive: {300 * epoch_ms / 1e3:.1f} s CPU in the pipeline.")
    print()
    print(provenance_line(path))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "build/bench/bench_pipeline_epoch.json")
