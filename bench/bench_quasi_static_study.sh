#!/usr/bin/env bash
# Throughput of the quasi-static many-case studies through the CLI (issue 27, aim 1: quasi-static
# Monte Carlo and DOE >= 4x the cases/s of 392512a), base build against new build, side by side:
#   mc:  studies/montecarlo_fail_safe.toml without its closed-loop step scenario (the step
#        outputs and limits dropped), SAMPLES_MC Latin-hypercube samples;
#   doe: the quasi_static [[doe]] of studies/doe_sizing.toml alone, SAMPLES_DOE Sobol cases.
# Every repetition runs `clutchopt run FILE --out DIR --jobs J` (392512a has no --no-html) for each study, each
# J in (1, 2) and each build in turn (base, new), so that a change of the shared machine's load
# touches every configuration alike. Reported per (study, jobs, build): the median over REPEAT
# repetitions (default 3) of the whole run's cases/s (cases / wall seconds of the process) and
# of the case phase's cases/s (the section's last progress line: cases / its elapsed seconds),
# and new / base of both medians. The load average (uptime) is printed before and after.
# Usage: bench/bench_quasi_static_study.sh [-r REPEAT] [-m SAMPLES_MC] [-d SAMPLES_DOE] BASE_BUILD NEW_BUILD
#   BASE_BUILD, NEW_BUILD: build folders holding studies/clutchopt (or the executables themselves)
#   e.g. bench/bench_quasi_static_study.sh /work/wt/base-392512a/build build
set -euo pipefail
repeat=3
samples_mc=40000
samples_doe=32768
usage() { echo "usage: $0 [-r REPEAT] [-m SAMPLES_MC] [-d SAMPLES_DOE] BASE_BUILD NEW_BUILD" >&2; exit 2; }
while getopts r:m:d: option; do
  case $option in
    r) repeat=$OPTARG ;;
    m) samples_mc=$OPTARG ;;
    d) samples_doe=$OPTARG ;;
    *) usage ;;
  esac
done
shift $((OPTIND - 1))
[ $# -eq 2 ] || usage
executable() { if [ -d "$1" ]; then realpath "$1/studies/clutchopt"; else realpath "$1"; fi; }
exes=("$(executable "$1")" "$(executable "$2")")
labels=(base new)
for exe in "${exes[@]}"; do [ -x "$exe" ] || { echo "$0: $exe is not an executable" >&2; exit 2; }; done
repo=$(realpath "$(dirname "$0")/..")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# The Monte Carlo study: the shipped file with absolute paths, no scenario, no step.* output or limit.
sed -e "s|^parameters_file = \"|parameters_file = \"$repo/studies/|" \
    -e "s|\"\.\./results/|\"$repo/results/|g" \
    -e "s|^samples = .*|samples = $samples_mc|" \
    -e 's|, "step\.t90_s", "step\.peak_current_A"\]|]|' \
    -e '/^scenarios = /d' -e '/"step\./d' \
    "$repo/studies/montecarlo_fail_safe.toml" > "$work/mc.toml"
grep -q 'step' <(grep -v '^#' "$work/mc.toml" | grep -v '^name\|^title\|^description') &&
  { echo "$0: the Monte Carlo copy still names the step scenario" >&2; cat "$work/mc.toml" >&2; exit 1; }
# The quasi-static DOE: the file up to its second [[doe]] section.
awk '/^\[\[doe\]\]/ { sections++ } sections < 2 { print }' "$repo/studies/doe_sizing.toml" |
  sed -e "s|^samples = .*|samples = $samples_doe|" > "$work/doe.toml"
studies=(mc doe)
counts=([0]=$samples_mc [1]=$samples_doe)

median() { sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
echo "# $(date -u +%FT%TZ) $(nproc) cores; $repeat repetitions; mc $samples_mc samples, doe $samples_doe cases"
echo "# base: ${exes[0]}"
echo "# new:  ${exes[1]}"
echo "# before: $(uptime)"
declare -A walls=() phases=()
for ((r = 0; r < repeat; r++)); do
  for s in "${!studies[@]}"; do
    for jobs in 1 2; do
      for e in 0 1; do
        rm -rf "$work/out"
        start=$(date +%s.%N)
        status=0
        "${exes[$e]}" run "$work/${studies[$s]}.toml" --out "$work/out" --jobs $jobs > "$work/stdout" 2> "$work/stderr" || status=$?
        end=$(date +%s.%N)
        # 0: every case done; 3: done, some cases failed (recorded): both are complete runs.
        if [ $status != 0 ] && [ $status != 3 ]; then
          echo "${exes[$e]} ${studies[$s]} --jobs $jobs: exit $status" >&2; cat "$work/stderr" >&2; exit 1
        fi
        # The section's last progress line: "  NAME: DONE/TOTAL cases, F failed, RATE cases/s, S s elapsed"
        phase=$(awk '/ s elapsed/ { for (i = 2; i <= NF; i++) if ($i == "s" && $(i + 1) == "elapsed") seconds = $(i - 1) }
                     END { printf "%s", seconds }' "$work/stderr")
        walls["$s.$jobs.$e"]+="$(echo "${counts[$s]} / ($end - $start)" | bc -l) "
        [ -n "$phase" ] && phases["$s.$jobs.$e"]+="$(echo "${counts[$s]} / $phase" | bc -l) "
      done
    done
  done
done
echo "# after: $(uptime)"
printf "%-5s %5s %-5s %14s %16s\n" study jobs build run_cases_per_s phase_cases_per_s
for s in "${!studies[@]}"; do
  for jobs in 1 2; do
    declare -A run=() phase=()
    for e in 0 1; do
      run[$e]=$(tr ' ' '\n' <<< "${walls[$s.$jobs.$e]}" | grep . | median)
      phase[$e]=$(tr ' ' '\n' <<< "${phases[$s.$jobs.$e]:-0}" | grep . | median)
      printf "%-5s %5d %-5s %14.0f %16.0f\n" "${studies[$s]}" $jobs "${labels[$e]}" "${run[$e]}" "${phase[$e]}"
    done
    printf "%-5s %5d %-5s %13.2fx %15.2fx\n" "${studies[$s]}" $jobs ratio "$(echo "${run[1]} / ${run[0]}" | bc -l)" \
      "$(echo "${phase[1]} / ${phase[0]}" | bc -l)"
  done
done
