#!/usr/bin/env python3
"""Where a trial's instructions go, from a callgrind profile of `lipbench run` (docs/performance.md).

Usage: bench/callgrind_breakdown.py CALLGRIND_OUT TRIALS
  CALLGRIND_OUT: written by
    valgrind --tool=callgrind --callgrind-out-file=OUT lipbench run ... --jobs 1 --out DIR
  TRIALS: the number of trials that run made.
Prints, per category, the inclusive instruction count (Ir) per trial and its share of the trial
loop (run_trial). Categories are disjoint by construction: each is the inclusive cost of the
functions named below, minus the categories nested inside it.
"""

import re
import subprocess
import sys

ABI = r"(?:\[abi:cxx11\])?"
# Inclusive costs of these functions (the largest match where a name has several variants).
FUNCTIONS = {
    "workers": r"^lipbench::experiments::execute_units\(",
    "run_trial": r"^lipbench::run_trial" + ABI + r"\(",
    "simulator": r"^lipbench::Simulator::run_round" + ABI + r"\(",
    "cvode": r"^CVode$",
    "cache_generate": r"^lipbench::Result<lipbench::llm::GenerateResponse, lipbench::llm::LlmError> "
                      r"lipbench::llm::CachedLanguageModel::call",
    "cache_score": r"^lipbench::Result<lipbench::llm::ScoreResponse, lipbench::llm::LlmError> "
                   r"lipbench::llm::CachedLanguageModel::call",
    "reference_generate": r"^lipbench::llm::\(anonymous namespace\)::ReferenceModel::generate\(",
    "reference_score": r"^lipbench::llm::\(anonymous namespace\)::ReferenceModel::score\(",
    # Inclusive over every caller (count_prompt_tokens and TokenCountMemo's misses call it).
    "count_tokens": r"^lipbench::llm::count_tokens" + ABI + r"\(",
    "approximate_tokens": r"^lipbench::llm::approximate_tokens" + ABI + r"\(",
    "render_observation": r"^lipbench::render_observation" + ABI + r"\(",
    "catalog": r"^lipbench::ScenarioCatalog::load" + ABI + r"\(",
    "tables": r"^lipbench::experiments::write_tables" + ABI + r"\(",
    "report": r"^lipbench::experiments::write_report" + ABI + r"\(",
}


def inclusive_costs(path):
    text = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--threshold=100", path],
                          check=True, capture_output=True, text=True).stdout
    costs, total = {}, 0
    line_re = re.compile(r"^\s*([\d,]+) \([ \d.]+%\)\s+(.*?)(?: \[[^\]]*\])?$")
    for line in text.splitlines():
        m = line_re.match(line)
        if not m:
            continue
        value, name = int(m.group(1).replace(",", "")), m.group(2)
        if name == "PROGRAM TOTALS":
            total = value
            continue
        name = re.sub(r"^[^:]*?:(?=[A-Za-z_(])", "", name, count=1) if name.startswith(("???:", ".", "/")) else name
        costs[name] = max(value, costs.get(name, 0))
    return costs, total


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    costs, program = inclusive_costs(sys.argv[1])
    trials = int(sys.argv[2])
    f = {}
    for key, pattern in FUNCTIONS.items():
        rx = re.compile(pattern)
        f[key] = max((c for name, c in costs.items() if rx.search(name)), default=0)
    cache = f["cache_generate"] + f["cache_score"]
    reference = f["reference_generate"] + f["reference_score"]
    # TokenCountMemo's look-ups count as the reference model's own work.
    tokens = f["count_tokens"] + f["approximate_tokens"]
    loop = f["run_trial"] or 1
    rows = [
        ("simulator and CVODE motion (run_round)", f["simulator"]),
        ("  of which inside CVode", f["cvode"]),
        ("reference model: reading and answering", reference - tokens),
        ("token counting (in the reference model)", tokens),
        ("response cache: keys, SQLite, JSON", max(0, cache - reference)),
        ("observation rendering", f["render_observation"]),
        # Without a cache (the reference backend's default) the model is called directly.
        ("planners' own work and the rest of the loop",
         loop - f["simulator"] - max(cache, reference) - f["render_observation"]),
    ]
    print(f"{'per trial (Ir = instructions)':<46} {'Ir/trial':>12} {'share':>8}")
    for name, value in rows:
        print(f"{name:<46} {value / trials:>12,.0f} {100 * value / loop:>7.1f}%")
    print(f"{'trial loop (run_trial)':<46} {loop / trials:>12,.0f} {100.0:>7.1f}%")
    print(f"{'record writing (to_json, dump, fwrite)':<46} {(f['workers'] - loop) / trials:>12,.0f}")
    print(f"{'outside the workers, per trial of this run:':<46}")
    for name, key in (("  scenario catalog load", "catalog"), ("  tables", "tables"),
                      ("  report.html", "report")):
        print(f"{name:<46} {f[key] / trials:>12,.0f}")
    print(f"{'whole process':<46} {program / trials:>12,.0f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
