#!/usr/bin/env bash
# Configures and builds wip into build/ (or $WIP_BUILD_DIR) with the given extra CMake arguments;
# $WIP_TARGETS (space-separated) builds only those targets, else everything configured.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${WIP_BUILD_DIR:-build}
cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
targets=()
for t in ${WIP_TARGETS:-}; do targets+=(--target "$t"); done
cmake --build "$dir" -j "$(nproc)" "${targets[@]}"
