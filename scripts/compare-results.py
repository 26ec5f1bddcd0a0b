#!/usr/bin/python3
"""Compares two results/ trees, as a restructuring must leave them: every file byte for byte
except what a run cannot reproduce (wall and CPU times, the date written, SVG plots whose
gnuplot output embeds nothing of ours but may differ by build), and every cases.sqlite row
by row without its timing columns (seconds, worker, written_utc).

Usage: /usr/bin/python3 scripts/compare-results.py BASELINE_RESULTS NEW_RESULTS
Exit 0 when they agree, 1 with the differences listed."""
import json
import os
import sqlite3
import sys

TIMING_KEYS = {"wall_time_s", "cpu_time_s", "seconds", "written_utc", "elapsed_s", "case_seconds",
               "cases_per_second", "evaluated_cases", "timings", "critical_path_s"}


def strip_timing(value):
    if isinstance(value, dict):
        return {k: strip_timing(v) for k, v in value.items() if k not in TIMING_KEYS and not k.endswith("_time_s")}
    if isinstance(value, list):
        return [strip_timing(v) for v in value]
    return value


def database_rows(path):
    connection = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    tables = {}
    for (name,) in connection.execute("SELECT name FROM sqlite_master WHERE type='table' ORDER BY name"):
        columns = [row[1] for row in connection.execute(f'PRAGMA table_info("{name}")')]
        kept = [c for c in columns if c not in ("seconds", "worker", "written_utc")]
        query = "SELECT " + ", ".join(f'"{c}"' for c in kept) + f' FROM "{name}"'
        tables[name] = (kept, sorted(connection.execute(query).fetchall(), key=repr))
    connection.close()
    return tables


def compare(baseline, new):
    problems = []
    files = set()
    for root in (baseline, new):
        for folder, _, names in os.walk(root):
            for name in names:
                files.add(os.path.relpath(os.path.join(folder, name), root))
    for relative in sorted(files):
        a, b = os.path.join(baseline, relative), os.path.join(new, relative)
        if not os.path.exists(a) or not os.path.exists(b):
            problems.append(f"only in {'new' if os.path.exists(b) else 'baseline'}: {relative}")
            continue
        if relative.endswith(".svg"):
            continue
        if relative.endswith(".json"):
            with open(a) as fa, open(b) as fb:
                if strip_timing(json.load(fa)) != strip_timing(json.load(fb)):
                    problems.append(f"differs (beyond timings): {relative}")
        elif relative.endswith(".sqlite"):
            if database_rows(a) != database_rows(b):
                problems.append(f"rows differ: {relative}")
        else:
            with open(a, "rb") as fa, open(b, "rb") as fb:
                if fa.read() != fb.read():
                    problems.append(f"differs: {relative}")
    return problems


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    found = compare(sys.argv[1], sys.argv[2])
    for line in found:
        print(line)
    print(f"compare-results: {len(found)} difference(s)")
    sys.exit(1 if found else 0)
