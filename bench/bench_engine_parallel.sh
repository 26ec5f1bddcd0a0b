#!/usr/bin/env bash
# Throughput of the study engine at --jobs 1, --jobs 2 and mpirun -np 2, side by side in one
# run, on the tests' [[engine_test]] kind (built with the tests as clutchopt_with_test_kind):
#   cheap: 20000 cases of microseconds (engine and database overhead dominate)
#   costly: 1000 cases of 5 ms each (sleep_s; stands in for closed-loop cases)
# Each configuration runs REPEAT times (default 3); the median wall time is reported.
# Usage: bench/bench_engine_parallel.sh BUILD_DIR [REPEAT]
set -euo pipefail
build=${1:?usage: $0 BUILD_DIR [REPEAT]}
repeat=${2:-3}
exe=$(realpath "$build/tests/clutchopt_with_test_kind")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat > "$work/cheap.toml" <<END
name = "bench_cheap"
[[engine_test]]
name = "cheap"
cases = 20000
END
cat > "$work/costly.toml" <<END
name = "bench_costly"
[[engine_test]]
name = "costly"
cases = 1000
sleep_s = 0.005
END
mpi=(mpirun --oversubscribe -np 2)
[ "$(id -u)" = 0 ] && mpi=(mpirun --allow-run-as-root --oversubscribe -np 2)
median() { sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
printf "%-8s %-18s %10s %12s %8s\n" study configuration median_s cases_per_s speedup
for study in cheap costly; do
  cases=$([ $study = cheap ] && echo 20000 || echo 1000)
  base=""
  for config in "jobs1" "jobs2" "mpi2"; do
    times=()
    for ((r = 0; r < repeat; r++)); do
      rm -rf "$work/out" "$work/.out.cases"
      case $config in
        jobs1) cmd=("$exe" run "$work/$study.toml" --out "$work/out" --no-progress --jobs 1) ;;
        jobs2) cmd=("$exe" run "$work/$study.toml" --out "$work/out" --no-progress --jobs 2) ;;
        mpi2) cmd=("${mpi[@]}" "$exe" run "$work/$study.toml" --out "$work/out" --no-progress --jobs 1) ;;
      esac
      start=$(date +%s.%N)
      "${cmd[@]}" > /dev/null 2>&1
      end=$(date +%s.%N)
      times+=("$(echo "$end - $start" | bc -l)")
    done
    m=$(printf "%s\n" "${times[@]}" | median)
    [ -z "$base" ] && base=$m
    printf "%-8s %-18s %10.3f %12.0f %8.2f\n" $study $config "$m" "$(echo "$cases / $m" | bc -l)" "$(echo "$base / $m" | bc -l)"
  done
done
