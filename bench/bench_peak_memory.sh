#!/usr/bin/env bash
# Peak memory and wall time of a quasi-static [[montecarlo]] study at several sample counts,
# one `clutchopt run` each, in one run: studies/montecarlo_fail_safe.toml without its step
# scenario (its step outputs and limits removed) and with `samples` set. Reported per count:
#   wall_s      the whole command (cases, products, plots, report page), from /usr/bin/time
#   peak_MB     its maximum resident set size (/usr/bin/time -v), 10^6 bytes
#   cases_per_s cases / wall_s
# and, between successive counts, the growth of the peak per added case (bytes/case): flat
# memory shows as a few bytes a case (the numeric output columns, 8 bytes a case an output,
# and the Latin hypercube's permutations, 4 bytes a case an input), records held in memory
# as about 1.5 kB. The load average (uptime) is printed before and after: on a shared machine
# the wall times mean little without it. The output folders go to a temporary folder.
# Usage: bench/bench_peak_memory.sh BUILD_DIR [JOBS] [SAMPLES...]   (default: 2 50000 200000)
set -euo pipefail
build=${1:?usage: $0 BUILD_DIR [JOBS] [SAMPLES...]}
jobs=${2:-2}
shift $(( $# >= 2 ? 2 : 1 ))
counts=("$@")
[ ${#counts[@]} -gt 0 ] || counts=(50000 200000)
root=$(realpath "$(dirname "$0")/..")
exe=$(realpath "$build/studies/clutchopt")
[ -x /usr/bin/time ] || { echo "$0: needs GNU time at /usr/bin/time (Debian package time)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

echo "# $(date -u +%FT%TZ) $(nproc) cores, --jobs $jobs; before: $(uptime)"
printf "%9s %8s %9s %11s %16s\n" samples wall_s peak_MB cases_per_s growth_B_per_case
previous_samples=0
previous_kb=0
for samples in "${counts[@]}"; do
  study="$work/mc_qs_$samples.toml"
  # Paths made absolute (the study lives in the temporary folder); the step scenario, its
  # outputs and its limits removed.
  sed -e "s#^parameters_file = \"#parameters_file = \"$root/studies/#" \
      -e "s#\"\.\./results/#\"$root/results/#g" \
      -e "s#^samples = .*#samples = $samples#" \
      -e "s#, \"step\.t90_s\", \"step\.peak_current_A\"\]#]#" \
      -e "/^scenarios = /d" -e "/output = \"step\./d" \
      -e "s#^name = \"montecarlo_fail_safe\"#name = \"mc_qs_$samples\"#" \
      "$root/studies/montecarlo_fail_safe.toml" > "$study"
  /usr/bin/time -v -o "$work/time.txt" "$exe" run "$study" --jobs "$jobs" --out "$work/out_$samples" \
      > "$work/run.log" 2>&1 || { cat "$work/run.log" >&2; exit 1; }
  kb=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$work/time.txt")
  wall=$(awk -F': ' '/Elapsed \(wall clock\)/ {print $2}' "$work/time.txt" |
         awk -F: '{s = 0; for (i = 1; i <= NF; i++) s = s * 60 + $i; print s}')
  growth="-"
  if [ "$previous_samples" -gt 0 ]; then
    growth=$(awk -v a="$previous_kb" -v b="$kb" -v n="$previous_samples" -v m="$samples" 'BEGIN {printf "%.0f", (b - a) * 1024 / (m - n)}')
  fi
  printf "%9d %8.1f %9.1f %11.0f %16s\n" "$samples" "$wall" "$(awk -v k="$kb" 'BEGIN {print k * 1024 / 1e6}')" \
         "$(awk -v n="$samples" -v w="$wall" 'BEGIN {print n / w}')" "$growth"
  previous_samples=$samples
  previous_kb=$kb
  rm -rf "$work/out_$samples"
done
echo "# after: $(uptime)"
