#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer build of the project in its own folder (default
# build-sanitize/), then its ctest suite there: the lib, CLI (apps) and Slurm tests, which run
# every command and so the library code behind each one instrumented, and the install test,
# whose outside project is linked with the same flags. The symbolic and solvers unit tests (numeric pins) run
# in the normal build only, to keep CI's time. Usage: scripts/sanitize.sh [BUILD_DIR]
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
start=$SECONDS
# -O1 without -g keeps the instrumented build and suite fast enough for CI (reports still name
# functions); benchmarks are not tests.
cmake -S . -B "$build" "${generator[@]}" "${launcher[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1" \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags" \
  -DCMAKE_SHARED_LINKER_FLAGS="$flags" -DLYAPKIT_BUILD_BENCHMARKS=OFF \
  -DLYAPKIT_TEST_LAYERS="lib;apps;slurm" \
  -DLYAPKIT_BUILD_PYTHON=OFF >/dev/null  # an instrumented module cannot load into python3
cmake --build "$build" -j2
built=$SECONDS
echo "sanitize.sh: build $((built - start)) s"
status=0
# Not the explorer server's tests: it forks each computation from its thread pool, and GCC 12's
# ASan allocator takes no lock around fork(), so a child can inherit its mutex held by another
# thread and hang (seen: the child blocked in SizeClassAllocator64::GetFromAllocator); glibc's
# malloc, in the normal build, is fork-safe, and they run there. Nor ReadmeExamples: it runs the
# README's command lines, whose code paths the CLI tests already drive here, and it is the
# slowest test under the sanitizers (each line proves its region); it runs in the normal build.
# Nor CliModelFuzz: it starts the program 476 times, and an instrumented start takes 0.8 s
# (6 minutes in all; 40 ms each in the normal build, where it runs); the loading
# paths it drives run instrumented in the model-file and CLI hardening tests.
ctest --test-dir "$build" --output-on-failure -j2 \
  -E '^(Serve(\.|Budget\.|Load\.|Security[A-Za-z]*\.)|ReadmeExamples\.|CliModelFuzz\.)' ||
  status=$?
echo "sanitize.sh: suite $((SECONDS - built)) s"
exit $status
