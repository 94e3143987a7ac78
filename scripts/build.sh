#!/usr/bin/env bash
# Configures and builds wip into build/ (or $WIP_BUILD_DIR) with the given extra CMake arguments.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${WIP_BUILD_DIR:-build}
cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$dir" -j "$(nproc)"
