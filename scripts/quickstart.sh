#!/usr/bin/env bash
# Quick start, step 1: install what is missing, build in Release, run the flagship study:
# the reproduction of the paper's figures and claims, one shipped study file per part,
# each into results/<study name>/ (summary.json, CSV tables, PNG + SVG plots).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-dependencies.sh
cmake --preset release
cmake --build --preset release
studies=(
  studies/fig13.toml                  # Fig. 13: aiding-force trade-off surfaces
  studies/fit_diaphragms.toml         # diaphragm test curves fitted (eqs. 15-16, Almen-Laszlo)
  studies/fig14_20.toml               # Figs. 14-20: steps, spring on/off, engagement, disturbance
  studies/optimize_sizing.toml        # spring and lever sizing, Ipopt and SLSQP, both diaphragms
  studies/optimize_sizing_fitted.toml # the same on the fitted downward diaphragm
  studies/upshift.toml                # Figs. 21-22: 1st-to-2nd clutch-to-clutch upshift
)
for study in "${studies[@]}"; do
  echo "== clutchopt run $study"
  ./build/studies/clutchopt run "$study"
done
echo "quickstart: results in results/ (one folder per study; start with each summary.json)"
