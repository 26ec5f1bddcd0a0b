#!/usr/bin/env bash
# The study engine's ceiling through the whole CLI (issue 27, aim 5): how many cases a second
# it records into cases.sqlite when a case does (almost) nothing, on one rank at --jobs 1 and
# --jobs 2 and on 2 MPI ranks (mpirun -np 2, --jobs 1: one thread a rank), side by side in one
# run. The case is the tests' [[engine_test]] kind (tests/support/engine_test_kind.cpp: two
# inputs, two outputs, a sin and a cos), run by tests' `clutchopt_with_test_kind` (the clutchopt
# CLI plus that kind; a Release build: cmake --build build --target clutchopt_with_test_kind).
# Each configuration runs REPEAT times (default 3), in turn (jobs1, jobs2, mpi2, jobs1, ...).
# Reported, medians over the repeats:
#   cases_per_s  the engine's own rate: its last progress line (cases / seconds of the case
#                phase, from the first case to the last one committed)
#   wall_s       the whole command (start-up, the MPI launch, cases.csv, summary; --no-html)
# and the load average (uptime) before and after: on a shared machine the figures mean little
# without it. BM_EngineCeiling (bench_engine.cpp) measures the engine alone, in process.
# Usage: bench/bench_engine_ceiling_mpi.sh BUILD_DIR [CASES] [REPEAT]
set -euo pipefail
build=${1:?usage: $0 BUILD_DIR [CASES] [REPEAT]}
cases=${2:-100000}
repeat=${3:-3}
exe=$(realpath "$build/tests/clutchopt_with_test_kind")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf 'name = "ceiling"\n[[engine_test]]\nname = "nothing"\ncases = %d\n' "$cases" > "$work/study.toml"

mpi=(mpirun --oversubscribe -np 2)
[ "$(id -u)" = 0 ] && mpi=(mpirun --allow-run-as-root --oversubscribe -np 2)
median() { sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
configs=(jobs1 jobs2 mpi2)

echo "# $(date -u +%FT%TZ) $(nproc) cores; $cases cases that do nothing, $repeat repetitions"
echo "# before: $(uptime)"
declare -A rates=() walls=()
for ((r = 0; r < repeat; r++)); do
  for config in "${configs[@]}"; do
    rm -rf "$work/out" "$work/.out.cases"
    case $config in
      jobs1) cmd=("$exe" run "$work/study.toml" --out "$work/out" --no-html --jobs 1) ;;
      jobs2) cmd=("$exe" run "$work/study.toml" --out "$work/out" --no-html --jobs 2) ;;
      mpi2) cmd=("${mpi[@]}" "$exe" run "$work/study.toml" --out "$work/out" --no-html --jobs 1) ;;
    esac
    start=$(date +%s.%N)
    "${cmd[@]}" > "$work/stdout" 2> "$work/stderr" || { echo "$config: failed" >&2; cat "$work/stderr" >&2; exit 1; }
    end=$(date +%s.%N)
    # The last progress line: "  NAME: DONE/TOTAL cases, F failed, RATE cases/s, S s elapsed"
    last=$(tr '\r' '\n' < "$work/stderr" | grep 'cases/s' | tail -n 1)
    rates[$config]+="$(sed -E 's#.* ([0-9.e+]+) cases/s.*#\1#' <<< "$last") "
    walls[$config]+="$(echo "$end - $start" | bc -l) "
  done
done
echo "# after: $(uptime)"
printf "%-7s %8s %12s %9s\n" config cases cases_per_s wall_s
for config in "${configs[@]}"; do
  rate=$(tr ' ' '\n' <<< "${rates[$config]}" | grep . | median)
  wall=$(tr ' ' '\n' <<< "${walls[$config]}" | grep . | median)
  printf "%-7s %8d %12.0f %9.3f\n" $config "$cases" "$rate" "$wall"
done
