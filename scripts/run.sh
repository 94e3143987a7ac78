#!/usr/bin/env bash
# Quick start, command 1: install what is missing, build, and run the main job: regenerate the
# default report (the paper's study, reports/paper.toml) as LaTeX, CSV and PDF in out/paper/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
# Only what the main job needs: the program and the Python module (not the tests and benchmarks).
WIP_TARGETS="wip_cli _wip wip_python_files" bash scripts/build.sh
# The Python module into the interpreter's site-packages (import wip).
# (Debian's python3, its dist-packages: as root, or with sudo, like setup.sh; the module must have
# been built, the set-up installs pybind11 and NumPy.)
if ! compgen -G "build/python/wip/_wip*.so" >/dev/null; then
  echo "the Python module was not built (pybind11 or NumPy missing?)" >&2
  exit 1
fi
if [[ $(id -u) -ne 0 ]]; then SUDO=sudo; else SUDO=; fi
$SUDO cmake --install build --component python >/dev/null
mkdir -p out  # the report's parent directory must exist
./build/analysis/wip report --study reports/paper.toml --out out/paper --pdf
