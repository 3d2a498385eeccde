#!/usr/bin/env bash
# Builds the case-loader fuzz target with clang and fuzzes it for SECONDS (default 60), seeded
# with the shipped cases and the regression corpus. A crash leaves crash-* in the work folder;
# add it to tests/robustness/corpus/ once fixed. Usage: fuzz/run.sh [SECONDS] [BUILD_DIR]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seconds=${1:-60}
build=${2:-"$here/build-fuzz"}
mkdir -p "$build"
cmake -S "$here/fuzz" -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo > "$build/cmake.log" 2>&1 ||
  { cat "$build/cmake.log"; exit 1; }
cmake --build "$build" -j 2
corpus=$build/corpus
mkdir -p "$corpus"
cp "$here"/cases/*.toml "$here"/tests/robustness/corpus/* "$here"/tests/robustness/small_collapse.toml "$corpus"/
cd "$build"
# rss_limit: the loader must not need more than this for any input; -timeout: per input.
if ! "$build/fuzz_case" "$corpus" -max_total_time="$seconds" -max_len=65536 -timeout=10 -rss_limit_mb=2048 \
  -print_final_stats=1 > "$build/fuzz.log" 2>&1; then
  tail -n 40 "$build/fuzz.log"
  echo "fuzz: the case loader crashed; reproduce with $build/fuzz_case $(ls "$build"/crash-* "$build"/timeout-* "$build"/oom-* 2>/dev/null | head -1)"
  exit 1
fi
grep -E "^Done|stat::number_of_executed_units|stat::new_units_added|stat::peak_rss_mb" "$build/fuzz.log" || true
echo "fuzz: case loader fuzzed for ${seconds} s without a crash"
