#!/usr/bin/env bash
# Builds grainlab and runs its tests.
#   tools/test.sh            Release, -march=native, warnings as errors, every test (build/)
#   tools/test.sh sanitize   ASan+UBSan on the native code (the AVX-512 path where the CPU has it),
#                            every test (build-sanitize/)
#   tools/test.sh portable   Release for baseline x86-64 (no -march=native), every test (build-portable/):
#                            what another CPU runs, with its own reference hash class
#   tools/test.sh tsan       ThreadSanitizer, the tests that run several threads (the tsan preset, build-tsan/)
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-release}
jobs=$(nproc)
developer=(-DGRAINLAB_DEVELOPER=ON -DGRAINLAB_WERROR=ON)
case "$mode" in
  release)  dir=build;          flags=(-DCMAKE_BUILD_TYPE=Release -DGRAINLAB_NATIVE=ON) ;;
  sanitize) dir=build-sanitize; flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DGRAINLAB_NATIVE=ON -DGRAINLAB_SANITIZE=ON -DGRAINLAB_BENCH=OFF) ;;
  portable) dir=build-portable; flags=(-DCMAKE_BUILD_TYPE=Release -DGRAINLAB_NATIVE=OFF -DGRAINLAB_BENCH=OFF) ;;
  tsan)
    # CMakePresets.json's tsan preset holds the targets (grainlab, test_core,
    # test_io, test_runner), the tests (those of the two threading components: the step's
    # thread team and the VTK writer thread) and TSAN_OPTIONS.
    mkdir -p build-tsan
    cmake --preset tsan "${developer[@]}" > build-tsan/configure.log 2>&1 || { cat build-tsan/configure.log; exit 1; }
    cmake --build --preset tsan -j "$jobs"
    exec ctest --preset tsan -j "$jobs" --timeout 900
    ;;
  *) echo "usage: tools/test.sh [release|sanitize|portable|tsan]" >&2; exit 2 ;;
esac
mkdir -p "$dir"
cmake -S . -B "$dir" "${developer[@]}" "${flags[@]}" > "$dir/configure.log" 2>&1 || { cat "$dir/configure.log"; exit 1; }
cmake --build "$dir" -j "$jobs"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir "$dir" --output-on-failure -j "$jobs" --timeout 900
