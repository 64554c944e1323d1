#!/usr/bin/env bash
# The README's main job: set up, build, and run the paper's case study (Table VI system):
# model summary, exact stability domain for the three grid strengths, real CCTs of Table II.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j2 >/dev/null
build/bin/lyapkit model
for xc in 0.24 0.36 0.6; do
  echo
  build/bin/lyapkit sd --set Xc=$xc
done
echo
build/bin/lyapkit cct --rf 3,1,0.5,0.1
