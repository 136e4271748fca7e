#!/usr/bin/env python3
"""Replays LiP-LLM's successful trials of a run with a changed dependency graph or skill list, to
estimate what a mechanism of the model would do to the steps before it is built.

    scripts/replay-lip-llm-steps.py RUN_DIR [--mechanism NAME]... [--rates R,R,...]
                                    [--draws N] [--seed S]

RUN_DIR holds a `lipbench run` with LiP-LLM records (trials.jsonl). For every successful
LiP-LLM trial with one skill list, the replay takes the recorded list, the recorded dependency
edges and, per skill, the weights the allocation gave each robot when that skill was a root;
it then reruns Algorithm 2 (roots, then the assignment of robots to roots that maximises the
summed weights, one skill per robot, until every node is done) and counts the steps. Trials
whose recorded steps the replay does not reproduce (a robot's weights that changed between
steps, a refused skill) are left out and counted.

Mechanisms (each drawn anew, N draws per trial):
  chain-answer      with probability R per answer, the edges are the list's order (v_i -> v_i+1)
                    instead of the true dependencies
  chain-pair        each adjacent pair of the list gets the edge v_i -> v_i+1 with probability R
  chain-pair-robots as chain-pair with probability 1 - (1 - R)^(robots - 1)
  detour-step       before each skill, with probability R, a redundant skill of the same object
                    (the same robots can run it) that the skill must wait for
  extra-step        before each skill, with probability R, a redundant skill with the same
                    robots and no edges (a harmless repeat)
The replay keeps every trial's success: it is the best case of a mechanism, one that costs steps
and never a trial. Printed: SPL / success of the replayed trials per environment (the mean of
l_i / max(p_i, l_i)), at rate 0 the recorded steps.
"""

import argparse
import collections
import json
import random
import sys
from pathlib import Path


def replayable(record):
    """The trial as the replay needs it, or None when it has no single skill list."""
    lists = [e for e in record["trace"] if e["event"] == "skill_list"]
    graphs = [e for e in record["trace"] if e["event"] == "dependencies"]
    rounds = [e for e in record["trace"] if e["event"] == "allocation"]
    if len(lists) != 1 or not graphs or not rounds:
        return None
    n = len(lists[0]["skills"])
    weights = {}
    for r in rounds:
        for robot, row in enumerate(r["weights"]):
            for k, node in enumerate(r["roots"]):
                weights.setdefault(node, [0.0] * len(r["robots"]))
                weights[node][robot] = max(weights[node][robot], row[k])
    if len(weights) != n:
        return None
    return {
        "env": record["trial"].split(":")[1],
        "n": n,
        "edges": [tuple(e) for e in graphs[-1]["edges"]],
        "weights": weights,
        "robots": len(rounds[0]["robots"]),
        "min_steps": record["min_steps"],
        "steps": record["steps"],
    }


def assignment(roots, weights, robots):
    """The roots run this step: the assignment with the largest summed weight."""
    memo = {}

    def best(robot, used):
        if robot == robots:
            return 0.0, ()
        if (robot, used) in memo:
            return memo[(robot, used)]
        result = best(robot + 1, used)
        for k, node in enumerate(roots):
            w = weights[node][robot]
            if used >> k & 1 or w <= 0:
                continue
            value, chosen = best(robot + 1, used | 1 << k)
            if value + w > result[0] + 1e-12:
                result = (value + w, chosen + (node,))
        memo[(robot, used)] = result
        return result

    return best(0, 0)[1]


def steps(n, edges, weights, robots):
    """Algorithm 2's steps for nodes 1..n, or None when it stalls."""
    parents = collections.defaultdict(set)
    for a, b in edges:
        parents[b].add(a)
    done, count = set(), 0
    while len(done) < n:
        roots = [v for v in range(1, n + 1) if v not in done and parents[v] <= done][:10]
        chosen = assignment(roots, weights, robots)
        if not chosen or count > 100:
            return None
        done |= set(chosen)
        count += 1
    return count


def changed(trial, mechanism, rate, rng):
    """The trial's nodes, edges and weights after one draw of the mechanism."""
    n, edges, weights = trial["n"], list(trial["edges"]), dict(trial["weights"])
    if mechanism == "chain-answer":
        if rng.random() < rate:
            edges = [(i, i + 1) for i in range(1, n)]
    elif mechanism in ("chain-pair", "chain-pair-robots"):
        if mechanism == "chain-pair-robots":
            rate = 1 - (1 - rate) ** (trial["robots"] - 1)
        for i in range(1, n):
            if rng.random() < rate and (i, i + 1) not in edges:
                edges.append((i, i + 1))
    else:  # detour-step, extra-step
        number, extra, m = {}, {}, 0
        for k in range(1, n + 1):
            if rng.random() < rate:
                m += 1
                extra[k] = m
            m += 1
            number[k] = m
        new_edges = [(number[a], number[b]) for a, b in edges]
        new_weights = {number[k]: weights[k] for k in number}
        for k, x in extra.items():
            new_weights[x] = weights[k]
            if mechanism == "detour-step":
                new_edges += [(number[a], x) for a, b in edges if b == k]
                new_edges.append((x, number[k]))
        n, edges, weights = m, new_edges, new_weights
    return n, edges, weights


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run_dir", type=Path)
    parser.add_argument("--mechanism", action="append",
                        choices=["chain-answer", "chain-pair", "chain-pair-robots",
                                 "detour-step", "extra-step"])
    parser.add_argument("--rates", default="0.1,0.2,0.3")
    parser.add_argument("--draws", type=int, default=20)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    mechanisms = args.mechanism or ["chain-answer", "chain-pair", "chain-pair-robots",
                                    "detour-step", "extra-step"]
    rates = [float(r) for r in args.rates.split(",")]

    trials, left_out = [], collections.Counter()
    with open(args.run_dir / "trials.jsonl") as f:
        for line in f:
            record = json.loads(line)
            if record["planner"] != "lip-llm" or not record["success"]:
                continue
            trial = replayable(record)
            if trial and steps(trial["n"], trial["edges"], trial["weights"],
                               trial["robots"]) == trial["steps"]:
                trials.append(trial)
            else:
                left_out[record["trial"].split(":")[1]] += 1
    if not trials:
        sys.exit("no successful LiP-LLM trial to replay in " + str(args.run_dir))
    kept = collections.Counter(t["env"] for t in trials)
    envs = sorted(kept)
    print("replayed successful trials: " +
          ", ".join(f"{e} {kept[e]} (left out {left_out[e]})" for e in envs))

    def spl_per_success(step_of):
        values = collections.defaultdict(list)
        for t in trials:
            for p in step_of(t):
                if p is not None:
                    values[t["env"]].append(t["min_steps"] / max(p, t["min_steps"]))
        return "  ".join(f"{e} {sum(values[e]) / len(values[e]):.3f}" for e in envs)

    print(f"{'recorded':24} {spl_per_success(lambda t: [t['steps']])}")
    rng = random.Random(args.seed)
    for mechanism in mechanisms:
        for rate in rates:
            def draws(t):
                return [steps(*changed(t, mechanism, rate, rng)[:3], t["robots"])
                        for _ in range(args.draws)]
            print(f"{mechanism + ' ' + str(rate):24} {spl_per_success(draws)}")


if __name__ == "__main__":
    main()
