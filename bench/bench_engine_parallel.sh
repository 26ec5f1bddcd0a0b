#!/usr/bin/env bash
# Throughput of the study engine at --jobs 1, --jobs 2 and mpirun -np 2, side by side in one
# run, on each [[doe]] section of a study (default studies/doe_sizing.toml: quasi_static,
# 4096 cheap cases, and closed_loop, 256 CVODE simulations), each section run as a study
# of its own. Each configuration runs REPEAT times (default 3), in turn (jobs1, jobs2, mpi2,
# jobs1, ...), so that a change of the machine's load touches every configuration alike.
# Reported, medians over the repeats:
#   wall_s      the whole command (process start-up, the MPI launch, products, plots)
#   engine_s    the cases alone: cases / the rate of the engine's last progress line
# and the speed-ups against --jobs 1 of both. The load average (uptime) is printed before
# and after: on a shared machine the figures mean little without it.
# Usage: bench/bench_engine_parallel.sh BUILD_DIR [REPEAT] [STUDY.toml]
set -euo pipefail
build=${1:?usage: $0 BUILD_DIR [REPEAT] [STUDY.toml]}
repeat=${2:-3}
study=$(realpath "${3:-$(dirname "$0")/../studies/doe_sizing.toml}")
exe=$(realpath "$build/studies/clutchopt")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Split the study: the lines before the first [[doe]] (name, description) and one [[doe]]
# table per file.
awk -v dir="$work" '
  /^\[\[doe\]\]/ { n++; file = dir "/section" n ".toml"; printf "%s", header > file }
  n == 0 { header = header $0 "\n"; next }
  { print > file }' "$study"
sections=("$work"/section*.toml)
[ -e "${sections[0]}" ] || { echo "$study: no [[doe]] section" >&2; exit 2; }

mpi=(mpirun --oversubscribe -np 2)
[ "$(id -u)" = 0 ] && mpi=(mpirun --allow-run-as-root --oversubscribe -np 2)
median() { sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
configs=(jobs1 jobs2 mpi2)

echo "# $(date -u +%FT%TZ) $(nproc) cores; before: $(uptime)"
printf "%-14s %-7s %6s %9s %9s %11s %12s %12s\n" section config cases wall_s engine_s cases_per_s wall_speedup engine_speedup
for file in "${sections[@]}"; do
  section=$(awk -F'"' '/^name *=/ && seen {print $2; exit} /^\[\[doe\]\]/ {seen=1}' "$file")
  declare -A walls=() engines=()
  cases=0
  for ((r = 0; r < repeat; r++)); do
    for config in "${configs[@]}"; do
      rm -rf "$work/out" "$work/.out.cases"
      case $config in
        jobs1) cmd=("$exe" run "$file" --out "$work/out" --jobs 1) ;;
        jobs2) cmd=("$exe" run "$file" --out "$work/out" --jobs 2) ;;
        mpi2) cmd=("${mpi[@]}" "$exe" run "$file" --out "$work/out" --jobs 1) ;;
      esac
      start=$(date +%s.%N)
      status=0
      "${cmd[@]}" > "$work/stdout" 2> "$work/stderr" || status=$?
      end=$(date +%s.%N)
      # 0: every case done; 3: done, some cases failed (recorded): both are complete runs.
      if [ $status != 0 ] && [ $status != 3 ]; then
        echo "$section $config: exit $status" >&2; cat "$work/stderr" >&2; exit 1
      fi
      # The last progress line: "  NAME: DONE/TOTAL cases, F failed, RATE cases/s, S s elapsed"
      last=$(grep 'elapsed' "$work/stderr" | tail -n 1)
      cases=$(sed -E 's#.*: ([0-9]+)/([0-9]+) cases.*#\2#' <<< "$last")
      rate=$(sed -E 's#.* ([0-9.e+]+) cases/s.*#\1#' <<< "$last")
      walls[$config]+="$(echo "$end - $start" | bc -l) "
      engines[$config]+="$(awk -v n="$cases" -v r="$rate" 'BEGIN {print n / r}') "
    done
  done
  for config in "${configs[@]}"; do
    wall=$(tr ' ' '\n' <<< "${walls[$config]}" | grep . | median)
    engine=$(tr ' ' '\n' <<< "${engines[$config]}" | grep . | median)
    [ $config = jobs1 ] && { wall1=$wall; engine1=$engine; }
    printf "%-14s %-7s %6d %9.3f %9.3f %11.0f %12.2f %12.2f\n" "$section" $config "$cases" "$wall" "$engine" \
      "$(echo "$cases / $engine" | bc -l)" "$(echo "$wall1 / $wall" | bc -l)" "$(echo "$engine1 / $engine" | bc -l)"
  done
  unset walls engines
done
echo "# after: $(uptime)"
