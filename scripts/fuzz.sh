#!/usr/bin/env bash
# Runs the libFuzzer target of the study and robot parsers for longer than the test suite's
# seeded fuzz cases (tests/fuzz_test.cc): builds wip with clang, AddressSanitizer, UBSan and
# libFuzzer's coverage into build-fuzz/, then fuzzes for $1 seconds (default 300) from fuzz/corpus.
# Findings (crash-*, timeout-*) are written to build-fuzz/findings/.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-300}
if ! command -v clang++ >/dev/null || [[ ! -e /usr/lib/llvm-14/lib/clang/14.0.6/lib/linux/libclang_rt.fuzzer-x86_64.a ]]; then
  apt-get install -y --no-install-recommends clang libclang-rt-14-dev >/dev/null
fi
# UBSan findings stop the run (-fno-sanitize-recover), as a crash does.
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g"
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DWIP_BUILD_TESTS=OFF -DWIP_BUILD_CLI=OFF -DWIP_WERROR=OFF -DWIP_FUZZ=ON >/dev/null
cmake --build build-fuzz -j "$(nproc)" --target study_parser_fuzzer
mkdir -p build-fuzz/findings build-fuzz/corpus
cp -n fuzz/corpus/* build-fuzz/corpus/
build-fuzz/fuzz/study_parser_fuzzer -max_total_time="$seconds" -max_len=65536 -timeout=10 \
  -artifact_prefix=build-fuzz/findings/ -dict=fuzz/toml.dict build-fuzz/corpus
