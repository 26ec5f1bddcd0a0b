#!/usr/bin/env bash
# Quick start, step 1: install what is missing, build in Release, run the flagship study.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-dependencies.sh
cmake --preset release
cmake --build --preset release
./build/studies/clutchopt run studies/flagship.toml --out results/flagship
echo "quickstart: results in results/flagship (summary.json, one folder per section)"
