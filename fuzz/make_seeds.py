#!/usr/bin/env python3
"""Writes the seed corpus of every fuzz target from the shipped files.

Usage: fuzz/make_seeds.py OUT_DIR
OUT_DIR/<target>/ receives one file per seed: the scenario documents (scenarios/); records,
skills and plans from the reference run (results/reference/trials.jsonl.gz); the model answers
its traces hold (LiP-LLM dependency answers, RoCo replies with EXECUTE blocks, SMART-LLM plans in
the plan language, LiP-LLM allocation weights as `assign` input, answers wrapped in OpenAI
bodies and cache rows); and the example texts of the docs for the forms no shipped file holds.
"""
import collections
import gzip
import hashlib
import json
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
ROBOTS = ["robot1", "robot2", "robot3", "mobile1", "mobile2"]


def write(out, target, name, text):
    directory = out / target
    directory.mkdir(parents=True, exist_ok=True)
    (directory / name).write_bytes(text.encode() if isinstance(text, str) else text)


def reference_records(limit):
    with gzip.open(ROOT / "results/reference/trials.jsonl.gz", "rt") as lines:
        for number, line in enumerate(lines):
            if number >= limit:
                return
            yield line


def trace_answers(limit_per_kind):
    """Distinct model answers from the traces of the reference run, by kind, at most
    `limit_per_kind` of each spread evenly over the run: (node count, text) for dependency
    answers, text for the others, weight matrices for allocations."""
    answers = collections.defaultdict(dict)

    def keep(kind, key, value):
        answers[kind].setdefault(key, value)

    with gzip.open(ROOT / "results/reference/trials.jsonl.gz", "rt") as lines:
        for line in lines:
            record = json.loads(line)
            skills = 0
            for event in record.get("trace") or []:
                kind = event.get("event")
                if kind == "skill_list":
                    skills = len(event.get("skills") or [])
                elif kind in ("dependencies", "dependencies_truncated"):
                    keep("dependency", event["answer"], (skills, event["answer"]))
                elif kind == "dialogue":
                    for call in event.get("calls") or []:
                        if "EXECUTE" in call.get("reply", ""):
                            keep("execute", call["reply"], call["reply"])
                elif record["planner"] == "smart-llm" and kind == "allocation":
                    keep("plan_language", event["answer"], event["answer"])
                elif kind == "allocation" and "weights" in event:
                    keep("weights", json.dumps(event["weights"]), event["weights"])
    spread = {}
    for kind, values in answers.items():
        values = list(values.values())
        stride = max(1, len(values) // limit_per_kind)
        spread[kind] = values[::stride][:limit_per_kind]
    return spread


def main():
    out = pathlib.Path(sys.argv[1])
    for path in sorted((ROOT / "scenarios").rglob("*.json")):
        write(out, "scenario_document", path.relative_to(ROOT).as_posix().replace("/", "_"),
              path.read_bytes())

    records = list(reference_records(40))
    write(out, "trials_record", "trials.jsonl", "".join(records))
    skills, plans = set(), []
    for number, line in enumerate(records):
        write(out, "trials_record", f"record{number}.json", line)
        record = json.loads(line)
        steps = collections.defaultdict(dict)
        for entry in record.get("timeline") or []:
            skills.add(entry["skill"])
            steps[entry["step"]][entry["robot"]] = entry["skill"]
        if steps:
            plans.append([steps[step] for step in sorted(steps)])
    skills |= {"stay()", "done()", "transport(blue block, kitchen counter)"}
    for number, skill in enumerate(sorted(skills)):
        write(out, "skill_string", f"skill{number}", skill)
    for number, steps in enumerate(plans[:20]):
        write(out, "plan_file", f"plan{number}.json", json.dumps({"steps": steps}))
        language = "plan:\n" + "".join(
            "  parallel:\n" + "".join(f"    {robot}: {skill}\n" for robot, skill in step.items())
            for step in steps) + "end\n"
        write(out, "smart_llm_plan", f"plan{number}.txt", language)
        first = steps[0]
        block = "We agree.\nEXECUTE\n" + "".join(
            f"NAME {robot} ACTION {first.get(robot, 'stay()')}\n" for robot in ROBOTS)
        write(out, "roco_execute", f"reply{number}.txt", block)
    write(out, "roco_execute", "done.txt", "All blocks are stacked.\nDONE\n")
    write(out, "smart_llm_plan", "docs.txt", """```
plan:
  parallel:
    robot1: pick_and_place(red block, middle)
    robot2: pick_and_place(green block, top right corner)
  sequence:
    robot1: pick_and_place(blue block, top left corner)
end
```
""")

    answers = trace_answers(30)
    for number, reply in enumerate(answers.get("execute", [])):
        write(out, "roco_execute", f"trace-reply{number}.txt", reply)
    for number, plan in enumerate(answers.get("plan_language", [])):
        write(out, "smart_llm_plan", f"trace-plan{number}.txt", plan)
    for number, weights in enumerate(answers.get("weights", [])):
        write(out, "assignment_problem", f"trace-weights{number}.json",
              json.dumps({"weights": weights}))

    # The first byte is the node count (modulo 24), as the target reads it.
    dependency_answers = [(6, text) for text in [
        "0 -> 1\n1 -> 2\n", "- skill 0 → skill 3.\n- step 2->3\n", "none", "3 -> 0\n0 -> 3\n"]]
    dependency_answers += answers.get("dependency", [])
    for number, (nodes, answer) in enumerate(dependency_answers):
        write(out, "dependency_answer", f"answer{number}", bytes([nodes % 24]) + answer.encode())

    chat = {"id": "c", "object": "chat.completion", "choices": [
        {"index": i, "message": {"role": "assistant", "content": "robot1: stay()"},
         "finish_reason": "stop"} for i in range(2)],
        "usage": {"prompt_tokens": 12, "completion_tokens": 4}}
    completion = {"choices": [{"index": 0, "text": "red block, middle)", "finish_reason": "stop",
                               "logprobs": {"tokens": ["The", " next"],
                                            "token_logprobs": [None, -0.5],
                                            "text_offset": [0, 3]}}],
                  "usage": {"prompt_tokens": 5, "completion_tokens": 0}}
    write(out, "openai_response", "chat.json", json.dumps(chat))
    write(out, "openai_response", "completion.json", json.dumps(completion))
    write(out, "openai_response", "error.json", json.dumps({"error": {"message": "overloaded"}}))
    for number, answer in enumerate(answers.get("plan_language", [])[:5] +
                                    answers.get("execute", [])[:5]):
        body = dict(chat, choices=[{"index": 0, "finish_reason": "stop",
                                    "message": {"role": "assistant", "content": answer}}])
        write(out, "openai_response", f"trace-chat{number}.json", json.dumps(body))

    request = {"backend": {"kind": "reference", "model": "lipbench-reference"},
               "operation": "generate", "prompt": "robot1:", "max_tokens": 16}
    canonical = json.dumps(request, sort_keys=True, separators=(",", ":"))
    row = {"key": hashlib.sha256(canonical.encode()).hexdigest(), "operation": "generate",
           "request": request, "response": {"texts": ["stay()"], "finish_reasons": ["stop"]},
           "tokens_in": 3, "tokens_out": 2, "latency_s": 0.25, "latency_source": "modelled",
           "recorded_at": "2024-05-01T12:00:00Z", "backend_version": "reference/1"}
    # The first byte chooses the target's form: 0 import as is, 1 import with keys recomputed,
    # 2 one row of column values written unchecked.
    write(out, "cache_rows", "row.jsonl", "\x00" + json.dumps(row) + "\n")
    write(out, "cache_rows", "row-rekeyed.jsonl", "\x01" + json.dumps(row) + "\n")
    score = dict(row, operation="score", request=dict(request, operation="score",
                                                      candidates=[" stay()", " done()"]),
                 response={"candidate_tokens": [2, 2], "logprobs": [-0.5, None]})
    write(out, "cache_rows", "score-rekeyed.jsonl", "\x01" + json.dumps(score) + "\n")
    rows = [dict(row, request=dict(request, prompt=f"answer {number}"),
                 response={"texts": [answer], "finish_reasons": ["stop"]})
            for number, answer in enumerate(answers.get("plan_language", [])[:5])]
    write(out, "cache_rows", "trace-rekeyed.jsonl",
          "\x01" + "".join(json.dumps(r) + "\n" for r in rows))
    for name, entry in [("generate", row), ("score", score)]:
        columns = dict(entry, backend_kind="reference", model="lipbench-reference",
                       request=json.dumps(entry["request"]),
                       response=json.dumps(entry["response"], separators=(",", ":")))
        write(out, "cache_rows", f"raw-{name}.json", "\x02" + json.dumps(columns))
        for change in [{"latency_s": -560.0}, {"tokens_in": -1}, {"operation": "guess"},
                       {"latency_source": "dreamt"}, {"response": "{\"texts\": 3}"}]:
            tampered = dict(columns, **change)
            label = "-".join(f"{k}" for k in change)
            write(out, "cache_rows", f"raw-{name}-{label}.json", "\x02" + json.dumps(tampered))

    write(out, "assignment_problem", "small.json",
          json.dumps({"weights": [[0.9, 0.8, 0.0], [0.85, 0.0, 0.95]]}))
    write(out, "assignment_problem", "forbidden.json", json.dumps(
        {"weights": [[5, 1], [0, 0], [1, 4]], "forbidden": [[True, False], [False, False],
                                                            [False, False]]}))

    # `lipbench run` command lines, one argument a line: the documented forms of every option.
    command_lines = [
        ["--experiment", "exp1,exp2", "--jobs", "1", "--out", "runs/x"],
        ["--experiment", "exp1", "--env", "A,B", "--groups", "G1,G3", "--constraints", "C1"],
        ["--experiment", "exp2", "--levels", "L1,L3", "--repeats", "3", "--shard", "2/4"],
        ["--planners", "lip-llm,lip-llm@greedy,roco,smart-llm,sequential,oracle",
         "--planner-param", "lip-llm@greedy:solver=greedy",
         "--planner-param", "lip-llm:alpha=0.5", "--planner-param", "roco:max_calls=4",
         "--planner-param", "smart-llm:temperature=0.7"],
        ["--llm", "openai:model=gpt-4-0613", "--base-url", "http://127.0.0.1:8000/v1",
         "--cache", "cache.sqlite", "--cache-mode", "replay"],
        ["--llm", "reference:profile=gpt-4-0613", "--llm-for",
         "lip-llm=reference:profile=text-davinci-003", "--mode", "async", "--step-limit", "30"],
        ["--llm", "reference:name_noise=0.2,edge_drop=0.1,seed=7", "--max-consecutive-errors", "3",
         "--resume", "--out", "runs/y", "--no-trace", "--list"],
    ]
    for number, arguments in enumerate(command_lines):
        write(out, "command_line", f"run{number}.txt", "\n".join(arguments))


if __name__ == "__main__":
    main()
