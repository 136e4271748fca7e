#!/usr/bin/python3
"""Times scipy.optimize.linear_sum_assignment on the allocator benchmark's matrices.

Runs the Google Benchmark cases assign/<solver>/<kind>/<N>x<M> of lipbench_bench, rebuilds the
same weight matrices in NumPy (SplitMix64, exactly as bench/allocation_bench.cpp does), times
SciPy on them in the same run, checks that both reach the same objective, and prints our time,
SciPy's time and the ratio ours / SciPy (below 1: we are faster).

SciPy solves the same problem as `sap`: linear_sum_assignment(w, maximize=True) with forbidden
pairs at weight 0; zero-weight pairs it assigns add nothing, so the optimum is the same.

Both sides are timed with the same clock: CPU time of the process by default (robust on a
shared machine, where other jobs' load inflates wall time; both solvers are single-threaded),
or wall time with --clock wall.

Usage: bench/compare_scipy.py [--bench build/release/bench/lipbench_bench]
                              [--solvers sap,simplex] [--filter REGEX] [--min-time 0.5]
                              [--clock cpu|wall]
Uses Debian's python3-scipy (run it with /usr/bin/python3).
"""

import argparse
import json
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from scipy.optimize import linear_sum_assignment

SEEDS = {"uniform": 0x5EED0001, "ties": 0x5EED0002, "forbidden50": 0x5EED0003}
MASK64 = np.uint64(0xFFFFFFFFFFFFFFFF)


def splitmix64(seed, count):
    """SplitMix64 of the counters 1..count from seed, as uint64 (wrapping arithmetic)."""
    with np.errstate(over="ignore"):
        z = np.uint64(seed) + np.arange(1, count + 1, dtype=np.uint64) * np.uint64(
            0x9E3779B97F4A7C15)
        z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
        z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
        return (z ^ (z >> np.uint64(31))) & MASK64


def make_weights(kind, robots, skills):
    """The weight matrix of one benchmark case (rows = robots)."""
    z = splitmix64(SEEDS[kind], robots * skills)
    unit = (z >> np.uint64(11)).astype(np.float64) * 2.0**-53
    if kind == "uniform":
        weights = unit
    elif kind == "ties":
        weights = ((z >> np.uint64(11)) % np.uint64(10)).astype(np.float64)
    else:
        weights = np.where((z & np.uint64(1)) == 1, 0.0, unit)
    return weights.reshape(robots, skills)


def time_scipy(weights, min_time, clock):
    """Mean seconds per call on `clock` over at least min_time seconds (and at least 3 calls)."""
    rows, cols = linear_sum_assignment(weights, maximize=True)
    objective = float(weights[rows, cols].sum())
    calls, start = 0, clock()
    while True:
        linear_sum_assignment(weights, maximize=True)
        calls += 1
        elapsed = clock() - start
        if calls >= 3 and elapsed >= min_time:
            return elapsed / calls, objective


def run_benchmarks(bench, pattern, min_time):
    """The benchmark's JSON report for the cases matching pattern."""
    command = [str(bench), f"--benchmark_filter={pattern}", "--benchmark_format=json",
               f"--benchmark_min_time={min_time}"]
    completed = subprocess.run(command, check=True, capture_output=True, text=True)
    if not completed.stdout.strip():
        sys.exit(f"compare_scipy: no benchmark matches {pattern} "
                 f"(names look like assign/sap/uniform/1000x1000/real_time)")
    return json.loads(completed.stdout)


# Solvers that are not exact: their objective is reported against SciPy's, never an error.
INEXACT_SOLVERS = {"greedy"}

UNIT_SECONDS = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def format_seconds(seconds):
    if seconds < 1e-3:
        return f"{seconds * 1e6:.3f} us"
    if seconds < 1.0:
        return f"{seconds * 1e3:.3f} ms"
    return f"{seconds:.3f} s"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--bench", default="build/release/bench/lipbench_bench",
                        help="the lipbench_bench executable")
    parser.add_argument("--solvers", default="sap",
                        help="comma-separated solvers to compare with SciPy (default: sap)")
    parser.add_argument("--filter", default="",
                        help="extra regular expression the case name must match")
    parser.add_argument("--min-time", type=float, default=0.5,
                        help="seconds each side spends on a case (default 0.5)")
    parser.add_argument("--clock", choices=["cpu", "wall"], default="cpu",
                        help="process CPU time (default) or wall time, for both sides")
    args = parser.parse_args()

    bench = Path(args.bench)
    if not bench.exists():
        sys.exit(f"compare_scipy: {bench}: no such benchmark executable (build lipbench_bench "
                 f"or pass --bench)")
    solvers = "|".join(re.escape(s) for s in args.solvers.split(","))
    report = run_benchmarks(bench, f"^assign/({solvers})/.*{args.filter}", args.min_time)

    our_time_field = "cpu_time" if args.clock == "cpu" else "real_time"
    clock = time.process_time if args.clock == "cpu" else time.perf_counter
    name_pattern = re.compile(r"^assign/([a-z]+)/([a-z0-9]+)/(\d+)x(\d+)")
    header = f"{'case':<36} {'ours':>12} {'scipy':>12} {'ours/scipy':>10}  objective"
    print(header)
    print("-" * len(header))
    worst_mismatch = 0.0
    for entry in report["benchmarks"]:
        match = name_pattern.match(entry["name"])
        if not match or entry.get("error_occurred"):
            continue
        solver, kind, robots, skills = match.group(1), match.group(2), int(match.group(3)), int(
            match.group(4))
        ours = entry[our_time_field] * UNIT_SECONDS[entry["time_unit"]]
        weights = make_weights(kind, robots, skills)
        scipy_seconds, scipy_objective = time_scipy(weights, args.min_time, clock)
        our_objective = entry["objective"]
        mismatch = abs(our_objective - scipy_objective) / max(1.0, abs(scipy_objective))
        if solver in INEXACT_SOLVERS:
            gap = (scipy_objective - our_objective) / max(1e-300, abs(scipy_objective))
            check = "same" if mismatch <= 1e-9 else f"{100 * gap:.3f} % below the optimum"
        else:
            worst_mismatch = max(worst_mismatch, mismatch)
            check = "same" if mismatch <= 1e-9 else f"DIFFERS ({our_objective} vs {scipy_objective})"
        case = f"{solver}/{kind}/{robots}x{skills}"
        print(f"{case:<36} {format_seconds(ours):>12} {format_seconds(scipy_seconds):>12} "
              f"{ours / scipy_seconds:>10.3f}  {check}", flush=True)
    context = report.get("context", {})
    print(f"\nmachine: {context.get('num_cpus', '?')} CPUs at {context.get('mhz_per_cpu', '?')} MHz, "
          f"load average {context.get('load_avg', '?')}, {args.clock} time")
    if worst_mismatch > 1e-9:
        sys.exit("compare_scipy: objectives differ from SciPy's")


if __name__ == "__main__":
    main()
