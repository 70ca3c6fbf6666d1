"""Section 3 of the study: the real Phobos shape (cases/phobos) under mesh refinement.

d_onset and d_collapse at four element sizes (P2, CG+GAMG, the case's defaults otherwise), a
Richardson extrapolation f(h) = f_inf + C h^p through the finest three (unequal ratios allowed;
4, 2.83 and 2 km alone are not in the asymptotic range of d_collapse) for the
converged value and the observed order p, and the error of the default 2 km resolution against
the extrapolated value. When the differences change sign, no order exists and the spread of the
three values is given as the uncertainty instead.
"""
import math

import common
import references

SECTION = "phobos"
CASE = "cases/phobos/phobos.prm"
# Quick: two sizes only (no extrapolation), each real-shape run costs ~30 s of fixed analysis.
SIZES_KM = {"full": [4.0, 2.83, 2.0, 1.41], "quick": [8.0, 6.0]}
DEFAULT_SIZE_KM = 2.0
COLLAPSE_TOLERANCE = 2.5e-4  # [R_M], resolves the mesh differences (default 1e-3)
RUN_TIMEOUT_S = 1200


def run_size(ctx, size_km):
    def compute(folder):
        r = common.roche_run(ctx, folder, CASE,
                             {"Mesh/Element size (km)": size_km,
                              "Solver/Linear solver": "cg-gamg",
                              "Orbit/Collapse tolerance (primary radii)": COLLAPSE_TOLERANCE},
                             timeout=RUN_TIMEOUT_S)
        s = r.pop("summary")
        r.update({"size_km": size_km, "element_size_km": s["mesh"]["element_size_km"],
                  "n_cells": s["mesh"]["n_cells"], "d_onset_RM": s["d_onset_RM"],
                  "d_yield_RM": s.get("d_yield_RM"), "onset_measure": s.get("onset_measure"),
                  "d_collapse_RM": s["d_collapse_RM"],
                  "d_collapse_mid_RM": common.bracket_mid(s["d_collapse_RM"]),
                  "d_disrupt_RM": s["d_disrupt_RM"], "d_lift_RM": s["d_lift_RM"],
                  "collapse_criterion": s["collapse_criterion"]})
        return r
    r = common.cached(ctx, SECTION, f"phobos-p2-{size_km:g}km", compute,
                      f"Phobos P2 {size_km:g} km CG+GAMG")
    r.setdefault("size_km", size_km)
    return r


def richardson(h, f):
    """Three (h, f) with h decreasing: ((f_inf, p), "") of f = f_inf + C h^p, or (None, why):
    the differences change sign (oscillation), grow (no convergence yet), or p is outside
    (0.1, 8)."""
    (h1, h2, h3), (f1, f2, f3) = h, f
    d12, d23 = f1 - f2, f2 - f3
    if d23 == 0 or d12 / d23 <= 0:
        return None, "the differences between successive meshes change sign"
    ratio = d12 / d23
    r12, r23 = h1 / h2, h2 / h3

    def model_ratio(p):
        return r23 ** p * (r12 ** p - 1) / (r23 ** p - 1)

    lo, hi = 0.1, 8.0
    if ratio < model_ratio(lo):
        return None, "the differences grow under refinement (not in the asymptotic range)"
    if ratio > model_ratio(hi):
        # Converged within the finest step: the finest value, its last change as the error.
        return (f3, math.inf), "converged faster than any order up to 8"
    for _ in range(200):  # model_ratio is increasing in p: bisection
        mid = 0.5 * (lo + hi)
        if model_ratio(mid) < ratio:
            lo = mid
        else:
            hi = mid
    p = 0.5 * (lo + hi)
    c = d23 / (h2 ** p - h3 ** p)
    return (f3 - c * h3 ** p, p), ""


def analyse(rows, name):
    good = sorted((r for r in rows if r.get("status") == "ok" and r.get(name) is not None),
                  key=lambda r: -r["element_size_km"])
    if not good:
        return None
    reference = next((r for r in good if abs(r["size_km"] - DEFAULT_SIZE_KM) < 1e-9), good[-1])
    result = {"values": [r[name] for r in good], "h": [r["element_size_km"] for r in good],
              "reference_size_km": reference["size_km"], "converged": None, "order": None}
    if len(good) < 2:
        return None
    if len(good) < 3:
        result["why"] = "fewer than three sizes converged"
    else:
        fit, why = richardson(result["h"][-3:], result["values"][-3:])
        if fit and math.isinf(fit[1]):
            last_change = abs(result["values"][-1] - result["values"][-2])
            result.update({"converged": fit[0], "order": None, "why": why,
                           "default_error": max(abs(reference[name] - fit[0]), last_change)
                           / fit[0]})
            return result
        if fit:
            result["converged"], result["order"] = fit
            result["default_error"] = abs(reference[name] - fit[0]) / fit[0]
            return result
        result["why"] = why
    values = result["values"]
    result["spread"] = max(values) - min(values)
    result["default_error"] = result["spread"] / reference[name]
    return result


def run(ctx, shared):
    mode = "quick" if ctx.quick else "full"
    rows = [run_size(ctx, s) for s in SIZES_KM[mode]]
    results = {name: analyse(rows, name)
               for name in ("d_onset_RM", "d_yield_RM", "d_collapse_mid_RM")}
    shared["phobos"] = {"rows": rows, "richardson": results}
    table_rows = []
    for r in rows:
        good = r.get("status") == "ok"
        b = r.get("d_collapse_RM") if good else None
        table_rows.append([f"{r['size_km']:g}", r.get("n_cells", ""), r.get("n_dofs", ""),
                           f"{r['wall_s']:.1f}" if good else "",
                           f"{r['peak_memory_mb']:.0f}" if good else "",
                           common.fmt(r.get("d_onset_RM"), 5) if good else "",
                           common.fmt(r.get("d_yield_RM"), 5) if good else "",
                           f"[{b[0]:.5f}, {b[1]:.5f}]" if b else "",
                           "" if good else references.row_status(r)])
    md = ["## 3. Real Phobos shape: convergence under mesh refinement\n",
          f"`{CASE}` (cohesionless, φ = 35°), P2, CG+GAMG, `mpirun -np {ctx.np}`, the case's "
          f"defaults but `Orbit/Collapse tolerance (primary radii) = {COLLAPSE_TOLERANCE}` so "
          "that the bracket resolves the differences between meshes.\n",
          common.table(["element size [km]", "tetrahedra", "DOFs", "wall [s]",
                        "peak memory [MB]", "d_onset [R_M]", "d_yield [R_M]",
                        "d_collapse bracket [R_M]",
                        "note"], table_rows)]
    for name, label in (("d_onset_RM", "d_onset"), ("d_yield_RM", "d_yield"),
                        ("d_collapse_mid_RM", "d_collapse (midpoint)")):
        a = results[name]
        if a is None:
            md.append(f"* {label}: no converged run.")
        elif a["converged"] is None:
            md.append(f"* {label}: no Richardson estimate — {a['why']} (values "
                      + ", ".join(f"{v:.5f}" for v in a["values"])
                      + f" R_M); spread {a['spread']:.5f} R_M, i.e. "
                      f"{common.pct(a['default_error'])} of the {a['reference_size_km']:g} km "
                      "value (an uncertainty indication, not an error estimate).")
        elif a["order"] is None:
            md.append(f"* {label}: {a['why']} (values "
                      + ", ".join(f"{v:.5f}" for v in a["values"])
                      + f" R_M): converged value ≈ {a['converged']:.5f} R_M (the finest); "
                      f"error of the {a['reference_size_km']:g} km run ≤ its last change, "
                      f"{common.pct(a['default_error'])}.")
        else:
            md.append(f"* {label}: Richardson estimate {a['converged']:.5f} R_M, observed "
                      f"order {a['order']:.2f}; error of the {a['reference_size_km']:g} km "
                      f"run {common.pct(a['default_error'])}.")
    md.append("\nThe extrapolation assumes the three meshes are in the asymptotic range; with "
              "one order fitted through exactly three points it has no redundancy, so treat "
              "the error at the default resolution as an estimate, not a bound.\n")
    return "\n".join(md)
