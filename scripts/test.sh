#!/usr/bin/env bash
# Quick start, command 2: check the size rule, install what is missing, build with -Werror, run the
# whole test suite; then build and run it once more under AddressSanitizer and UBSan.
set -euo pipefail
cd "$(dirname "$0")/.."
# The time of each phase, printed at the end (and on failure, up to the phase that failed).
phases=()
phase_start=$SECONDS
phase() { phases+=("$(printf '%-22s %5d s' "$1" $((SECONDS - phase_start)))"); phase_start=$SECONDS; }
report() {
  printf 'test.sh phases:\n'
  if ((${#phases[@]})); then printf '  %s\n' "${phases[@]}"; fi
  printf '  %-22s %5d s\n' total "$SECONDS"
}
trap report EXIT
# The size rule first (scripts/check_sizes.py: 600 lines a file, 120 a function): it needs nothing
# built and fails in a second, before the set-up and the build.
python3 scripts/check_sizes.py
phase "size check"
# The test command's set-up adds the documentation and Jupyter tools (the docs, notebook and
# package tests); the run command's does not.
WIP_SETUP_DOCS=1 bash scripts/setup.sh
phase set-up
bash scripts/build.sh -DWIP_WERROR=ON -DWIP_BUILD_TESTS=ON -DWIP_BUILD_BENCH=ON
phase "Release build"
# The Python module into $WIP_PYTHON (default: the python3 on the PATH) with pip, as run.sh does;
# its tests (label python; package, notebook and docs beside it) run from the build tree in this
# Release pass only: the sanitizer build has no module.
if ! compgen -G "build/python/wip/_wip*.so" >/dev/null; then
  echo "the Python module was not built (pybind11 or NumPy missing?)" >&2
  exit 1
fi
bash scripts/install_python.sh
(cd build && ctest --output-on-failure -j "$(nproc)")
phase "Release tests"
if [[ "${WIP_SKIP_SANITIZERS:-0}" != 1 ]]; then
  WIP_BUILD_DIR=build-asan bash scripts/build.sh -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DWIP_SANITIZE=ON -DWIP_WERROR=ON -DWIP_BUILD_TESTS=ON -DWIP_BUILD_BENCH=OFF
  phase "sanitizer build"
  (cd build-asan && ASAN_OPTIONS=detect_leaks=1 ctest --output-on-failure -j "$(nproc)" -LE "slow|mpi|rerun|package|notebook|docs")
  phase "sanitizer tests"
fi
