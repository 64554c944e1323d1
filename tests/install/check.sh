#!/usr/bin/env bash
# Installs the build tree to a temporary prefix, builds tests/install/ against it with
# find_package(lyapkit), runs it, and checks its CCT against the paper's 0.2235 s (0.5%).
# Then runs the installed lyapkit on its installed default network case.
set -euo pipefail
build=$1
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
cmake -S "$here" -B "$tmp/outside" -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$tmp/outside" >/dev/null
cct=$("$tmp/outside/outside")
echo "outside project: CCT = $cct s"
awk -v c="$cct" 'BEGIN { exit !(c > 0.2235 * 0.995 && c < 0.2235 * 1.005) }'
# The installed lyapkit finds its default network case in PREFIX/share/lyapkit, from anywhere.
json=$(cd "$tmp" && "$tmp/prefix/bin/lyapkit" network --reset none --json)
echo "installed lyapkit network: ${json:0:60}..."
grep -q "\"case\": *\"$tmp/prefix/share/lyapkit/networks/wscc9.m\"" <<<"$json"
grep -q '"synchronized": *false' <<<"$json"
