#!/usr/bin/env bash
# Quick start, step 2 (and CI): build with warnings as errors and ASan + UBSan, then run
# every test through ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-dependencies.sh
cmake --workflow --preset test
