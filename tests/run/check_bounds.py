"""The limit-analysis bracket of the ellipsoid (docs/theory.md#admissible-field-bound) against
the FE collapse, and `roche critical-cohesion` end to end (docs/run.md#critical-cohesion).

usage: check_bounds.py ROCHE CHECK WORKDIR
CHECK: collapse_within_bounds | critical_cohesion_deeve | first_yield_exact
"""
import csv
import json
import os
import shutil
import sys

sys.dont_write_bytecode = True  # keep tests/run free of __pycache__
from check_run import expect, run  # noqa: E402  (the same helpers as the run checks)

ELLIPSOID = "cases/phobos-ellipsoid/phobos-ellipsoid.prm"
# The body of the bracket: homogeneous ellipsoid, quadrupole tide (body force linear in
# position), associated flow (the case's default). P1 on the 4 km mesh runs in ~10 s. The
# compliance criterion is switched off (factor 1e12) so that the collapse is the loss of
# equilibrium itself, located to 2e-4 R_M.
BRACKET = ["--set", "Mesh/Element size (km)=4", "--set", "Solver/Element degree=1",
           "--set", "Loads/Tide=quadrupole", "--set", "Orbit/Compliance divergence factor=1e12",
           "--set", "Orbit/Collapse tolerance (primary radii)=2e-4",
           "--set", "Solver/Output format=none"]


def load(path):
    with open(path) as f:
        return json.load(f)


def collapse_within_bounds(roche, work):
    # For C > 0 the FE collapse bracket [last converged, first failed] must lie inside
    # [d_bound_average, d_bound_admissible] of the same body, without tolerance: the bounds are
    # theorems and their margins here are 0.7 % and more (measured: 4 kPa collapses at 1.8953 in
    # [1.8812, 1.9528], 40 kPa at 1.4223 in [1.3704, 1.6328] R_M).
    for cohesion in ("4", "40"):
        common = BRACKET + ["--set", f"Material/Cohesion (kPa)={cohesion}",
                            "--set", "Orbit/End distance (primary radii)=1.2"]
        out = os.path.join(work, "C" + cohesion)
        run(roche, ["analytic", "--output", out] + common + [ELLIPSOID])
        limits = load(os.path.join(out, "analytic.json"))
        run(roche, ["run", "--output", out, "--set", "Output/Plots=false"] + common + [ELLIPSOID])
        s = load(os.path.join(out, "summary.json"))
        lower, upper = limits["d_bound_average_RM"], limits["d_bound_admissible_RM"]
        expect(s["d_collapse_RM"] is not None, f"C = {cohesion} kPa collapses above 1.2 R_M")
        outer, inner = s["d_collapse_RM"]
        print(f"C = {cohesion} kPa: collapse [{outer}, {inner}] R_M, bounds [{lower}, {upper}]")
        expect(lower <= inner and outer <= upper,
               f"C = {cohesion} kPa: collapse inside d_bound_average <= d <= d_bound_admissible")
        # The exact elastic field is admissible too: no collapse outside its first yield
        # (measured 2.1665 R_M at 4 kPa, 1.5544 at 40 kPa, where it is the tighter bound).
        elastic = limits["d_yield_elastic_RM"]
        expect(outer <= elastic, f"C = {cohesion} kPa: collapse inside d_yield_elastic {elastic}")


def first_yield_exact(roche, work):
    # The cohesive onset against its closed form (docs/theory.md#d-yield-elastic): at 40 kPa the
    # DEEVE is elastic far out (largest utilisation 0.20) and first yields at its centre, at the
    # d_yield_elastic of `roche analytic`. The classic first yield (skin depth 0) of P1 and of P2
    # on the 2 km mesh, each with its two-mesh error estimate (coarse mesh 2.83 km), must hold
    # the exact distance within that estimate and within 0.4 %, near the centre, and the two
    # degrees must agree within their estimates. Measured (bench/study/onset_convergence.py):
    # exact 1.55444; 2 km: P1 1.5580 (+0.23 %), P2 1.5568 (+0.15 %). On the 2.83 km mesh the P2
    # estimate (0.0079) falls short of its error (0.0094): P2 is not yet in its asymptotic range
    # there (successive differences 0.005, 0.007 R_M from 4 km).
    common = ["--set", "Mesh/Element size (km)=2", "--set", "Loads/Tide=quadrupole",
              "--set", "Material/Cohesion (kPa)=40", "--set", "Orbit/Onset skin depth (km)=0",
              "--set", "Orbit/Onset measure=yield below skin",
              "--set", "Orbit/End distance (primary radii)=1.5",
              "--set", "Orbit/Collapse tolerance (primary radii)=2.5e-4",
              "--set", "Orbit/Cycle spacing (primary radii)=0", "--set", "Solver/Output format=none"]
    run(roche, ["analytic", "--output", os.path.join(work, "analytic")] + common + [ELLIPSOID])
    limits = load(os.path.join(work, "analytic", "analytic.json"))
    exact = limits["d_yield_elastic_RM"]
    expect(exact is not None and 1.5 < exact < 1.6, f"d_yield_elastic = {exact} R_M")
    centre = limits["yield_elastic_point_km"]
    expect(max(abs(c) for c in centre) < 1e-3, f"the exact field yields first at the centre {centre}")
    found = {}
    for degree in ("1", "2"):
        out = os.path.join(work, f"p{degree}")
        run(roche, ["run", "--output", out, "--set", "Output/Plots=false",
                    "--set", f"Solver/Element degree={degree}",
                    "--set", "Accuracy/Error estimate=two-mesh"] + common + [ELLIPSOID])
        s = load(os.path.join(out, "summary.json"))
        d, error = s["d_yield_RM"], s["d_yield_error_RM"]
        point = s["yield_point"]["body_km"]
        print(f"P{degree}: d_yield {d} +- {error} R_M at {point} km; exact {exact}")
        expect(abs(d - exact) <= error, f"P{degree}: the exact distance within the error estimate")
        expect(abs(d - exact) <= 0.004 * exact, f"P{degree}: within 0.4 % of the exact distance")
        expect(sum(c * c for c in point) ** 0.5 < 2 * 2.0,
               f"P{degree}: first yield within two element sizes of the centre")
        found[degree] = (d, error)
    (d1, e1), (d2, e2) = found["1"], found["2"]
    expect(abs(d1 - d2) <= e1 + e2, f"P1 and P2 agree within their estimates ({d1}, {d2})")


def critical_cohesion_deeve(roche, work):
    # One distance, 10 % bisection tolerance, -j 2: the files and columns, the FE collapse C_crit
    # inside [C_avg, C_adm] (within the tolerance), the onset needing more cohesion than the
    # collapse, and a rerun that reuses every trial.
    out = os.path.join(work, "cc")
    args = ["critical-cohesion", "--distances", "1.8", "-j", "2", "--relative-tolerance", "10",
            "--output", out] + BRACKET + [ELLIPSOID]
    run(roche, args)
    for name in ("critical-cohesion.csv", "critical-cohesion.json", "critical-cohesion.png"):
        expect(os.path.getsize(os.path.join(out, name)) > 0, f"{name} written")
    with open(os.path.join(out, "critical-cohesion.csv")) as f:
        reader = csv.DictReader(f)
        rows = list(reader)
    columns = ["d_RM", "C_crit_collapse_kPa", "C_crit_collapse_lower_kPa", "C_crit_onset_kPa",
               "C_crit_onset_lower_kPa", "C_crit_average_kPa", "C_crit_admissible_kPa",
               "C_crit_elastic_kPa", "collapse_status", "onset_status"]
    expect(reader.fieldnames == columns, f"CSV columns {reader.fieldnames}")
    expect(len(rows) == 1 and float(rows[0]["d_RM"]) == 1.8, "one row, at 1.8 R_M")
    r = {k: (v if k.endswith("status") else float(v)) for k, v in rows[0].items()}
    expect(r["collapse_status"] == "converged" and r["onset_status"] == "converged",
           "both brackets converged")
    tol = 0.10
    expect(r["C_crit_collapse_kPa"] - r["C_crit_collapse_lower_kPa"]
           <= tol * r["C_crit_collapse_kPa"] + 1e-9, "collapse bracket within 10 %")
    expect(abs(r["C_crit_admissible_kPa"] / r["C_crit_average_kPa"] - 2.5) < 1e-5,
           "C_adm = 5/2 C_avg")
    expect(r["C_crit_collapse_kPa"] >= r["C_crit_average_kPa"] * (1 - tol)
           and r["C_crit_collapse_lower_kPa"] <= r["C_crit_admissible_kPa"] * (1 + tol),
           f"FE collapse C_crit [{r['C_crit_collapse_lower_kPa']}, {r['C_crit_collapse_kPa']}] "
           f"inside [C_avg, C_adm] = [{r['C_crit_average_kPa']}, {r['C_crit_admissible_kPa']}]"
           " within 10 %")
    # The elastic field is admissible as well: above its C the ellipsoid is safe.
    expect(r["C_crit_collapse_lower_kPa"] <= r["C_crit_elastic_kPa"] * (1 + tol),
           f"FE collapse C_crit below the elastic bound {r['C_crit_elastic_kPa']} within 10 %")
    expect(r["C_crit_onset_kPa"] >= r["C_crit_collapse_lower_kPa"],
           "onset needs at least the cohesion of collapse")
    summary = load(os.path.join(out, "critical-cohesion.json"))
    first = summary["n_children_started"]
    expect(first == summary["n_trials"] and first >= 2, f"{first} trial runs")
    run(roche, args)
    again = load(os.path.join(out, "critical-cohesion.json"))
    expect(again["n_children_started"] == 0 and again["n_trials"] == first,
           "a rerun reuses every finished trial")
    with open(os.path.join(out, "critical-cohesion.csv")) as f:
        expect(list(csv.DictReader(f)) == rows, "and gives the same table")


def main():
    roche, check, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    {"collapse_within_bounds": collapse_within_bounds,
     "critical_cohesion_deeve": critical_cohesion_deeve,
     "first_yield_exact": first_yield_exact}[check](roche, work)


if __name__ == "__main__":
    main()
