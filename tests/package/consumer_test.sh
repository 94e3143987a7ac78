#!/usr/bin/env bash
# Installs the built tree into a temporary prefix, builds a consumer with find_package(wip), and
# checks its output: k1* = 1.1450381679 (golden_smooth.json horizontal_PD.P.k1_threshold).
set -euo pipefail
build_dir=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" >/dev/null
cmake -S "$source_dir" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/build" >/dev/null
out=$("$work/build/consumer")
[[ "$out" == "1.1450381679" ]] || { echo "consumer printed '$out'"; exit 1; }
echo "consumer of the installed package: k1* = $out"
