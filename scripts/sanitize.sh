#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer build of the project in its own folder (default
# build-sanitize/), then its ctest suite there: the tests that feed the program untrusted input —
# the lib units, the CLI's argument and bad-input tests, the hardening suites (every command on
# hostile and on good input), the certificate files, the case files and the sweep's resume files —
# and the install test, whose outside project is linked with the same flags. The numeric suites
# (symbolic, solvers, the per-command CLI tests, Slurm) run in the normal build only, to keep CI's
# time: they drive the same library code through the same entry points.
# Usage: scripts/sanitize.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-sanitize}
flags="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
# The sanitizer runtimes read these at every program start: test discovery at build time,
# the generated-header steps, ctest. CLN's one known leak is suppressed (scripts/lsan.supp).
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}"  # paths relative to the tree: reused across clones
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
# Not the explorer server's tests: it forks each computation from its thread pool, and GCC 12's
# ASan allocator takes no lock around fork(), so a child can inherit its mutex held by another
# thread and hang; glibc's malloc, in the normal build, is fork-safe, and they run there. Nor
# CliModelFuzz: it starts the program 476 times, 0.8 s each instrumented; the loading paths it
# drives run here in the model-file hardening tests.
units='^(lib_.*|apps_cli_test|apps_cli_hardening_.*|apps_cli_certificate_test|apps_cli_network_test|apps_cli_sweep_test)$'
start=$SECONDS
# -O1 without -g keeps the instrumented build and suite fast enough for CI (reports still name
# functions); benchmarks are not tests.
cmake -S . -B "$build" "${generator[@]}" "${launcher[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1" \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags" \
  -DCMAKE_SHARED_LINKER_FLAGS="$flags" -DLYAPKIT_BUILD_BENCHMARKS=OFF \
  -DLYAPKIT_TEST_LAYERS="lib;apps" -DLYAPKIT_TEST_UNITS="$units" \
  -DLYAPKIT_BUILD_PYTHON=OFF >/dev/null  # an instrumented module cannot load into python3
cmake --build "$build" -j2
built=$SECONDS
echo "sanitize.sh: build $((built - start)) s"
status=0
ctest --test-dir "$build" --output-on-failure -j2 || status=$?
echo "sanitize.sh: suite $((SECONDS - built)) s"
exit $status
