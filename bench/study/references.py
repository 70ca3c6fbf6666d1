"""Section 1 of the study: speed against error on two problems with known answers.

(a) The self-gravitating elastic sphere (R = 10 km) against its closed form (docs/solver.md
    §7.1): one elastic solve per configuration (bench/solver/bench_gravitating_sphere, the mesh
    and closed form of tests/solver/test_gravitating_sphere.cc). Error: relative L2 stress error.
(b) The cohesionless Phobos DEEVE (cases/phobos-ellipsoid): all points reach the cone together,
    so Holsapple's volume-averaged d_disrupt is the exact collapse distance
    (docs/theory.md#limit-analysis-bracket). One
    `roche run` per configuration. Error: |midpoint of the collapse bracket - d_disrupt| /
    d_disrupt.

Each for element degree 1 and 2, four mesh sizes, CG+GAMG and MUMPS (MUMPS skipped above a size
where Debian's reference-BLAS MUMPS would dominate the study's hour, see DIRECT_LIMIT_*).
"""
import json
import math
import os

import common

SECTION = "references"

# The sphere's deal.II ball meshes: DOFs per (degree, refinement level) (measured; the study
# uses it only to decide which MUMPS configurations to skip before running them).
SPHERE_DOFS = {(1, 0): 120, (1, 1): 777, (1, 2): 5727, (1, 3): 44283, (1, 4): 348915,
               (2, 0): 777, (2, 1): 5727, (2, 2): 44283, (2, 3): 348915}
SPHERE_LEVELS = {"full": {1: [1, 2, 3, 4], 2: [0, 1, 2, 3]},
                 "quick": {1: [0, 1, 2], 2: [0, 1]}}
# MUMPS (reference BLAS, one factorisation) took 56 s (P1) and 87 s (P2) at 44 283 DOFs and
# grows ~N^2: the next level (3.5e5 DOFs) would take about an hour, so it is skipped.
DIRECT_LIMIT_SPHERE = 5e4

DEEVE_CASE = "cases/phobos-ellipsoid/phobos-ellipsoid.prm"
DEEVE_SIZES_KM = {"full": {1: [4.0, 2.83, 2.0, 1.41], 2: [5.66, 4.0, 2.83, 2.0]},
                  "quick": {1: [8.0, 6.0], 2: [8.0, 6.0]}}
# A run near collapse refactorises at every Newton iteration: MUMPS took 41 s for the whole
# 3 516-DOF run (CG+GAMG 23 s) and its cost grows ~N^2, so runs above this size are skipped.
DIRECT_LIMIT_RUN = 8000
# DOFs per V/h^3 on the DEEVE (measured 40 at 4 km, 26 at 2 km for P2): only for skipping.
DOFS_PER_CELL_VOLUME = {1: 5.5, 2: 32.0}
DEEVE_VOLUME_KM3 = 5615.0
DEEVE_LENGTH_KM = 2 * 12.95  # extent along x (the length 'Mesh/Elements across' divides)
# The collapse is the loss of equilibrium. The default compliance criterion (25x the first
# step's compliance) stops 0.5 % before it on the DEEVE (section 2 measures it); the reference
# runs use a factor whose bias is small but which stops before the last, most expensive
# near-singular solves (their CG iterations and MUMPS fallbacks take minutes each).
REFERENCE_COMPLIANCE_FACTOR = 400
# Bracket width [R_M]: the midpoint is then within 1.3e-4 R_M (0.006 %) of the FE collapse.
REFERENCE_COLLAPSE_TOLERANCE = 2.5e-4
RUN_TIMEOUT_S = 900

SOLVERS = ["cg-gamg", "mumps"]
SOLVER_LABEL = {"cg-gamg": "CG+GAMG", "mumps": "MUMPS"}


def deeve_settings(degree, size_km, solver):
    return {"Mesh/Element size (km)": size_km, "Solver/Element degree": degree,
            "Solver/Linear solver": solver,
            "Orbit/Compliance divergence factor": REFERENCE_COMPLIANCE_FACTOR,
            "Orbit/Collapse tolerance (primary radii)": REFERENCE_COLLAPSE_TOLERANCE}


def run_sphere(ctx, degree, level, solver):
    def compute(folder):
        os.makedirs(folder, exist_ok=True)
        log = os.path.join(folder, "run.log")
        command = ctx.mpi_prefix() + [ctx.sphere_program(), "--degree", str(degree),
                                      "--level", str(level), "--solver", solver]
        code, wall, peak = common.run_measured(command, log, env=common.mpi_environment(),
                                               timeout=RUN_TIMEOUT_S)
        if code != 0:
            raise RuntimeError(f"exit {code}: {common.last_line(log)}")
        with open(log) as f:
            line = [l for l in f if l.startswith("{")][-1]
        result = json.loads(line)
        # The program's own sum of the ranks' peaks is exact; the polled one is the fallback.
        result.update({"wall_s": wall, "error": result["stress_error"], "np": ctx.np,
                       "peak_memory_mb": max(result.get("peak_memory_mb", 0), 0) or peak})
        return result
    key = f"sphere-p{degree}-level{level}-{solver}"
    return common.cached(ctx, SECTION, key, compute,
                         f"sphere P{degree} level {level} {SOLVER_LABEL[solver]}")


def run_deeve(ctx, degree, size_km, solver):
    def compute(folder):
        r = common.roche_run(ctx, folder, DEEVE_CASE, deeve_settings(degree, size_km, solver),
                             timeout=RUN_TIMEOUT_S)
        s = r["summary"]
        mid = common.bracket_mid(s["d_collapse_RM"])
        if mid is None:
            raise RuntimeError("no collapse above the end distance")
        r.update({"degree": degree, "size_km": size_km, "solver": solver,
                  "d_collapse_RM": s["d_collapse_RM"], "d_collapse_mid_RM": mid,
                  "d_onset_RM": s["d_onset_RM"], "d_disrupt_RM": s["d_disrupt_RM"],
                  "signed_error": mid / s["d_disrupt_RM"] - 1,
                  "error": abs(mid / s["d_disrupt_RM"] - 1),
                  "element_size_km": s["mesh"]["element_size_km"],
                  "collapse_criterion": s["collapse_criterion"]})
        del r["summary"]
        return r
    key = f"deeve-p{degree}-{size_km:g}km-{solver}"
    return common.cached(ctx, SECTION, key, compute,
                         f"DEEVE collapse P{degree} {size_km:g} km {SOLVER_LABEL[solver]}")


def skipped(reason, **fields):
    fields.update({"status": "skipped", "error": reason})
    return fields


def collect(ctx):
    mode = "quick" if ctx.quick else "full"
    sphere, deeve = [], []
    for degree in (1, 2):
        for level in SPHERE_LEVELS[mode][degree]:
            for solver in SOLVERS:
                dofs = SPHERE_DOFS[(degree, level)]
                if solver == "mumps" and dofs > DIRECT_LIMIT_SPHERE:
                    ctx.log(f"      sphere P{degree} level {level} MUMPS: skipped "
                            f"({dofs} DOFs > {DIRECT_LIMIT_SPHERE:.0f})")
                    sphere.append(skipped("too big for MUMPS", degree=degree, level=level,
                                          solver=solver, n_dofs=dofs))
                    continue
                r = run_sphere(ctx, degree, level, solver)
                r.update({"degree": degree, "level": level, "solver": solver})
                sphere.append(r)
    for degree in (1, 2):
        for size in DEEVE_SIZES_KM[mode][degree]:
            for solver in SOLVERS:
                estimate = DOFS_PER_CELL_VOLUME[degree] * DEEVE_VOLUME_KM3 / size ** 3
                if solver == "mumps" and estimate > DIRECT_LIMIT_RUN:
                    ctx.log(f"      DEEVE P{degree} {size:g} km MUMPS: skipped "
                            f"(~{estimate:.0f} DOFs > {DIRECT_LIMIT_RUN})")
                    deeve.append(skipped("too big for MUMPS", degree=degree, size_km=size,
                                         solver=solver, n_dofs=round(estimate)))
                    continue
                r = run_deeve(ctx, degree, size, solver)
                r.update({"degree": degree, "size_km": size, "solver": solver})
                deeve.append(r)
    return sphere, deeve


def ok(rows):
    return [r for r in rows if r.get("status") == "ok"]


def pareto_plot(ctx, rows, title, error_label, filename):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    figure, axes = plt.subplots(figsize=(6.4, 4.4))
    good = [r for r in ok(rows) if r.get("error") is not None and r["error"] > 0]
    markers = {1: "o", 2: "s"}
    colours = {"cg-gamg": "tab:blue", "mumps": "tab:orange"}
    for degree in (1, 2):
        for solver in SOLVERS:
            pts = sorted((r["wall_s"], r["error"]) for r in good
                         if r["degree"] == degree and r["solver"] == solver)
            if pts:
                axes.plot([p[0] for p in pts], [p[1] for p in pts], marker=markers[degree],
                          color=colours[solver], linestyle=":" if solver == "mumps" else "-",
                          label=f"P{degree} {SOLVER_LABEL[solver]}")
    points = [(r["wall_s"], r["error"]) for r in good]
    front = common.pareto_front(points)
    if front:
        axes.plot([points[i][0] for i in front], [points[i][1] for i in front], color="k",
                  linewidth=3, alpha=0.25, label="Pareto front")
    for target in (1e-2, 1e-3, 1e-4):
        axes.axhline(target, color="grey", linewidth=0.6, linestyle="--")
    axes.set_xscale("log")
    axes.set_yscale("log")
    axes.set_xlabel(f"wall time [s] ({ctx.np} MPI process{'es' if ctx.np > 1 else ''})")
    axes.set_ylabel(error_label)
    axes.set_title(title, fontsize=10)
    axes.grid(True, which="both", alpha=0.3)
    if axes.get_legend_handles_labels()[0]:
        axes.legend(fontsize=8)
    else:
        axes.text(0.5, 0.5, "no configuration measured", transform=axes.transAxes,
                  ha="center")
    figure.tight_layout()
    return common.save_png(figure, os.path.join(ctx.images, filename))


def recommendation(rows, describe):
    """For 1 %, 0.1 %, 0.01 %: the fastest measured configuration within the target."""
    lines = []
    good = [r for r in ok(rows) if r.get("error") is not None]
    best_error = min((r["error"] for r in good), default=None)
    for target in (1e-2, 1e-3, 1e-4):
        within = [r for r in good if r["error"] <= target]
        if within:
            r = min(within, key=lambda r: r["wall_s"])
            lines.append(f"* **{common.pct(target)}**: {describe(r)} — error "
                         f"{common.pct(r['error'], 2)}, {r['wall_s']:.1f} s, "
                         f"{r['n_dofs']} DOFs.")
        else:
            lines.append(f"* **{common.pct(target)}**: not reached within the study's sizes "
                         f"(smallest error measured: {common.pct(best_error, 2)}).")
    return "\n".join(lines) + "\n"


def observed_orders(rows, size_key):
    """Error reduction rate between successive meshes of each degree (CG+GAMG rows)."""
    rates = {}
    for degree in (1, 2):
        series = sorted(((r[size_key], r["error"]) for r in ok(rows)
                         if r["degree"] == degree and r["solver"] == "cg-gamg"
                         and r.get("error")), reverse=True)
        rates[degree] = [math.log(e0 / e1) / math.log(h0 / h1)
                         for (h0, e0), (h1, e1) in zip(series, series[1:])
                         if e0 > 0 and e1 > 0 and h0 != h1]
    return rates


def row_status(r):
    if r.get("status") == "not run":
        return "not run (--only)"
    if r.get("status") == "skipped":
        return f"skipped: {r['error']}"
    if r.get("status") != "ok":
        return "FAILED: " + r.get("error", "?")
    return ""


def sphere_table(rows):
    out = []
    for r in sorted(rows, key=lambda r: (r["degree"], r["level"], r["solver"])):
        good = r.get("status") == "ok"
        out.append([f"P{r['degree']}", r["level"], r.get("n_dofs"),
                    common.fmt(r.get("h_m")) if good else "", SOLVER_LABEL[r["solver"]],
                    f"{r['wall_s']:.2f}" if good else "",
                    f"{r['peak_memory_mb']:.0f}" if good else "",
                    r.get("linear_iterations", "") if good else "",
                    common.pct(r.get("stress_error"), 3) if good else "",
                    common.pct(r.get("displacement_error"), 3) if good else "",
                    row_status(r)])
    return common.table(["degree", "level", "DOFs", "h [m]", "solver", "wall [s]",
                         "peak memory [MB]", "CG its", "L2 stress error",
                         "max nodal |u| error", "note"], out)


def deeve_table(rows):
    out = []
    for r in sorted(rows, key=lambda r: (r["degree"], -r["size_km"], r["solver"])):
        good = r.get("status") == "ok"
        bracket = r.get("d_collapse_RM") if good else None
        out.append([f"P{r['degree']}", f"{r['size_km']:g}", r.get("n_dofs"),
                    SOLVER_LABEL[r["solver"]], f"{r['wall_s']:.1f}" if good else "",
                    f"{r['peak_memory_mb']:.0f}" if good else "",
                    f"[{bracket[0]:.5f}, {bracket[1]:.5f}]" if bracket else "",
                    f"{100 * r['signed_error']:+.3f} %" if good else "",
                    f"{r['d_onset_RM']:.4f}" if good and r.get("d_onset_RM") else "",
                    row_status(r)])
    return common.table(["degree", "element size [km]", "DOFs", "solver", "wall [s]",
                         "peak memory [MB]", "d_collapse bracket [R_M]",
                         "error vs d_disrupt", "d_onset [R_M]", "note"], out)


def fe_limit_text(rows, d_disrupt):
    """Where the collapse distances of both degrees converge, against Holsapple's value."""
    fine = {}
    for r in ok(rows):
        k = r["degree"]
        if k not in fine or r["element_size_km"] < fine[k]["element_size_km"]:
            fine[k] = r
    if not fine or not d_disrupt:
        return ""
    parts = [f"P{k} at {r['element_size_km']:g} km: {r['d_collapse_mid_RM']:.5f} R_M "
             f"({100 * (r['d_collapse_mid_RM'] / d_disrupt - 1):+.3f} %)"
             for k, r in sorted(fine.items())]
    return ("The finest meshes give " + "; ".join(parts) + ". Where both degrees agree, the "
            "remaining offset from d_disrupt is not a mesh error: section 4 measures the "
            "discretisation error against the finest P2 run instead. ")


def run(ctx, shared):
    sphere, deeve = collect(ctx)
    shared["sphere"] = sphere
    shared["deeve"] = deeve
    sphere_png = pareto_plot(ctx, sphere, "Self-gravitating elastic sphere vs closed form",
                             "relative L2 stress error", "sphere-pareto.png")
    deeve_png = pareto_plot(ctx, deeve, "Cohesionless DEEVE: collapse vs Holsapple d_disrupt",
                            "|d_collapse - d_disrupt| / d_disrupt", "deeve-pareto.png")
    d_disrupt = next((r["d_disrupt_RM"] for r in ok(deeve)), None)
    sphere_rates = observed_orders(sphere, "h_m")
    deeve_rates = observed_orders(deeve, "size_km")

    def rates_text(rates):
        return "; ".join(f"P{k}: " + (", ".join(f"{x:.2f}" for x in v) if v else "—")
                         for k, v in rates.items())

    md = ["## 1. References with known answers\n",
          "Every configuration is one process with "
          f"`mpirun -np {ctx.np}` (wall time of the whole process, including mesh and set-up; "
          "peak memory = the sum of the peak resident set sizes of all ranks). MUMPS is "
          "Debian's build on the reference BLAS, so its factorisation is slow (docs/solver.md "
          "§5); configurations where it would dominate the hour are skipped and marked.\n",
          "### 1a. Self-gravitating elastic sphere (closed form)\n",
          "R = 10 km, ρ = 1861 kg/m³, E = 100 MPa, ν = 0.25, free body, one elastic solve "
          "(`bench/solver/bench_gravitating_sphere`, the meshes and closed form of "
          "`tests/solver/test_gravitating_sphere.cc`: deal.II's ball refined `level` times, "
          "24 tetrahedra per hexahedron, P2 isoparametric). Error: relative L2 norm of the "
          f"stress error. MUMPS is skipped above {DIRECT_LIMIT_SPHERE:.0e} DOFs (one "
          "factorisation took 56–87 s at 44 283 DOFs and grows ~N²).\n",
          sphere_table(sphere),
          f"Observed orders of the stress error (CG+GAMG, successive meshes): "
          f"{rates_text(sphere_rates)} (theory: k for P_k).\n",
          f"![sphere Pareto]({ctx.images_link}/{sphere_png})\n",
          "Which settings for a given accuracy of the elastic stress field (fastest measured "
          "configuration):\n",
          recommendation(sphere, lambda r: f"P{r['degree']}, level {r['level']}, "
                                           f"{SOLVER_LABEL[r['solver']]}"),
          "### 1b. Cohesionless Phobos DEEVE: collapse distance (exact: Holsapple)\n",
          f"`{DEEVE_CASE}` (C = 0, φ = 35°, associated, outer cone), full `roche run` from "
          "2.76 R_M. The reference is Holsapple's volume-averaged distance "
          + (f"d_disrupt = {d_disrupt:.5f} R_M" if d_disrupt else "d_disrupt")
          + ", exact if every point reaches the cone together "
          "([theory.md](theory.md#limit-analysis-bracket)). Settings "
          "besides the mesh and solver: "
          f"`Orbit/Collapse tolerance (primary radii) = {REFERENCE_COLLAPSE_TOLERANCE}` (the "
          "error uses the bracket midpoint) and `Orbit/Compliance divergence factor = "
          f"{REFERENCE_COMPLIANCE_FACTOR}`: collapse is the loss of equilibrium, and the "
          "default factor 25 stops ~0.5 % early (section 2); 400 keeps that bias at or below "
          "~0.01 % while skipping the last near-singular solves, which can cost minutes each. "
          f"MUMPS runs are skipped above ~{DIRECT_LIMIT_RUN} DOFs (a run refactorises at every "
          "Newton iteration near collapse).\n",
          deeve_table(deeve),
          f"Observed orders of the error against d_disrupt (CG+GAMG): "
          f"{rates_text(deeve_rates)}. " + fe_limit_text(deeve, d_disrupt)
          + "d_onset (f_p + 0.01 above its value after the ramp) has no closed form; it is "
          "listed to show how strongly it depends on the mesh.\n",
          f"![DEEVE Pareto]({ctx.images_link}/{deeve_png})\n",
          "Which settings for a given accuracy of the collapse distance (fastest measured "
          "configuration):\n",
          recommendation(deeve, lambda r: f"P{r['degree']}, {r['size_km']:g} km, "
                                          f"{SOLVER_LABEL[r['solver']]}")]
    return "\n".join(md)
