#!/usr/bin/python3
"""A pandas analysis of a finished design of experiments: results/doe_sizing (the study
studies/doe_sizing.toml, 4096 quasi-static Sobol cases and 256 closed-loop cases in
results/doe_sizing/cases.sqlite, one row per case, unit in every column name).

    PYTHONPATH=build/python /usr/bin/python3 examples/doe_sizing_pandas.py [results/doe_sizing]

It recomputes from the raw cases what the study's summary states (the feasible count and
the best feasible design under the study's constraints, the statistics of every output,
the main effects of examples/doe_sizing_pandas.ipynb's figure) and adds what it does not:
the Spearman rank correlation of each factor with the objective, and the failed cases
of the closed-loop section with their errors. python/tests/test_examples.py runs it and
compares its findings with summary.json and main_effects.csv.
"""
import sys

import numpy
import pandas

import clutchopt


def feasible_mask(cases, design):
    """The cases that meet every constraint of the section's design ("min"/"max" per output)."""
    mask = cases["status"] == "done"
    for constraint in design["constraints"]:
        column = cases[constraint["output"]]
        if "min" in constraint:
            mask &= column >= constraint["min"]
        if "max" in constraint:
            mask &= column <= constraint["max"]
    return mask


def main_effects(cases, design, bins):
    """Mean of every output in `bins` equal-width bins of each factor's range (the study's
    main_effects.csv): {(output, factor column): array of bin means}."""
    effects = {}
    outputs = [output["name"] for output in design["outputs"]]
    for factor in design["factors"]:
        edges = numpy.linspace(factor["from"], factor["to"], bins + 1)
        # Bin k holds from + k w <= x < from + (k + 1) w; the top edge belongs to the last bin.
        index = numpy.clip(numpy.searchsorted(edges, cases[factor["column"]], side="right") - 1, 0, bins - 1)
        grouped = cases[outputs].groupby(index).mean()
        for output in outputs:
            effects[(output, factor["column"])] = grouped[output].reindex(range(bins)).to_numpy()
    return effects


def analyse(folder="results/doe_sizing"):
    study = clutchopt.Study(folder)
    findings = {"sections": study.sections()}
    qs_summary = study.section("quasi_static")
    design = qs_summary["design"]
    cases = study.cases("quasi_static")
    feasible = feasible_mask(cases, design)
    objective = design["objective"]
    candidates = cases[feasible]
    best = candidates.loc[candidates[objective["output"]].idxmin() if objective["sense"] == "minimize"
                          else candidates[objective["output"]].idxmax()]
    outputs = [output["name"] for output in design["outputs"]]
    factors = [factor["column"] for factor in design["factors"]]
    findings.update(
        cases=len(cases),
        feasible=int(feasible.sum()),
        best_case_id=int(best["case_id"]),
        best=best,
        statistics=cases[outputs].agg(["count", "min", "max", "mean"]),
        main_effects=main_effects(cases, design, qs_summary.get("main_effect_bins", 16)),
        # How strongly each factor orders the objective (rank correlation, -1..1).
        spearman=cases[factors].corrwith(cases[objective["output"]], method="spearman").sort_values(key=abs,
                                                                                                     ascending=False))
    closed_loop = study.cases("closed_loop")
    findings["closed_loop_failed"] = closed_loop[closed_loop["status"] == "failed"][["case_id", "error"]]
    cl_design = study.section("closed_loop")["design"]
    findings["closed_loop_feasible"] = int(feasible_mask(closed_loop, cl_design).sum())
    return findings


def main(argv):
    folder = argv[1] if len(argv) > 1 else "results/doe_sizing"
    f = analyse(folder)
    pandas.set_option("display.width", 160)
    print(f["sections"][["name", "kind", "cases", "failed_cases", "wall_time_s"]].to_string(index=False))
    print(f"\nquasi_static: {f['feasible']} of {f['cases']} cases feasible; best feasible case {f['best_case_id']}:")
    print(f["best"].drop(["status", "error", "worker"]).to_string())
    print("\nstatistics of every output:")
    print(f["statistics"].T.to_string())
    print("\nSpearman rank correlation of each factor with the objective:")
    print(f["spearman"].to_string())
    print(f"\nclosed_loop: {f['closed_loop_feasible']} feasible; failed cases:")
    print(f["closed_loop_failed"].to_string(index=False))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
