#!/usr/bin/env bash
# Issue 27's six aims, each measured by its own benchmark, in one run of this script, one after
# the other (so that they do not compete for the 2 cores). Each prints its own table with its
# medians and ratios; this script only runs them in turn with the load average between them.
#   aim 1  quasi-static Monte Carlo and DOE cases/s, base build against new  bench_quasi_static_study.sh
#   aim 2  peak memory of a quasi-static Monte Carlo (SAMPLES cases)           bench_peak_memory.sh
#   aim 3  whole doe_sizing at --jobs 2 against --jobs 1                       bench_study_jobs.sh
#   aim 4  a closed-loop case against the simulation it runs                   bench_closed_loop_case
#   aim 5  the engine's ceiling: empty cases into cases.sqlite, 1 and 2 ranks  bench_engine_ceiling_mpi.sh
#   aim 6  exp-tanh fresh and warm against scipy, poly 5 against numpy        bench_fit_ratios.sh
# Usage: bench/bench_issue27.sh BASE_BUILD NEW_BUILD [SAMPLES]
#   BASE_BUILD: a Release build folder of the base (392512a), for aim 1 only;
#   NEW_BUILD: a Release build folder of this tree with the targets clutchopt,
#     clutchopt_with_test_kind, bench_closed_loop_case and bench_fit;
#   SAMPLES: aim 2's Monte Carlo size (default 200000; 1000000 is the issue's, ~2-3 min).
# The figures and what they mean: docs/benchmarks.md.
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: $0 BASE_BUILD NEW_BUILD [SAMPLES]" >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
base=$1
new=$2
samples=${3:-200000}
for target in studies/clutchopt tests/clutchopt_with_test_kind bench/bench_closed_loop_case bench/bench_fit; do
  [ -x "$new/$target" ] || { echo "$0: $new/$target is missing (cmake --build $new --target $(basename $target))" >&2; exit 2; }
done
[ -x "$base/studies/clutchopt" ] || { echo "$0: $base/studies/clutchopt is missing" >&2; exit 2; }

section() { echo; echo "## $1 ($(date -u +%T) UTC, $(uptime | sed 's/.*load average/load average/'))"; }

section "aim 1: quasi-static studies, base against new"
"$here/bench_quasi_static_study.sh" -r 3 "$base" "$new"
section "aim 2: peak memory of a $samples-case quasi-static Monte Carlo"
"$here/bench_peak_memory.sh" "$new" 2 "$samples"
section "aim 3: doe_sizing, --jobs 2 against --jobs 1"
"$here/bench_study_jobs.sh" -r 3 "$new/studies/clutchopt"
section "aim 4: a closed-loop case against the simulation it runs"
taskset -c 1 "$new/bench/bench_closed_loop_case" --benchmark_filter=BM_CaseOverSimulation \
  --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
section "aim 5: the engine's ceiling"
"$here/bench_engine_ceiling_mpi.sh" "$new" 100000 3
section "aim 6: fits against scipy and numpy"
"$here/bench_fit_ratios.sh" "$new"
