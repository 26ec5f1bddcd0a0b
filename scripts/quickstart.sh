#!/usr/bin/env bash
# Quick start, step 1: install what is missing, build in Release (and install the Python
# package), run the flagship study:
# the reproduction of the paper's figures and claims, one shipped study file per part,
# each into results/<study name>/ (summary.json, CSV tables, PNG + SVG plots).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-dependencies.sh
cmake --preset release
cmake --build --preset release
# The Python package (docs/python.md): copied into /usr/bin/python3's site directory
# (/usr/local/lib/python3.X/dist-packages/clutchopt), so `python3 -c "import clutchopt"` works.
if [ -f build/python/clutchopt/__init__.py ]; then
  cmake --install build --component python
fi
# The flagship: the paper reproduced claim by claim, then one run of each kind of study the
# toolkit does on top of the model. Every part writes results/<study name>/ (its outputs are
# committed, so a reader sees them without building). About a minute after the build.
# optimize_calibration comes first: paper.toml's report reads its calibrated Kb and Km
# (results/optimize_calibration/summary.json) for its second model column.
parts=(
  "studies/optimize_calibration.toml|the motor's Kb and Km fitted to the paper's response times (an input of the report)"
  "studies/paper.toml|the paper reproduced: Table 1, Figs. 13-22, REPORT.md with the calibrated motor's column"
  "studies/fit_diaphragms.toml|the sample diaphragm curves fitted by least squares and Huber loss, with 95 % intervals"
  "studies/optimize_sizing.toml|spring and lever sizing (Problem 1), Ipopt and SLSQP"
  "studies/pareto_torque_margin.toml|Pareto fronts: peak torque vs fail-safe margin"
  "studies/montecarlo_fail_safe.toml|Monte Carlo of the optimum from the fit's covariance and tolerances"
  "studies/surface_of_optima.toml|a surface of optima over two packaging limits"
)
start=$SECONDS
for k in "${!parts[@]}"; do
  study=${parts[$k]%%|*}
  echo "== [$((k + 1))/${#parts[@]}] ${parts[$k]#*|}: clutchopt run $study"
  part_start=$SECONDS
  ./build/studies/clutchopt run --no-progress "$study"
  echo "   done in $((SECONDS - part_start)) s"
done
./build/studies/clutchopt page --index results  # results/index.html: every study folder there, with its page
echo "quickstart: ${#parts[@]} studies in $((SECONDS - start)) s; open in a browser (no server needed):"
echo "  results/paper/index.html  the paper, claim by claim, each claim beside its plot"
echo "  results/index.html        every study with its one-line answer, linking its interactive page"
echo "  then results/paper/REPORT.md and results/README.md"
