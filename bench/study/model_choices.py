"""Section 2 of the study: what each modelling choice costs and how much it moves the answer.

On the cohesionless Phobos DEEVE (4 km, P2, CG+GAMG; quick: 8 km) each variant changes one
setting of the baseline (the case's defaults): the quadrupole instead of the exact point-mass
tide, the exact polyhedral gravity of the ellipsoid's triangulation instead of the closed form,
uniform instead of adaptive distance steps, and the collapse criterion (the compliance
divergence factor, whose bias the Distance-tolerance rule needs). On the real Phobos shape (4 km)
the tide and the self-gravity evaluation points, where the shape makes them matter.
Reported: wall time and the change of d_onset and d_collapse against the baseline.
"""
import common
import references
import phobos_convergence

SECTION = "model-choices"
DEEVE_CASE = "cases/phobos-ellipsoid/phobos-ellipsoid.prm"
PHOBOS_CASE = "cases/phobos/phobos.prm"
COLLAPSE_TOLERANCE = 2.5e-4  # [R_M]: resolves changes of ~1e-4 R_M (the default is 1e-3)
RUN_TIMEOUT_S = 900

# (key, what changes, settings). The compliance factors give the criterion's bias curve.
DEEVE_VARIANTS = [
    ("baseline", "baseline: exact tide, closed-form gravity, adaptive steps, compliance 25", {}),
    ("quadrupole-tide", "quadrupole tide", {"Loads/Tide": "quadrupole"}),
    ("polyhedral-gravity", "polyhedral gravity of the ellipsoid (20 480 facets)",
     {"Loads/Self-gravity": "polyhedron"}),
    ("uniform-steps", "uniform 0.02 R_M steps (no growth, no f_p-driven halving)",
     {"Orbit/Maximum step (primary radii)": 0.02, "Orbit/Target plastic growth per step": 1}),
    ("compliance-100", "compliance divergence factor 100",
     {"Orbit/Compliance divergence factor": 100}),
    ("compliance-400", "compliance divergence factor 400",
     {"Orbit/Compliance divergence factor": 400}),
    ("compliance-off", "no compliance criterion (factor 1e6): loss of equilibrium only",
     {"Orbit/Compliance divergence factor": 1e6}),
]
PHOBOS_VARIANTS = [
    ("baseline", "baseline: exact tide, polyhedral gravity at quadrature points", {}),
    ("quadrupole-tide", "quadrupole tide", {"Loads/Tide": "quadrupole"}),
    ("gravity-at-nodes", "self-gravity at the nodes, interpolated",
     {"Solver/Self-gravity at nodes": "true"}),
]


def run_variant(ctx, body, case, size_km, key, label, settings):
    def compute(folder):
        full = {"Mesh/Element size (km)": size_km, "Solver/Linear solver": "cg-gamg",
                "Orbit/Collapse tolerance (primary radii)": COLLAPSE_TOLERANCE}
        full.update(settings)
        r = common.roche_run(ctx, folder, case, full, timeout=RUN_TIMEOUT_S)
        s = r.pop("summary")
        r.update({"d_onset_RM": s["d_onset_RM"], "d_collapse_RM": s["d_collapse_RM"],
                  "d_collapse_mid_RM": common.bracket_mid(s["d_collapse_RM"]),
                  "d_disrupt_RM": s["d_disrupt_RM"],
                  "collapse_criterion": s["collapse_criterion"]})
        return r
    return common.cached(ctx, SECTION, f"{body}-{size_km:g}km-{key}", compute,
                         f"{body} {size_km:g} km: {label}")


def difference(value, base):
    if value is None or base is None:
        return "—"
    return f"{value - base:+.4f} ({100 * (value / base - 1):+.3f} %)"


def variant_table(results, baseline):
    rows = []
    for key, label, r in results:
        good = r.get("status") == "ok"
        b_ok = baseline.get("status") == "ok"
        rows.append([label, f"{r['wall_s']:.1f}" if good else "",
                     f"{r['wall_s'] / baseline['wall_s']:.2f}" if good and b_ok else "",
                     common.fmt(r.get("d_onset_RM"), 5) if good else "",
                     difference(r.get("d_onset_RM"), baseline.get("d_onset_RM"))
                     if good and b_ok and key != "baseline" else "",
                     common.fmt(r.get("d_collapse_mid_RM"), 5) if good else "",
                     difference(r.get("d_collapse_mid_RM"), baseline.get("d_collapse_mid_RM"))
                     if good and b_ok and key != "baseline" else "",
                     "" if good else references.row_status(r),
                     f"{r['load_average_at_start']:.1f}" if good and
                     r.get("load_average_at_start") is not None else ""])
    return common.table(["variant", "wall [s]", "× baseline", "d_onset [R_M]",
                         "Δ d_onset [R_M]", "d_collapse (mid) [R_M]", "Δ d_collapse [R_M]",
                         "note", "load"], rows)


def compliance_bias(results):
    """Relative bias of the collapse distance per compliance factor, against the loss of
    equilibrium (factor 1e6) on the same mesh: {factor: bias} (factor 25 = the baseline)."""
    by_key = {key: r for key, _, r in results}
    reference = by_key.get("compliance-off", {})
    if reference.get("status") != "ok" or reference.get("d_collapse_mid_RM") is None:
        return {}
    d_ref = reference["d_collapse_mid_RM"]
    # A bias below half the bracket is not resolved: count it at that resolution.
    resolution = 0.5 * COLLAPSE_TOLERANCE / d_ref
    bias = {}
    for key, factor in (("baseline", 25), ("compliance-100", 100), ("compliance-400", 400)):
        r = by_key.get(key, {})
        if r.get("status") == "ok" and r.get("d_collapse_mid_RM") is not None:
            bias[factor] = max(r["d_collapse_mid_RM"] / d_ref - 1, resolution)
    return bias


def run(ctx, shared):
    deeve_size = 8.0 if ctx.quick else 4.0
    phobos_size = 8.0 if ctx.quick else 4.0
    deeve = [(key, label, run_variant(ctx, "deeve", DEEVE_CASE, deeve_size, key, label, s))
             for key, label, s in DEEVE_VARIANTS]
    # The real shape's baseline is section 3's run at the same size (same settings): one run
    # less. Quick mode runs no variant: each real-shape run costs ~30 s of rigid-body lift-off
    # analysis whatever the mesh, and the DEEVE rows exercise the same code.
    phobos = [("baseline", PHOBOS_VARIANTS[0][1], phobos_convergence.run_size(ctx, phobos_size))]
    for key, label, s in [] if ctx.quick else PHOBOS_VARIANTS[1:]:
        phobos.append((key, label, run_variant(ctx, "phobos", PHOBOS_CASE, phobos_size, key,
                                               label, s)))
    bias = compliance_bias(deeve)
    shared["compliance_bias"] = bias
    shared["compliance_bias_mesh_km"] = deeve_size
    d_disrupt = next((r["d_disrupt_RM"] for _, _, r in deeve if r.get("status") == "ok"), None)
    md = ["## 2. Model choices: speed and change of the answer\n",
          f"Each row changes one setting of the baseline; P2, CG+GAMG, `Orbit/Collapse "
          f"tolerance (primary radii) = {COLLAPSE_TOLERANCE}`, `mpirun -np {ctx.np}`. Δ is the "
          "change against the baseline (positive: farther from the primary). The wall-time "
          "ratios are only as good as the machine was quiet (load average per row in the "
          "last column).\n",
          f"### Phobos DEEVE, {deeve_size:g} km"
          + (f" (exact collapse d_disrupt = {d_disrupt:.5f} R_M)" if d_disrupt else "") + "\n",
          variant_table(deeve, deeve[0][2]),
          f"### Real Phobos shape, {phobos_size:g} km\n",
          variant_table(phobos, phobos[0][2])]
    if bias:
        md.append("Bias of the compliance collapse criterion against the loss of equilibrium "
                  f"(same {deeve_size:g} km mesh): "
                  + ", ".join(f"factor {f:g}: {100 * b:+.3f} %" for f, b in sorted(bias.items()))
                  + " (a bias below half the bracket counts at that resolution). The bias depends on "
          "the mesh: with a sharper divergence on finer meshes a factor may not trigger at "
          "all on one mesh and stop early on another. The default factor 25 declares collapse "
          "before equilibrium is lost; the "
                  "`Accuracy/Distance tolerance (%)` rule raises the factor when this bias "
                  "would exceed its share of the tolerance (section 4).\n")
    return "\n".join(md)
