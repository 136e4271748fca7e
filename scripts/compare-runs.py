#!/usr/bin/env python3
"""Compares the results of two lipbench run directories, apart from timing and revision fields.

    scripts/compare-runs.py [--ignore FIELD]... [--no-default-ignores] [--quiet] DIR_A DIR_B

Compared: tables.json (Tables II-V), trials.jsonl (the records sorted by their key: trial,
planner, repeat) and the manifests' "run" object (what the results depend on). Fields whose
name is in the ignore set are removed at any depth before comparing. By default that set holds
the fields that measure the machine or name the build:

    time_s, time_ci            tables: mean process time (LLM time plus measured planner time)
    planner_time_s,
    process_time_s             records: measured planner compute time and its sum with LLM time
    git_revision,
    lipbench_version           manifest: which build made the run

Numbers agree when they differ by at most TOL + TOL * max(|a|, |b|) (--tolerance, default 1e-9):
simulated times come from CVODE's root finding, which places an event to about 1e-10 s, so
another sequence of integration steps moves them in the last digits. --tolerance 0 asks for
equality. Strings, integers, booleans and list lengths must be equal.

Where a record or table cell says its LLM time was measured live (llm_time_source "live",
time_sources containing "live"), its llm_time_s is a wall-clock measurement too and is left out.

Exit status: 0 when the runs agree, 1 when they differ (each difference is printed, the first
ones in full), 2 on a missing or malformed file.
"""

import argparse
import json
import sys
from pathlib import Path

DEFAULT_IGNORES = {
    "time_s",
    "time_ci",
    "planner_time_s",
    "process_time_s",
    "git_revision",
    "lipbench_version",
}
MAX_SHOWN = 20


class InputError(Exception):
    """A file of a run directory is missing or not what lipbench writes."""


def strip(value, ignored):
    """Returns value without the ignored fields (at any depth) and without live LLM times."""
    if isinstance(value, dict):
        live = value.get("llm_time_source") == "live" or "live" in (value.get("time_sources") or [])
        return {
            k: strip(v, ignored)
            for k, v in value.items()
            if k not in ignored and not (live and k == "llm_time_s")
        }
    if isinstance(value, list):
        return [strip(v, ignored) for v in value]
    return value


def read_json(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except FileNotFoundError:
        raise InputError(f"{path}: no such file")
    except json.JSONDecodeError as e:
        raise InputError(f"{path}: not valid JSON ({e})")


def read_records(path):
    """The records of a trials.jsonl by key; a duplicate key or a torn line is an error."""
    records = {}
    try:
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError(f"{path}: no such file")
    for number, line in enumerate(text.splitlines(), start=1):
        if not line.strip():
            continue
        try:
            record = json.loads(line)
        except json.JSONDecodeError as e:
            raise InputError(f"{path}:{number}: not valid JSON ({e})")
        key = (record.get("trial"), record.get("planner"), record.get("repeat", 0))
        if key in records:
            raise InputError(f"{path}:{number}: trial {key} appears twice")
        records[key] = record
    return records


def close(a, b, tolerance):
    """True when a and b are floats (one may be an integer) within the tolerance."""
    if isinstance(a, bool) or isinstance(b, bool) or not (isinstance(a, float) or isinstance(b, float)):
        return False
    if not isinstance(a, (int, float)) or not isinstance(b, (int, float)):
        return False
    return abs(a - b) <= tolerance + tolerance * max(abs(a), abs(b))


def differences(a, b, where, out, tolerance=0.0):
    """Appends a line for every place where a and b differ."""
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a:
                out.append(f"{where}.{k}: only in the second run: {json.dumps(b[k])[:200]}")
            elif k not in b:
                out.append(f"{where}.{k}: only in the first run: {json.dumps(a[k])[:200]}")
            else:
                differences(a[k], b[k], f"{where}.{k}", out, tolerance)
    elif isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        for i, (x, y) in enumerate(zip(a, b)):
            differences(x, y, f"{where}[{i}]", out, tolerance)
    elif close(a, b, tolerance):
        return
    elif a != b or type(a) is not type(b):
        out.append(f"{where}: {json.dumps(a)[:200]} vs {json.dumps(b)[:200]}")


def compare(dir_a, dir_b, ignored, tolerance=0.0):
    """The list of differences between the two run directories."""
    out = []
    tables_a = strip(read_json(Path(dir_a) / "tables.json"), ignored)
    tables_b = strip(read_json(Path(dir_b) / "tables.json"), ignored)
    differences(tables_a, tables_b, "tables.json", out, tolerance)

    records_a = read_records(Path(dir_a) / "trials.jsonl")
    records_b = read_records(Path(dir_b) / "trials.jsonl")
    for key in sorted(set(records_a) | set(records_b), key=lambda k: tuple(map(str, k))):
        name = f"trials.jsonl[{key[0]} {key[1]} {key[2]}]"
        if key not in records_b:
            out.append(f"{name}: only in the first run")
        elif key not in records_a:
            out.append(f"{name}: only in the second run")
        else:
            differences(strip(records_a[key], ignored), strip(records_b[key], ignored), name, out,
                        tolerance)

    run_a = strip(read_json(Path(dir_a) / "manifest.json").get("run"), ignored)
    run_b = strip(read_json(Path(dir_b) / "manifest.json").get("run"), ignored)
    differences(run_a, run_b, "manifest.json:run", out, tolerance)
    return out, len(records_a)


def main():
    parser = argparse.ArgumentParser(
        description="Compare two lipbench run directories apart from timing and revision fields."
    )
    parser.add_argument("first")
    parser.add_argument("second")
    parser.add_argument("--ignore", action="append", default=[], metavar="FIELD",
                        help="also ignore this field name (at any depth); repeatable")
    parser.add_argument("--no-default-ignores", action="store_true",
                        help="compare the timing and revision fields too")
    parser.add_argument("--tolerance", type=float, default=1e-9, metavar="TOL",
                        help="numbers agree within TOL absolute plus TOL relative (default 1e-9)")
    parser.add_argument("--quiet", "-q", action="store_true", help="print nothing when equal")
    args = parser.parse_args()
    ignored = set(args.ignore) | (set() if args.no_default_ignores else DEFAULT_IGNORES)
    try:
        diffs, trials = compare(args.first, args.second, ignored, args.tolerance)
    except InputError as e:
        print(f"compare-runs: error: {e}", file=sys.stderr)
        return 2
    if diffs:
        print(f"compare-runs: {args.first} and {args.second} differ in {len(diffs)} places:",
              file=sys.stderr)
        for line in diffs[:MAX_SHOWN]:
            print(f"  {line}", file=sys.stderr)
        if len(diffs) > MAX_SHOWN:
            print(f"  ... and {len(diffs) - MAX_SHOWN} more", file=sys.stderr)
        return 1
    if not args.quiet:
        print(f"compare-runs: equal: tables.json, {trials} trial records and the run settings "
              f"(numbers within {args.tolerance:g}; ignoring {', '.join(sorted(ignored))})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
