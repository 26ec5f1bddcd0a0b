#!/usr/bin/env bash
# Quick start, step 1: install what is missing, build in Release, run the flagship study.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-dependencies.sh
cmake --preset release
cmake --build --preset release
./build/studies/clutchopt run studies/fig13.toml
echo "quickstart: results in results/fig13 (summary.json, one folder per section)"
