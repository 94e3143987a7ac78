#!/usr/bin/env bash
# Quick start, command 1: install what is missing, build, and run the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
# The main job: the paper's default case, PD pendulum on flat ground from alpha = 0.5.
./build/analysis/wip simulate --k1 1.5 --k2 0.05 --alpha0 0.5 --tau 20
