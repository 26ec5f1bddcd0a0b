#!/usr/bin/env bash
# Wall time of a whole `clutchopt run STUDY` (cases, tables, summaries, plots, the report page
# index.html) at --jobs 1 and --jobs 2, and their ratio (issue 27, aim 3: doe_sizing >= 1.7x
# faster at --jobs 2). Several executables may be given (e.g. the Release build of the base and
# of a change): every repetition runs each executable at --jobs 1, then at --jobs 2, in turn,
# so that a change of the shared machine's load touches every configuration alike. Reported:
# the median wall time of each configuration over REPEAT repetitions (default 5), the ratio
# jobs1 / jobs2 of the medians, and the load average (uptime) before and after.
# Also printed per configuration: the median of the case phases alone (cases_s: the seconds
# of each section's last progress line, summed over the sections).
# Usage: bench/bench_study_jobs.sh [-r REPEAT] [-s STUDY.toml] EXECUTABLE [EXECUTABLE ...]
#   e.g. bench/bench_study_jobs.sh -r 5 /tmp/clutchopt-base build/studies/clutchopt
set -euo pipefail
repeat=5
study=$(dirname "$0")/../studies/doe_sizing.toml
while getopts r:s: option; do
  case $option in
    r) repeat=$OPTARG ;;
    s) study=$OPTARG ;;
    *) echo "usage: $0 [-r REPEAT] [-s STUDY.toml] EXECUTABLE [EXECUTABLE ...]" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
[ $# -ge 1 ] || { echo "usage: $0 [-r REPEAT] [-s STUDY.toml] EXECUTABLE [EXECUTABLE ...]" >&2; exit 2; }
study=$(realpath "$study")
exes=()
for exe in "$@"; do exes+=("$(realpath "$exe")"); done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
median() { sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }

echo "# $(date -u +%FT%TZ) $(nproc) cores; study $study; $repeat repetitions"
echo "# before: $(uptime)"
declare -A walls=() engines=()
for ((r = 0; r < repeat; r++)); do
  for e in "${!exes[@]}"; do
    for jobs in 1 2; do
      rm -rf "$work/out" "$work/.out.cases"
      start=$(date +%s.%N)
      status=0
      "${exes[$e]}" run "$study" --out "$work/out" --jobs $jobs > "$work/stdout" 2> "$work/stderr" || status=$?
      end=$(date +%s.%N)
      # 0: every case done; 3: done, some cases failed (recorded): both are complete runs.
      if [ $status != 0 ] && [ $status != 3 ]; then
        echo "${exes[$e]} --jobs $jobs: exit $status" >&2; cat "$work/stderr" >&2; exit 1
      fi
      # Each section's last progress line: "  NAME: DONE/TOTAL cases, F failed, RATE cases/s, S s elapsed"
      engine=$(awk '/ s elapsed/ { for (i = 2; i <= NF; i++) if ($i == "s" && $(i + 1) == "elapsed") seconds[$1] = $(i - 1) }
                    END { for (s in seconds) t += seconds[s]; printf "%.3f", t }' "$work/stderr")
      walls["$e.$jobs"]+="$(echo "$end - $start" | bc -l) "
      engines["$e.$jobs"]+="$engine "
    done
  done
done
echo "# after: $(uptime)"
printf "%-40s %5s %9s %9s %12s %12s\n" executable jobs wall_s cases_s wall_ratio cases_ratio
for e in "${!exes[@]}"; do
  for jobs in 1 2; do
    wall=$(tr ' ' '\n' <<< "${walls[$e.$jobs]}" | grep . | median)
    engine=$(tr ' ' '\n' <<< "${engines[$e.$jobs]}" | grep . | median)
    if [ $jobs = 1 ]; then
      wall1=$wall; engine1=$engine
      printf "%-40s %5d %9.3f %9.3f %12s %12s\n" "${exes[$e]}" $jobs "$wall" "$engine" "" ""
    else
      printf "%-40s %5d %9.3f %9.3f %12.2f %12.2f\n" "${exes[$e]}" $jobs "$wall" "$engine" \
        "$(echo "$wall1 / $wall" | bc -l)" "$(echo "$engine1 / $engine" | bc -l)"
    fi
  done
done
