#!/usr/bin/env python3
"""Runs a bounded sample of bad, faulty and interrupted `lipbench` invocations, the issue's
areas, and counts per area: crashes, unclear errors and lost or wrong results
(docs/reliability.md, "The issue's table after the fixes").

Usage: fuzz/bad_invocations.py [--lipbench PATH] [--plugins DIR] [--verbose]
  --lipbench PATH  the program (default build/release/app/lipbench)
  --plugins DIR    where the test plugins are (default: tests/harness beside the program's
                   build directory); the plugin area is skipped without them

An invocation is a crash when it dies of a signal, exits above 128 (130, interrupted, aside) or
prints a sanitizer report. It is an unclear error when it exits with a status other than the
documented one (2 for usage and input errors, 1 for a completed command whose result is a
failure), prints no error, prints more than one line of error for one mistake where one is
expected, does not name the file, option or value at fault, or runs past its time limit. A
lost or wrong result is a run directory that no longer resumes to the tables of a clean run,
a record lost, or an `assign` answer that disagrees with the brute-force optimum. Exit status 0
when every count is zero, 1 otherwise.
"""
import argparse
import collections
import json
import os
import pathlib
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
TRIAL = "exp1:A:G1-01:C1"
SMALL_RUN = ["--experiment", "exp1", "--env", "A", "--groups", "G1", "--constraints", "C1",
             "--planners", "lip-llm"]


class Tally:
    def __init__(self, verbose):
        self.rows = collections.OrderedDict()
        self.findings = []
        self.verbose = verbose

    def count(self, area, kind=None, what=""):
        row = self.rows.setdefault(area, collections.Counter())
        row["tried"] += 1
        if kind:
            row[kind] += 1
            self.findings.append(f"{area}: {kind}: {what}")
            print(f"FINDING {area}: {kind}: {what}", file=sys.stderr)
        elif self.verbose:
            print(f"ok {area}: {what}", file=sys.stderr)


class Runner:
    def __init__(self, lipbench, tally, scratch):
        self.lipbench = str(lipbench)
        self.tally = tally
        self.scratch = scratch

    def run(self, arguments, stdin=None, timeout=120, cwd=None):
        start = time.monotonic()
        try:
            done = subprocess.run([self.lipbench] + [str(a) for a in arguments], input=stdin,
                                  capture_output=True, timeout=timeout, cwd=cwd or self.scratch)
            return done.returncode, done.stdout.decode(errors="replace"), \
                done.stderr.decode(errors="replace"), time.monotonic() - start
        except subprocess.TimeoutExpired:
            return None, "", "", time.monotonic() - start

    def check(self, area, arguments, exits=(2,), names=(), one_line=True, stdin=None,
              timeout=120, listed=False):
        """One invocation that must end with one of `exits` and an error naming each of
        `names` (on stderr; on stdout too for a command that lists its errors there, `listed`);
        returns (status, stdout, stderr)."""
        status, out, err, seconds = self.run(arguments, stdin, timeout)
        what = " ".join(str(a) for a in arguments)[:160]
        kind = classify(status, err + out if listed else err, exits, names, one_line, seconds)
        self.tally.count(area, kind[0] if kind else None,
                         f"{what} -> {kind[1] if kind else status}")
        return status, out, err


def classify(status, err, exits, names, one_line, seconds):
    if status is None:
        return "unclear", f"no answer after {seconds:.0f} s"
    if (status < 0 or (status > 128 and status not in exits) or "Sanitizer" in err
            or "runtime error:" in err):
        return "crashes", f"status {status}: {err.strip()[-300:]}"
    if status not in exits:
        return "unclear", f"status {status}, expected {exits}: {err.strip()[:300]}"
    if status != 0 and names and not err.strip():
        return "unclear", "no error message"
    errors = [line for line in err.splitlines() if "error" in line]
    if one_line and len(errors) > 1:
        return "unclear", f"{len(errors)} error lines: {err.strip()[:300]}"
    missing = [name for name in names if str(name) not in err] if status != 0 else []
    if missing:
        return "unclear", f"does not name {missing}: {err.strip()[:300]}"
    return None


def write(path, content):
    path = pathlib.Path(path)
    path.write_bytes(content if isinstance(content, bytes) else content.encode())
    return path


# ---- execute plans -------------------------------------------------------------------------

def execute_plans(r, d):
    area = "execute plans"
    shown = json.loads(r.run(["scenarios", "show", TRIAL, "--json"])[1])
    plan = json.dumps({"steps": shown["reference_plan"]})
    r.check(area, ["execute", "--scenario", TRIAL, "--plan", write(d / "good.json", plan)],
            exits=(0,))
    bad = {
        "empty": "", "truncated": plan[: len(plan) // 2], "not-object": "[1, 2]",
        "steps-number": '{"steps": 5}', "steps-missing": '{"plan": []}',
        "overflow": plan.replace('"steps"', '"x": 1e999, "steps"'),
        "utf8": plan.replace("middle", "mid\xffdle").encode("latin-1"),
        "nul": plan.replace("middle", "mid\0dle"),
        "deep": "[" * 200000 + "]" * 200000,
        "skill-junk": plan.replace("pick_and_place(red block, middle)", "pick_and_place(red"),
        "unknown-spot": plan.replace("middle", "the moon"),
        "unknown-robot": plan.replace('"robot1"', '"robot9"'),
        "step-not-object": '{"steps": [["robot1"]]}',
        "skill-number": '{"steps": [{"robot1": 7}]}',
    }
    for name, text in bad.items():
        path = write(d / f"plan-{name}.json", text)
        # A plan that parses but names what the world lacks is refused like an unreadable one.
        r.check(area, ["execute", "--scenario", TRIAL, "--plan", path], names=[path.name])
    r.check(area, ["execute", "--scenario", TRIAL, "--plan", d], names=[d.name])
    r.check(area, ["execute", "--scenario", TRIAL, "--plan", "/dev/zero"], names=["/dev/zero"])
    r.check(area, ["execute", "--scenario", TRIAL, "--plan", d / "absent.json"],
            names=["absent.json"])
    # A plan that runs but does not reach the goal: a result, exit 1.
    first_step = json.dumps({"steps": shown["reference_plan"][:1]})
    r.check(area, ["execute", "--scenario", TRIAL, "--plan", write(d / "short.json", first_step)],
            exits=(1,), one_line=False, listed=True, names=["Goal: not satisfied"])
    r.check(area, ["execute", "--scenario", "exp1:A:G1-01:C9", "--plan", d / "good.json"],
            names=["C9"])


# ---- scenario files ------------------------------------------------------------------------

def scenario_files(r, d):
    area = "scenario files"
    source = json.loads((ROOT / "scenarios/environments/A.json").read_text())

    def mutated(name, change, names=None, exits=(1, 2)):
        env = json.loads(json.dumps(source))
        text = change(env)
        path = write(d / f"A-{name}.json", text if isinstance(text, (str, bytes))
                     else json.dumps(env))
        r.check(area, ["scenarios", "validate", path], exits=exits, names=names or [path.name],
                one_line=False, timeout=180, listed=True)

    def first_spot(env):
        return env["areas"][0]["spots"][0]

    mutated("truncated", lambda env: json.dumps(env)[:400])
    mutated("overflow", lambda env: json.dumps(env).replace("0.3", "1e999", 1))
    mutated("far-spot", lambda env: first_spot(env).update(position=[1e300, 0]))
    mutated("nan-text", lambda env: json.dumps(env).replace("0.3", "NaN", 1))
    mutated("colon-name", lambda env: env.update(name="A:1"))
    mutated("no-arms", lambda env: env.update(arms=[]))
    mutated("spot-string", lambda env: first_spot(env).update(position="left"))
    mutated("unknown-field", lambda env: env.update(colour="red"))
    mutated("utf8", lambda env: json.dumps(env, ensure_ascii=False).replace(
        "living", "liv\xffing").encode("latin-1"))
    mutated("not-object", lambda env: "[]")
    # validate lists every error on stdout and exits 1 (docs/reliability.md, "Exit statuses").
    r.check(area, ["scenarios", "validate", d], exits=(1,), names=[d.name], one_line=False,
            listed=True)
    r.check(area, ["scenarios", "validate", d / "absent.json"], exits=(1,),
            names=["absent.json"], listed=True)
    r.check(area, ["scenarios", "show", "exp1:A:G1-99:C1"], names=["exp1:A:G1-99:C1"])
    r.check(area, ["scenarios", "show", "exp1:A"], names=["exp1:A"])


# ---- assign --------------------------------------------------------------------------------

def assign(r, d):
    area = "assign"
    solvers = ["sap", "ipopt", "simplex", "greedy", "brute"]
    bad = {
        "empty": "", "no-weights": "{}", "ragged": '{"weights": [[1, 2], [3]]}',
        "text": '{"weights": [["a"]]}', "overflow": '{"weights": [[1e999]]}',
        "huge": '{"weights": [[1.7e308, 1.7e308], [1.7e308, 1.7e308]]}',
        "negative": '{"weights": [[-1, 2]]}',
        "forbidden-shape": '{"weights": [[1, 2]], "forbidden": [[true]]}',
        "nan": '{"weights": [[NaN]]}',
    }
    for name, text in bad.items():
        path = write(d / f"assign-{name}.json", text)
        for solver in ("sap", "simplex"):
            status, out, err = r.check(area, ["assign", "--solver", solver, "--input", path],
                                       exits=(0, 2), names=[])
            if status == 0:
                value = json.loads(out).get("objective")
                if not isinstance(value, (int, float)):
                    r.tally.count(area, "wrong", f"{name} with {solver}: objective {value}")
    big = d / "assign-3000.json"
    write(big, json.dumps({"weights": [[1.0] * 3000] * 3000}))
    r.check(area, ["assign", "--solver", "simplex", "--input", big], names=["3000"])
    r.check(area, ["assign", "--input", "/dev/zero"], names=["/dev/zero"])
    r.check(area, ["assign", "--input", d], names=[d.name])
    # Agreement on random problems (subnormal, tiny and ordinary weights, forbidden pairs).
    generator = random.Random(21)
    for number in range(12):
        robots, skills = generator.randint(1, 4), generator.randint(1, 5)
        scale = generator.choice([1.0, 1e-7, 1e-300, 5e-324, 1e300])
        weights = [[generator.choice([0.0, generator.random() * scale]) for _ in range(skills)]
                   for _ in range(robots)]
        problem = write(d / f"random{number}.json", json.dumps({"weights": weights}))
        answers = {}
        for solver in solvers:
            status, out, err = r.check(area, ["assign", "--solver", solver, "--input", problem],
                                       exits=(0,))
            if status == 0:
                answers[solver] = json.loads(out).get("objective")
        best = answers.get("brute")
        for solver, value in answers.items():
            if solver == "greedy" or best is None:
                continue
            if not isinstance(value, (int, float)) or abs(value - best) > 1e-9 * max(1.0, best):
                r.tally.count(area, "wrong", f"{problem.name}: {solver} {value} != brute {best}")


# ---- runs, resume, concurrency -------------------------------------------------------------

# Fields that count where answers came from (cache hits, attempts, replayed time), which a run
# from a cache changes by design.
CACHE_ACCOUNTING = ["cache_hit_rate", "time_sources", "total_cache_hits", "cache_hits",
                    "llm_attempts", "llm_time_source"]


def compare(r, area, clean, other, what, ignore=()):
    done = subprocess.run([sys.executable, str(ROOT / "scripts/compare-runs.py"), "--quiet",
                           *[f"--ignore={field}" for field in ignore], str(clean), str(other)],
                          capture_output=True)
    r.tally.count(area, "wrong" if done.returncode else None,
                  f"{what}: {done.stdout.decode()[-300:] if done.returncode else 'tables equal'}")


def runs(r, d):
    area = "runs, resume, concurrency"
    clean = d / "clean"
    r.check(area, ["run", *SMALL_RUN, "--out", clean], exits=(0,), one_line=False)
    records = (clean / "trials.jsonl").read_text().splitlines(keepends=True)

    # Interrupted after 3 records (killed like kill -9, with a torn line), then resumed.
    cut = d / "cut"
    r.check(area, ["run", *SMALL_RUN, "--out", cut, "--stop-after", "3"], exits=(137,),
            one_line=False)
    r.check(area, ["run", *SMALL_RUN, "--out", cut, "--resume"], exits=(0,), one_line=False)
    compare(r, area, clean, cut, "stop-after 3, resume")

    # SIGINT and SIGTERM mid-run, then resume.
    for number, sent in enumerate((signal.SIGINT, signal.SIGTERM)):
        out = d / f"signal{number}"
        process = subprocess.Popen([r.lipbench, "run", *SMALL_RUN, "--jobs", "1", "--out",
                                    str(out)], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        time.sleep(0.4)
        process.send_signal(sent)
        process.wait(timeout=60)
        r.check(area, ["run", *SMALL_RUN, "--out", out, "--resume"], exits=(0,), one_line=False)
        compare(r, area, clean, out, f"{signal.Signals(sent).name}, resume")

    def damaged(name, change, exits, names):
        out = d / name
        shutil.copytree(clean, out)
        lines = list(records)
        write(out / "trials.jsonl", change(lines))
        status, _, _ = r.check(area, ["run", *SMALL_RUN, "--out", out, "--resume"], exits=exits,
                               names=names, one_line=False)
        if status == 0:
            compare(r, area, clean, out, f"{name}, resume")

    damaged("torn-last", lambda l: "".join(l)[:-40], (0,), [])
    damaged("no-newline", lambda l: "".join(l)[:-1], (0,), [])
    damaged("corrupt-middle", lambda l: "".join(l[:5] + ['{"trial": garbage\n'] + l[6:]), (2,),
            ["trials.jsonl", "6"])
    damaged("duplicate", lambda l: "".join(l[:5] + [l[4]] + l[5:]), (2,), ["trials.jsonl"])
    damaged("missing-field", lambda l: "".join(
        l[:2] + [json.dumps({k: v for k, v in json.loads(l[2]).items() if k != "success"}) +
                 "\n"] + l[3:]), (2,), ["trials.jsonl", "3"])
    damaged("empty-lines", lambda l: "".join(l[:4] + ["\n", "\n"] + l[4:]), (0, 2),
            ["trials.jsonl"])

    # Changed settings on resume; two writers on one directory.
    r.check(area, ["run", *SMALL_RUN[:-1], "roco", "--out", clean, "--resume"], exits=(2,),
            names=["run.planners"], one_line=False)
    busy = d / "busy"
    first = subprocess.Popen([r.lipbench, "run", *SMALL_RUN, "--jobs", "1", "--out", str(busy)],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(0.3)
    status, _, err = r.check(area, ["run", *SMALL_RUN, "--out", busy], names=[str(first.pid)])
    first.wait(timeout=120)
    compare(r, area, clean, busy, "second writer refused, first run")
    r.check(area, ["report", d / "absent"], names=["absent"])
    r.check(area, ["report", write(d / "file-as-run", "x")], names=["file-as-run"])
    r.check(area, ["merge", "--out", d / "merged", d / "absent1", d / "absent2"],
            names=["absent1"], one_line=False)


# ---- cache ---------------------------------------------------------------------------------

def cache(r, d):
    area = "cache"
    clean = d / "clean-cached"
    db = d / "cache.sqlite"
    r.check(area, ["run", *SMALL_RUN, "--out", clean, "--cache", db], exits=(0,), one_line=False)
    r.check(area, ["run", *SMALL_RUN, "--out", d / "replayed", "--cache", db, "--cache-mode",
                   "replay"], exits=(0,), one_line=False)
    compare(r, area, clean, d / "replayed", "replay of an intact cache", CACHE_ACCOUNTING)

    def damaged_copy(name, change):
        copy = d / f"cache-{name}.sqlite"
        shutil.copy(db, copy)
        data = bytearray(copy.read_bytes())
        change(data)
        copy.write_bytes(bytes(data))
        return copy

    for name, change in [("zeroed", lambda b: b.__setitem__(slice(4096, 12288), bytes(8192))),
                         ("garbage", lambda b: b.__setitem__(slice(len(b) // 2, len(b) // 2 + 64),
                                                             b"\xab" * 64)),
                         ("truncated", lambda b: b.__delitem__(slice(len(b) // 2, None)))]:
        copy = damaged_copy(name, change)
        # replay: the run fails, naming the cache; rw: damaged entries are asked again.
        # Exit 1: the run completed, with the damaged entries' trials errored and counted; 0
        # when the damage lies where no entry of this run is read (then the tables must hold).
        status, _, _ = r.check(area, ["run", *SMALL_RUN, "--out", d / f"replay-{name}",
                                      "--cache", copy, "--cache-mode", "replay"],
                               exits=(0, 1, 2), names=[copy.name], one_line=False)
        if status == 0:
            compare(r, area, clean, d / f"replay-{name}", f"replay of a {name} cache",
                    CACHE_ACCOUNTING)
        copy = damaged_copy(name + "-rw", change)
        status, _, _ = r.check(area, ["run", *SMALL_RUN, "--out", d / f"rw-{name}", "--cache",
                                      copy], exits=(0, 2), names=[], one_line=False)
        if status == 0:
            compare(r, area, clean, d / f"rw-{name}", f"rw run on a {name} cache",
                    CACHE_ACCOUNTING)
    readonly = d / "readonly"
    readonly.mkdir()
    shutil.copy(db, readonly / "cache.sqlite")
    (readonly / "cache.sqlite").chmod(0o444)
    readonly.chmod(0o555)
    as_root = os.geteuid() == 0
    if not as_root:
        r.check(area, ["run", *SMALL_RUN, "--out", d / "ro-rw", "--cache",
                       readonly / "cache.sqlite"], names=["cache.sqlite"], one_line=False)
    r.check(area, ["run", *SMALL_RUN, "--out", d / "ro-replay", "--cache",
                   readonly / "cache.sqlite", "--cache-mode", "replay"], exits=(0,),
            one_line=False)
    readonly.chmod(0o755)
    r.check(area, ["cache", "stats", "--cache", write(d / "not-a-cache.sqlite", "hello")],
            names=["not-a-cache.sqlite"])
    r.check(area, ["cache", "stats", "--cache", d], names=[d.name])
    r.check(area, ["cache", "import", "--cache", d / "new.sqlite",
                   write(d / "bad.jsonl", '{"key": 1}\n')], names=["bad.jsonl"])
    r.check(area, ["cache", "import", "--cache", d / "new2.sqlite",
                   write(d / "torn.jsonl", '{"k')], names=["torn.jsonl"])


# ---- plugins -------------------------------------------------------------------------------

def plugins(r, d, plugin_dir):
    area = "plugins"
    def lib(name):
        return plugin_dir / f"libtest_{name}.so"
    r.check(area, ["run", *SMALL_RUN, "--plugin", d / "absent.so", "--out", d / "p1"],
            names=["absent.so"])
    r.check(area, ["run", *SMALL_RUN, "--plugin", write(d / "text.so", "not a library"),
                   "--out", d / "p2"], names=["text.so"])
    r.check(area, ["run", *SMALL_RUN, "--plugin", d, "--out", d / "p3"], names=[d.name])
    if not lib("good_plugin").exists():
        print(f"plugins: no test plugins in {plugin_dir}; only the file errors were run",
              file=sys.stderr)
        return
    for name in ("no_entry_plugin", "wrong_version_plugin", "plain_library"):
        r.check(area, ["run", *SMALL_RUN, "--plugin", lib(name), "--out", d / f"p-{name}"],
                names=[lib(name).name])
    r.check(area, ["run", *SMALL_RUN, "--plugin", lib("good_plugin"), "--plugin",
                   lib("good_plugin"), "--out", d / "p-twice"], names=["good_plugin"])
    # A plugin whose registration throws: refused as a whole, naming the file.
    r.check(area, ["run", *SMALL_RUN, "--plugin", lib("failing_plugin"), "--out",
                   d / "p-failing"], names=[lib("failing_plugin").name])
    # A good plugin: its planner runs beside the built-in one.
    out = d / "p-good"
    r.check(area, ["run", *SMALL_RUN[:-1], "lip-llm,test-idle", "--plugin", lib("good_plugin"),
                   "--out", out], exits=(0, 1), one_line=False)
    lines = [json.loads(l) for l in (out / "trials.jsonl").read_text().splitlines()] \
        if (out / "trials.jsonl").exists() else []
    planners = collections.Counter(l["planner"] for l in lines)
    r.tally.count(area, None if planners["lip-llm"] == planners["test-idle"] == 15 else "wrong",
                  f"good plugin beside lip-llm: records per planner {dict(planners)}")


# ---- CLI -----------------------------------------------------------------------------------

def cli(r, d):
    area = "CLI"
    out = ["--out", d / "cli"]
    cases = [
        (["frobnicate"], ["frobnicate"]),
        (["run", "--frobnicate", *out], ["--frobnicate"]),
        (["run", "--repeats", "0", *out], ["--repeats", "1 to 1000"]),
        (["run", "--repeats", "10000000", *out], ["--repeats", "1 to 1000"]),
        (["run", "--repeats", "1e999", *out], ["--repeats"]),
        (["run", "--repeats", "abc", *out], ["--repeats"]),
        (["run", "--jobs", "-1", *out], ["--jobs"]),
        (["run", "--jobs", "1.5", *out], ["--jobs"]),
        (["run", "--shard", "0/3", *out], ["--shard"]),
        (["run", "--shard", "4/3", *out], ["--shard"]),
        (["run", "--shard", "a/b", *out], ["--shard"]),
        (["run", "--shard", "1/99999999999999999999", *out], ["--shard"]),
        (["run", "--step-limit", "-5", *out], ["--step-limit"]),
        (["run", "--mode", "fast", *out], ["--mode"]),
        (["run", "--experiment", "exp9", *out], ["exp9"]),
        (["run", "--env", "Z", *out], ["Z"]),
        (["run", "--groups", "G9", *out], ["G9"]),
        (["run", "--constraints", "C9", *out], ["C9"]),
        (["run", "--levels", "L9", *out], ["L9"]),
        (["run", "--planners", "nobody", *out], ["nobody"]),
        (["run", "--planners", "lip-llm@", *out], ["lip-llm@"]),
        (["run", "--planners", "@x", *out], ["@x"]),
        (["run", "--planner-param", "alpha=0.5", *out], ["--planner-param"]),
        (["run", "--planner-param", "lip-llm:alpha", *out], ["--planner-param"]),
        (["run", "--planner-param", ":alpha=1", *out], ["--planner-param"]),
        (["run", "--planner-param", "lip-llm:=1", *out], ["--planner-param"]),
        (["run", "--planner-param", "lip-llm:alpha=abc", *out], ["alpha"]),
        (["run", "--planner-param", "lip-llm:alpha=1e999", *out], ["alpha"]),
        (["run", "--planner-param", "lip-llm:alpha=2", *out], ["alpha"]),
        (["run", "--planner-param", "lip-llm:solver=magic", *out], ["solver"]),
        (["run", "--planner-param", "lip-llm:nonsense=1", *out], ["nonsense"]),
        (["run", "--planner-param", "roco:max_calls=99999999999999999999", *out], ["max_calls"]),
        (["run", "--planner-param", "roco:max_calls=-3", *out], ["max_calls"]),
        (["run", "--planner-param", "ghost:alpha=1", *out], ["ghost"]),
        (["run", "--llm-for", "roco", *out], ["--llm-for"]),
        (["run", "--llm-for", "=reference", *out], ["--llm-for"]),
        (["run", "--llm-for", "ghost=reference", *out], ["ghost"]),
        (["run", "--llm-for", "roco=nothing", *out], ["nothing"]),
        (["run", "--llm", "nothing", *out], ["nothing"]),
        (["run", "--llm", "reference:frobnicate=1", *out], ["frobnicate"]),
        (["run", "--llm", "reference:name_noise=2", *out], ["name_noise"]),
        (["run", "--llm", "reference:name_noise=abc", *out], ["name_noise"]),
        (["run", "--llm", "reference:profile=gpt-9", *out], ["gpt-9"]),
        (["run", "--llm", "openai", *out], ["openai"]),
        (["run", "--cache-mode", "sometimes", *out], ["--cache-mode"]),
        (["run", "--cache-mode", "replay", "--cache", d / "absent.sqlite", *out],
         ["absent.sqlite"]),
        (["run", "--scenarios", d / "absent", *out], ["absent"]),
        (["run", "--max-consecutive-errors", "0", *out], ["--max-consecutive-errors"]),
        (["plan", "--scenario", "exp1:A:G1-01"], ["exp1:A:G1-01"]),
        (["plan", "--scenario", "exp1:A:G1-01:C9"], ["exp1:A:G1-01:C9"]),
        (["plan", "--scenario", "exp1:Z:G1-01:C1"], ["exp1:Z:G1-01:C1"]),
        (["plan", "--scenario", "::::"], ["::::"]),
        (["plan", "--scenario", TRIAL, "--planner", "nobody"], ["nobody"]),
        (["plan", "--scenario", TRIAL, "--planner-param", "alpha"], ["--planner-param"]),
        (["plan", "--scenario", TRIAL, "--planner-param", "alpha=x"], ["alpha"]),
        (["serve", "--port", "70000"], ["--port"]),
        (["sweep", "--channel", "edge_dorp", "--values", "0:0.5:0.1", *out], ["edge_dorp"]),
        (["sweep", "--channel", "edge_drop", "--values", "0.5:0.1:0.1", *out], ["--values"]),
        (["reproduce", "--repeats", "0", *out], ["--repeats"]),
        (["reproduce", "--ablation", "half", *out], ["--ablation"]),
    ]
    for arguments, names in cases:
        r.check(area, arguments, names=names)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--lipbench", default=ROOT / "build/release/app/lipbench", type=pathlib.Path)
    parser.add_argument("--plugins", type=pathlib.Path)
    parser.add_argument("--verbose", action="store_true")
    args = parser.parse_args()
    lipbench = args.lipbench.resolve()
    plugin_dir = args.plugins or lipbench.parent.parent / "tests/harness"
    tally = Tally(args.verbose)
    with tempfile.TemporaryDirectory(prefix="lipbench-bad-") as scratch:
        scratch = pathlib.Path(scratch)
        runner = Runner(lipbench, tally, scratch)
        for name, area in [("execute", execute_plans), ("scenarios", scenario_files),
                           ("assign", assign), ("runs", runs), ("cache", cache),
                           ("plugins", lambda r, d: plugins(r, d, plugin_dir)), ("cli", cli)]:
            directory = scratch / name
            directory.mkdir()
            start = time.monotonic()
            area(runner, directory)
            print(f"{name}: {time.monotonic() - start:.0f} s", file=sys.stderr)
    print("| area | tried | crashes | unclear errors | lost or wrong results |")
    print("|---|---:|---:|---:|---:|")
    for area, row in tally.rows.items():
        print(f"| {area} | {row['tried']} | {row['crashes']} | {row['unclear']} | {row['wrong']} |")
    for finding in tally.findings:
        print(f"- {finding}")
    return 1 if tally.findings else 0


if __name__ == "__main__":
    sys.exit(main())
