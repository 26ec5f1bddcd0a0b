#!/usr/bin/env bash
# Regenerates every shipped study into results/<name>/ with the Release CLI, in the order
# their inputs need: the fits first (fit_downward_params.toml reads their summaries), then
# the calibration (the reproduction report reads its motor), the fitted sizing
# (montecarlo_fail_safe and the sensitivity studies take their design from it), then the
# rest, the report last. Prints each study's exit code and time; exit 3 (finished with
# failed cases, e.g. doe_sizing's infeasible corners) is reported, not fatal. Any other
# non-zero exit stops the script.
# Usage: bash scripts/regenerate-results.sh [build-folder]   (default: build, the release preset)
set -uo pipefail
cd "$(dirname "$0")/.."
cli="${1:-build}/studies/clutchopt"
[ -x "$cli" ] || { echo "regenerate-results: $cli not found; build it with: cmake --preset release && cmake --build --preset release --target clutchopt" >&2; exit 2; }
first=(fit_diaphragms optimize_calibration optimize_sizing_fitted)
last=(paper)
studies=("${first[@]}")
for file in studies/*.toml; do
  name=$(basename "$file" .toml)
  case " ${first[*]} ${last[*]} fit_downward_params " in *" $name "*) continue ;; esac
  studies+=("$name")
done
studies+=("${last[@]}")
start=$SECONDS
for name in "${studies[@]}"; do
  part_start=$SECONDS
  "$cli" run --no-progress "studies/$name.toml"
  code=$?
  echo "regenerate-results: $name exit $code in $((SECONDS - part_start)) s"
  if [ "$code" -ne 0 ] && [ "$code" -ne 3 ]; then
    echo "regenerate-results: stopped at $name (exit $code)" >&2
    exit "$code"
  fi
done
echo "regenerate-results: ${#studies[@]} studies in $((SECONDS - start)) s"
