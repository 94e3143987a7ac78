#!/usr/bin/env bash
# Installs the built tree into a temporary prefix, builds a consumer with find_package(wip
# COMPONENTS core), and checks its output: k1* = 1.1450381679 (golden_smooth.json
# horizontal_PD.P.k1_threshold). It checks too that the consumer linked the core alone: no other
# layer's archive and none of the upper layers' libraries (Ceres, NLopt, GiNaC, ...) on its link line.
set -euo pipefail
build_dir=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" >/dev/null
cmake -S "$source_dir" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
log=$(cmake --build "$work/build" --verbose 2>&1) || { echo "$log"; exit 1; }
out=$("$work/build/consumer")
[[ "$out" == "1.1450381679" ]] || { echo "consumer printed '$out'"; exit 1; }
[[ "$log" == *libwip_core.a* ]] || { echo "consumer's build has no libwip_core.a: $log"; exit 1; }
if grep -oE 'libwip_[a-z]+\.a' <<<"$log" | grep -v '^libwip_core\.a$'; then
  echo "consumer linked a layer above the core: $log"
  exit 1
fi
# By path (libceres.so) or by name (-lceres): GiNaC's CLN too.
if grep -oE '(lib|-l)(ceres|glog|nlopt|ginac|cln|hwy|tomlplusplus)[^ ]*' <<<"$log"; then
  echo "consumer linked a library that only the layers above the core link: $log"
  exit 1
fi
echo "consumer of the installed package, linked to wip::core alone: k1* = $out"
