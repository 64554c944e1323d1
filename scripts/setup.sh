#!/usr/bin/env bash
# Installs every Debian package that lyapkit's build, tests and apps need.
# Run as root on Debian 12; idempotent; prints nothing unless something fails.
set -euo pipefail

packages=(
  build-essential cmake ccache      # ccache: .ci/run and scripts/sanitize.sh rebuild through it
  libginac-dev libcln-dev          # symbolic layer, exact rationals
  libeigen3-dev                    # linear algebra, MatrixFunctions
  libnlopt-dev libnlopt-cxx-dev    # critical levels, phi tuning
  libboost-dev                     # Boost.Odeint (header-only)
  libflint-arb-dev libmpfi-dev     # certify: ball arithmetic; its test's independent replay
  libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libfmt-dev
  libcpp-httplib-dev               # lyapkit serve (apps/explorer), its tests and benchmark
  libgtest-dev libgmock-dev libbenchmark-dev
  gnuplot-nox                      # SVG figures (--svg), via its svg terminal
  parallel slurm-wlm munge         # sweeps on GNU parallel and Slurm (scripts/sweep_*.sh, tests)
  pybind11-dev python3-pybind11 python3-numpy python3-pytest   # the Python module and its tests
  jupyter-nbconvert python3-nbclient python3-ipykernel python3-matplotlib  # notebooks
  chromium                         # the explorer's browser test (tests/browser)
)
# Node.js and npm for that test's playwright-core, unless a Node.js is already installed (e.g.
# NodeSource's nodejs, which holds npm and conflicts with Debian's npm package).
command -v npm >/dev/null || packages+=(nodejs npm)

# The browser test's npm packages (tests/browser/package-lock.json): `npm ci` when missing.
browser_packages() {
  local dir
  dir="$(dirname "$0")/../tests/browser"
  [ -d "$dir/node_modules/playwright-core" ] && return 0
  local log
  log=$(mktemp)
  if ! (cd "$dir" && npm ci --no-audit --no-fund) >"$log" 2>&1; then
    cat "$log" >&2
    echo "setup.sh: npm ci failed in tests/browser" >&2
    exit 1
  fi
  rm -f "$log"
}

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  browser_packages
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "setup.sh: missing packages (${missing[*]}); run as root to install them" >&2
  exit 1
fi
log=$(mktemp)
if ! { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"; } >"$log" 2>&1; then
  cat "$log" >&2
  echo "setup.sh: apt-get failed installing: ${missing[*]}" >&2
  exit 1
fi
rm -f "$log"
browser_packages
