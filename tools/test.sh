#!/usr/bin/env bash
# Builds grainlab and runs the whole test suite.
#   tools/test.sh            Release build in build/, warnings as errors
#   tools/test.sh sanitize   ASan+UBSan build in build-sanitize/
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-release}
jobs=$(nproc)
case "$mode" in
  release)  dir=build;          flags=(-DCMAKE_BUILD_TYPE=Release -DGRAINLAB_DEVELOPER=ON -DGRAINLAB_WERROR=ON) ;;
  sanitize) dir=build-sanitize; flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DGRAINLAB_DEVELOPER=ON -DGRAINLAB_SANITIZE=ON -DGRAINLAB_BENCH=OFF -DGRAINLAB_WERROR=ON) ;;
  *) echo "usage: tools/test.sh [release|sanitize]" >&2; exit 2 ;;
esac
mkdir -p "$dir"
cmake -S . -B "$dir" "${flags[@]}" > "$dir/configure.log" 2>&1 || { cat "$dir/configure.log"; exit 1; }
cmake --build "$dir" -j "$jobs"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir "$dir" --output-on-failure -j "$jobs" --timeout 900
