#!/usr/bin/env python3
"""Reading accuracy and success of the reference model on the shipped suites and the dev set.

Reads every trial with `lipbench_reading_check` (the model's reading, planned and checked against
the formal goal; docs/reference-model.md, "Measuring generality") and runs the planners with
`lipbench run` (the reference model, noiseless), then prints one table:

  set        trials  read  claims_done  lip-llm  roco  smart-llm

Sets: shipped (exp1 + exp2), dev-tune (suites DT, DU, DV, DR, DE, DF, DG, DJ, DO, DL, FA, DCT, DCV, DCF, DCG, DCJ, DCO, DCL, FCA), dev-test (DX, DCX),
and the blind sets dev-blind, dev-blind-2 .. dev-blind-15 (SETS below; dev-blind-12 is DH and DCH, the twelfth blind
set; dev-blind-13 is DI and DCI, the thirteenth blind set; dev-blind-14 is DD and DCD, the fourteenth
blind set: to be measured once blind, then a tuning aid; dev-blind-15 is EA and ECA, the fifteenth blind set:
sealed, to be measured once blind at the end of session 20, then a tuning aid). Success is computed from the run's trials.jsonl (mean of
"success" per planner over the set's trials).

Usage: bench/measure_reading.py [--build build/release] [--scenarios DIR] [--jobs 2] [--planners lip-llm,roco,smart-llm]
                                [--sets shipped,dev-tune,dev-test] [--out DIR] [--json FILE]
"""
import argparse
import collections
import json
import os
import subprocess
import sys
import tempfile

SETS = {
    "shipped": {"experiments": ["exp1", "exp2"], "suites": None},
    "dev-tune": {"experiments": ["dev", "dev-c"], "suites": {"DT", "DU", "DV", "DR", "DE", "DF", "DG", "DJ", "DO", "DL", "FA", "DCT", "DCV", "DCF", "DCG", "DCJ", "DCO", "DCL", "FCA"}},
    "dev-test": {"experiments": ["dev", "dev-c"], "suites": {"DX", "DCX"}},
    "dev-blind": {"experiments": ["dev", "dev-c"], "suites": {"DB", "DCB"}},
    "dev-blind-2": {"experiments": ["dev", "dev-c"], "suites": {"DY", "DCY"}},
    "dev-blind-3": {"experiments": ["dev", "dev-c"], "suites": {"DZ", "DCZ"}},
    "dev-blind-4": {"experiments": ["dev", "dev-c"], "suites": {"DW", "DCW"}},
    "dev-blind-5": {"experiments": ["dev", "dev-c"], "suites": {"DQ", "DCQ"}},
    "dev-blind-6": {"experiments": ["dev", "dev-c"], "suites": {"DK", "DCK"}},
    "dev-blind-7": {"experiments": ["dev", "dev-c"], "suites": {"DM", "DCM"}},
    "dev-blind-8": {"experiments": ["dev", "dev-c"], "suites": {"DN", "DCN"}},
    "dev-blind-9": {"experiments": ["dev", "dev-c"], "suites": {"DP", "DCP"}},
    "dev-blind-10": {"experiments": ["dev", "dev-c"], "suites": {"DS", "DCS"}},
    "dev-blind-11": {"experiments": ["dev", "dev-c"], "suites": {"DA", "DCA"}},
    "dev-blind-12": {"experiments": ["dev", "dev-c"], "suites": {"DH", "DCH"}},
    "dev-blind-13": {"experiments": ["dev", "dev-c"], "suites": {"DI", "DCI"}},
    "dev-blind-14": {"experiments": ["dev", "dev-c"], "suites": {"DD", "DCD"}},
    "dev-blind-15": {"experiments": ["dev", "dev-c"], "suites": {"EA", "ECA"}},
}


def suite_of(trial_id):
    """The suite id of a trial id ("dev:A:DT-03:C1" -> "DT")."""
    instruction = trial_id.split(":")[2]
    return instruction.rsplit("-", 1)[0]


def in_set(name, trial_id):
    spec = SETS[name]
    if trial_id.split(":")[0] not in spec["experiments"]:
        return False
    return spec["suites"] is None or suite_of(trial_id) in spec["suites"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build/release")
    ap.add_argument("--jobs", default="2")
    ap.add_argument("--scenarios", help="scenarios directory passed to both tools (default: theirs)")
    ap.add_argument("--planners", default="lip-llm,roco,smart-llm")
    ap.add_argument("--sets", default="shipped,dev-tune,dev-test")
    ap.add_argument("--out", help="run directory (default: a temporary one)")
    ap.add_argument("--no-run", action="store_true", help="reading accuracy only")
    ap.add_argument("--json", help="also write the numbers to this file")
    ap.add_argument("--show", choices=["wrong", "all"], help="print the trials read wrongly (or all)")
    args = ap.parse_args()
    sets = args.sets.split(",")
    experiments = sorted({e for s in sets for e in SETS[s]["experiments"]})

    scenarios = ["--scenarios", args.scenarios] if args.scenarios else []
    check = subprocess.run([os.path.join(args.build, "bench", "lipbench_reading_check"), *scenarios, *experiments],
                           check=True, capture_output=True, text=True)
    readings = [json.loads(line) for line in check.stdout.splitlines() if line.strip()]

    success = collections.defaultdict(dict)  # planner -> trial -> success
    if not args.no_run:
        out = args.out or tempfile.mkdtemp(prefix="lipbench-reading-")
        for e in experiments:
            run_dir = os.path.join(out, e)
            cmd = [os.path.join(args.build, "app", "lipbench"), "run", *scenarios, "--experiment", e, "--planners",
                   args.planners, "--jobs", args.jobs, "--no-trace", "--cache-mode", "off", "--out", run_dir]
            subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
            with open(os.path.join(run_dir, "trials.jsonl")) as f:
                for line in f:
                    r = json.loads(line)
                    success[r["planner"]][r["trial"]] = bool(r["success"])

    planners = args.planners.split(",")
    table = {}
    for s in sets:
        rows = [r for r in readings if in_set(s, r["trial"])]
        n = len(rows)
        entry = {
            "trials": n,
            "read": sum(r["reading"] == "right" for r in rows) / n if n else 0.0,
            "claims_done": sum(bool(r["claims_done"]) for r in rows),
            "max_read_us": max((r.get("read_us", 0) for r in rows), default=0),
        }
        for p in planners:
            vals = [v for t, v in success[p].items() if in_set(s, t)]
            entry[p] = sum(vals) / len(vals) if vals else None
        table[s] = entry
        if args.show:
            for r in rows:
                if args.show == "all" or r["reading"] != "right":
                    print(f"  {r['trial']}: {r['reading']}: {r.get('detail', '')}", file=sys.stderr)

    header = f"{'set':<10} {'trials':>6} {'read':>6} {'claims_done':>11} {'max_read_us':>11}" + "".join(
        f" {p:>9}" for p in planners)
    print(header)
    for s, e in table.items():
        line = f"{s:<10} {e['trials']:>6} {e['read']:>6.3f} {e['claims_done']:>11} {e['max_read_us']:>11}"
        for p in planners:
            line += f" {e[p]:>9.3f}" if e[p] is not None else f" {'-':>9}"
        print(line)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(table, f, indent=2)


if __name__ == "__main__":
    main()
