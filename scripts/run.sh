#!/usr/bin/env bash
# Quick start, command 1: install what is missing, build, and run the main job: regenerate the
# default report (the paper's study, reports/paper.toml) as LaTeX, CSV and PDF in out/paper/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
# Only what the main job needs: the program and the Python module (not the tests and benchmarks).
WIP_TARGETS="wip_cli _wip wip_python_files" bash scripts/build.sh
# The Python module into $WIP_PYTHON (default: the python3 on the PATH) with pip, reusing build/;
# Debian's python3 (or a python3 without NumPy) gets `cmake --install` instead (install_python.sh).
bash scripts/install_python.sh
mkdir -p out  # the report's parent directory must exist
./build/analysis/wip report --study reports/paper.toml --out out/paper --pdf
