#!/usr/bin/env bash
# Quick start, step 1: install the dependencies, build, run the demo scene, plot it and analyse it.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
mkdir -p out
./build/tumble run profiles/demo.ini -o out/demo.h5 --force
/usr/bin/python3 scripts/plot_demo.py out/demo.h5
# the paper's analysis of the demo: alpha, D with its uncertainty, and the figures (paths printed)
./build/tumble analyze out/demo.h5 --plots out/analysis
