#!/usr/bin/env bash
# Simulator demonstration run by `make reproduce` until the experiment runner exists: executes a
# plan in Environment A with two arms working in parallel, then building a tower
# in turn, under constraint C3 (robot1 grasps red and blue, robot2 yellow and green).
set -euo pipefail
lipbench="${1:-build/release/app/lipbench}"
plan=$(mktemp)
trap 'rm -f "$plan"' EXIT
cat >"$plan" <<'JSON'
{"steps": [
  {"robot1": "pick_and_place(blue block, middle)", "robot2": "pick_and_place(green block, yellow block)"},
  {"robot1": "pick_and_place(red block, blue block)"},
  {"robot2": "pick_and_place(green block, red block)"}
]}
JSON
"$lipbench" execute --env A --constraint C3 --plan "$plan"
