#!/usr/bin/env bash
# Installs every Debian package lipbench needs to build, test, benchmark and report.
# Idempotent: packages already present are skipped, and nothing is done when all are there.
# Usage: scripts/install-deps.sh [--check]   (--check: exit 1 listing what is missing, install nothing)
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev coinor-libipopt-dev libsundials-dev libglpk-dev libnlopt-cxx-dev
  libfmt-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libsqlite3-dev libssl-dev libcpp-httplib-dev
  wordnet-dev wordnet-base  # the reference model's lexicon (llm_backends/reference/lexicon.h)
  liblink-grammar-dev link-grammar-dictionaries-en  # the clause-split measurement (bench/reading_check.cpp)
  python3 python3-scipy
  chromium  # headless browser of the report test (tests/report/browser_test.cpp)
  slurm-wlm munge  # a one-node Slurm cluster in tests/slurm/slurm_cluster_test.sh
  clang-14 libclang-rt-14-dev  # libFuzzer and the sanitizer runtimes of the `fuzz` preset (fuzz/)
  valgrind strace  # profiles and run phases (bench/callgrind_breakdown.py, bench/run_phases.sh)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ "${#missing[@]}" -eq 0 ]; then
  exit 0
fi
if [ "${1:-}" = "--check" ]; then
  echo "missing packages: ${missing[*]}" >&2
  exit 1
fi

echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
