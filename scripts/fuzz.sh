#!/usr/bin/env bash
# Builds clutchopt's libFuzzer targets with clang (-fsanitize=fuzzer,address,undefined) in
# their own build folder and runs each for RUNS executions.
#   scripts/fuzz.sh [RUNS] [TARGET...]      RUNS default 100000; TARGETs default all:
#     fuzz_csv_reader fuzz_parameter_file fuzz_study_check
# Seeds: the shipped files (data/*.csv for the CSV reader, studies/*.toml for the TOML
# readers) plus fuzz/corpus/<target>/ (kept inputs: crash reproducers and hand-made cases).
# The growing corpus lives in BUILD/corpus/<target>/, crashes in BUILD/artifacts/.
# Environment: CLUTCHOPT_FUZZ_BUILD_DIR (default build-fuzz/), CLUTCHOPT_FUZZ_JOBS (2),
# CLUTCHOPT_FUZZ_TIMEOUT_S (per input, default 20), CLUTCHOPT_FUZZ_MAX_TIME_S (per target,
# default 0 = no limit: stop after this many seconds even if RUNS is not reached),
# CLUTCHOPT_FUZZ_MAX_LEN (longest input in bytes, default 4096: most shipped studies are
# shorter; libFuzzer's own default, the longest seed, is studies/paper.toml's 18 kB and
# makes an execution of the TOML targets about three times slower).
# The fuzzers run under `nice -n 10` (the machine is shared).
# Exit status: 0 when every target ran (RUNS executions or MAX_TIME_S) without a crash, 1 otherwise.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
runs="${1:-100000}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_csv_reader fuzz_parameter_file fuzz_study_check)
build="${CLUTCHOPT_FUZZ_BUILD_DIR:-$root/build-fuzz}"
jobs="${CLUTCHOPT_FUZZ_JOBS:-2}"
timeout_s="${CLUTCHOPT_FUZZ_TIMEOUT_S:-20}"
max_time_s="${CLUTCHOPT_FUZZ_MAX_TIME_S:-0}"
max_len="${CLUTCHOPT_FUZZ_MAX_LEN:-4096}"
case "$runs" in ''|*[!0-9]*) echo "fuzz.sh: RUNS must be a whole number, got '$runs'" >&2; exit 2 ;; esac
case "$max_time_s" in ''|*[!0-9]*) echo "fuzz.sh: CLUTCHOPT_FUZZ_MAX_TIME_S must be a whole number of seconds, got '$max_time_s'" >&2; exit 2 ;; esac
case "$max_len" in ''|0|*[!0-9]*) echo "fuzz.sh: CLUTCHOPT_FUZZ_MAX_LEN must be a positive whole number of bytes, got '$max_len'" >&2; exit 2 ;; esac

csv_only=ON
for target in "${targets[@]}"; do
  case "$target" in
    fuzz_csv_reader) ;;
    fuzz_parameter_file|fuzz_study_check) csv_only=OFF ;;
    *) echo "fuzz.sh: unknown target '$target'; expected fuzz_csv_reader, fuzz_parameter_file or fuzz_study_check" >&2; exit 2 ;;
  esac
done

mkdir -p "$build"
cmake -S "$root/fuzz" -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DCLUTCHOPT_FUZZ_CSV_ONLY="$csv_only" > "$build/configure.log" 2>&1 ||
  { cat "$build/configure.log" >&2; exit 1; }
cmake --build "$build" --target "${targets[@]}" -j "$jobs"

status=0
for target in "${targets[@]}"; do
  name="${target#fuzz_}"
  seeds="$build/seeds/$name"
  corpus="$build/corpus/$name"
  artifacts="$build/artifacts/$name"
  rm -rf "$seeds"
  mkdir -p "$seeds" "$corpus" "$artifacts"
  if [ "$target" = fuzz_csv_reader ]; then
    cp "$root"/data/*.csv "$seeds"/
  else
    cp "$root"/studies/*.toml "$seeds"/
  fi
  if [ -d "$root/fuzz/corpus/$name" ]; then cp "$root/fuzz/corpus/$name"/* "$seeds"/ 2>/dev/null || true; fi
  log="$build/$target.log"
  echo "fuzz.sh: $target, $runs executions (log: $log)"
  set +e
  ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}" UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1}" \
    nice -n 10 "$build/$target" -runs="$runs" -timeout="$timeout_s" -max_total_time="$max_time_s" -max_len="$max_len" -print_final_stats=1 \
    -artifact_prefix="$artifacts/" "$corpus" "$seeds" > "$log" 2>&1
  code=$?
  set -e
  executed="$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || true)"
  if [ $code -ne 0 ]; then
    status=1
    echo "fuzz.sh: $target FAILED (exit $code) after ${executed:-?} executions; reproducer(s):" >&2
    ls "$artifacts" >&2 || true
    grep -m1 -A30 'ERROR:\|==ERROR\|runtime error\|deadly signal\|timeout\|postcondition' "$log" >&2 || tail -40 "$log" >&2
  else
    echo "fuzz.sh: $target ok: ${executed:-?} executions, no crash"
  fi
done
exit $status
