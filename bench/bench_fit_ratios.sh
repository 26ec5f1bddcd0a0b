#!/bin/bash
# Issue 27 aim 6 in one run: the exp-tanh fit in a fresh process (only BM_ExpTanh) and after
# the other fits (the poly fits and their references first, as in the full bench_fit), each
# against scipy's least_squares (lm) on the same exported data in the same session, and the
# poly 5 fit against numpy. Prints the CPU medians and the ratios.
#   bench/bench_fit_ratios.sh [BUILD_DIR]   (default: build; Release, `cmake --build build --target bench_fit`)
# Pinned to CPU 1 (taskset), 5 repetitions each; ratios > 1 mean clutchopt is faster.
set -euo pipefail
build=${1:-build}
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d /tmp/bench_fit_ratios.XXXXXX)
trap 'rm -rf "$work"' EXIT
bench="$build/bench/bench_fit"
"$bench" --export-data="$work" > /dev/null
common=(--benchmark_repetitions=5 --benchmark_report_aggregates_only=true --benchmark_format=json)
taskset -c 1 "$bench" --benchmark_filter='^BM_ExpTanh$' "${common[@]}" > "$work/fresh.json"
taskset -c 1 "$bench" --benchmark_filter='^BM_Poly5(Reference|Huber|HuberCeres|HuberReference)?$|^BM_ExpTanh$' \
  "${common[@]}" > "$work/after.json"
env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE taskset -c 1 /usr/bin/python3 "$here/bench_fit_python.py" "$work" \
  --json "$work/python.json" > /dev/null
/usr/bin/python3 - "$work" <<'PY'
import json, os, sys
work = sys.argv[1]
def median_ms(file, name):
    for b in json.load(open(os.path.join(work, file)))["benchmarks"]:
        if b["name"] == name + "_median":
            return b["cpu_time"] * {"ms": 1.0, "us": 1e-3, "ns": 1e-6}[b["time_unit"]]
    raise SystemExit(f"{name} missing from {file}")
python = json.load(open(os.path.join(work, "python.json")))
fresh, after = median_ms("fresh.json", "BM_ExpTanh"), median_ms("after.json", "BM_ExpTanh")
poly = median_ms("after.json", "BM_Poly5")
scipy, numpy = python["exp_tanh"]["cpu_ms"], python["poly5"]["cpu_ms"]
print(f"load average {os.getloadavg()[0]:.2f}; CPU medians of 5, pinned to CPU 1")
print(f"exp-tanh, fresh process (only BM_ExpTanh): {fresh:.3f} ms; scipy lm {scipy:.3f} ms: {scipy / fresh:.2f} x (aim >= 2)")
print(f"exp-tanh, after the other fits:            {after:.3f} ms; scipy lm {scipy:.3f} ms: {scipy / after:.2f} x (aim >= 2)")
print(f"exp-tanh, fresh / after:                   {fresh / after:.3f} (aim: 1)")
print(f"poly 5:                                    {poly:.3f} ms; numpy {numpy:.3f} ms: {numpy / poly:.2f} x (aim >= 3)")
PY
