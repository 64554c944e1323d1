#!/usr/bin/env bash
# Installs the build tree to a temporary prefix, builds tests/install/ against it with
# find_package(lyapkit), runs it, and checks its CCT against the paper's 0.2235 s (0.5%).
# Then runs the installed lyapkit on its installed default network case.
# The outside project is compiled and linked with the build's own flags (e.g. the
# sanitizers of scripts/sanitize.sh), so an instrumented library links and runs.
set -euo pipefail
build=$1
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cache_value() { sed -n "s/^$1:[A-Z]*=//p" "$build/CMakeCache.txt"; }
cxx_flags=$(cache_value CMAKE_CXX_FLAGS)
link_flags=$(cache_value CMAKE_EXE_LINKER_FLAGS)
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
cmake -S "$here" -B "$tmp/outside" -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS="$cxx_flags" -DCMAKE_EXE_LINKER_FLAGS="$link_flags" >/dev/null
cmake --build "$tmp/outside" >/dev/null
cct=$("$tmp/outside/outside")
echo "outside project: CCT = $cct s (CXXFLAGS: ${cxx_flags:-none})"
awk -v c="$cct" 'BEGIN { exit !(c > 0.2235 * 0.995 && c < 0.2235 * 1.005) }'
# The installed lyapkit finds its default network case in PREFIX/share/lyapkit, from anywhere.
json=$(cd "$tmp" && "$tmp/prefix/bin/lyapkit" network --reset none --json)
echo "installed lyapkit network: ${json:0:60}..."
grep -q "\"case\": *\"$tmp/prefix/share/lyapkit/networks/wscc9.m\"" <<<"$json"
grep -q '"synchronized": *false' <<<"$json"
