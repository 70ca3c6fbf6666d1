"""Section 4 of the study: the error model behind `Accuracy/Distance tolerance (%)`.

Fits, from the DEEVE collapse rows of section 1 (exact answer known):
  error     e_k(N) = C_k N^-p_k       N = body length along x / element size
  size      DOFs_k = a_k (V/h^3)^q_k
  time      wall_k ~ t_k DOFs^s_k     (CG+GAMG; only the ratio between degrees is used)
and takes the collapse criterion's bias per compliance factor from section 2. Writes the
constants as the C++ lines of app/accuracy_target.cc (printed, and in
<work>/accuracy-constants.json), says whether they differ from the compiled-in ones, and
tabulates what the rule chooses for 1 %, 0.1 % and 0.01 %, for the DEEVE and for Phobos.
The rule itself lives in app/accuracy_target.cc; choose() below mirrors it for this table.
"""
import json
import math
import os
import re

import common
import references

SECTION = "accuracy-model"
SOURCE = os.path.join(common.REPO, "app", "accuracy_target.cc")
DISCRETISATION_SHARE, CRITERION_SHARE, BRACKET_SHARE = 0.5, 0.25, 0.25
EXTRAPOLATION = 2.0
LOSS_OF_EQUILIBRIUM_FACTOR = 1e6
PHOBOS_LENGTH_KM = 26.6     # extent along x of the principal-axis shape model (mesh report)
PHOBOS_VOLUME_KM3 = 5750.0


def least_squares(x, y):
    """Slope and intercept of y = b + m x."""
    n = len(x)
    mx, my = sum(x) / n, sum(y) / n
    sxx = sum((a - mx) ** 2 for a in x)
    if sxx == 0:
        return None
    m = sum((a - mx) * (b - my) for a, b in zip(x, y)) / sxx
    return m, my - m * mx


def fe_limit(rows):
    """The FE collapse distance the DEEVE series converges to: the midpoint of the finest P2
    run (P1 and P2 approach the same value, ~0.04 % beyond Holsapple's d_disrupt). Returns
    (distance [R_M], its element size [km]) or (None, None)."""
    p2 = [r for r in rows if r.get("status") == "ok" and r["degree"] == 2]
    if not p2:
        return None, None
    finest = min(p2, key=lambda r: (r["element_size_km"], r["solver"] != "cg-gamg"))
    return finest["d_collapse_mid_RM"], finest["element_size_km"]


def fit_degree(rows, degree, d_fe, reference_size):
    """Discretisation error model of one degree: errors relative to the FE limit d_fe. Errors
    below the resolution of the collapse bracket count at that resolution (they bound the fit,
    not set it); an order outside [0.5, 4] (noise at the floor) is replaced by p = degree with
    C the envelope of the points, which over- rather than under-states the error."""
    good = [r for r in rows if r.get("status") == "ok" and r["degree"] == degree]
    # One error per mesh (both solvers give the same answer to the solver tolerance).
    per_size = {}
    for r in good:
        if r["solver"] == "cg-gamg" or r["size_km"] not in per_size:
            per_size[r["size_km"]] = r
    floor = 0.5 * references.REFERENCE_COLLAPSE_TOLERANCE / d_fe  # half the bracket
    pts = [(references.DEEVE_LENGTH_KM / r["element_size_km"],
            max(abs(r["d_collapse_mid_RM"] / d_fe - 1), floor))
           for r in per_size.values()
           if not (degree == 2 and r["element_size_km"] == reference_size)]
    all_n = [references.DEEVE_LENGTH_KM / r["element_size_km"] for r in per_size.values()]
    if not pts:
        return None
    fit = least_squares([math.log(n) for n, _ in pts], [math.log(e) for _, e in pts]) \
        if len(pts) >= 2 else None
    if fit and 0.5 <= -fit[0] <= 4.0:
        order, coefficient, how = -fit[0], math.exp(fit[1]), "least squares"
    else:
        order = float(degree)
        coefficient = max(e * n ** order for n, e in pts)
        how = f"envelope with p = {degree} (no usable slope)"
    model = {"degree": degree, "error_coefficient": coefficient, "error_order": order,
             "coarsest_across": min(all_n), "finest_across": max(all_n),
             "points": sorted(pts), "fit": how, "floor": floor}
    dofs = [(references.DEEVE_VOLUME_KM3 / r["element_size_km"] ** 3, r["n_dofs"]) for r in good]
    q, log_a = least_squares([math.log(v) for v, _ in dofs], [math.log(d) for _, d in dofs])
    model.update({"dofs_coefficient": math.exp(log_a), "dofs_exponent": q})
    timed = [(r["n_dofs"], r["wall_s"]) for r in good if r["solver"] == "cg-gamg"]
    fit = least_squares([math.log(d) for d, _ in timed], [math.log(t) for _, t in timed]) \
        if len(timed) >= 2 else None
    if fit and 0.5 <= fit[0] <= 2.5:
        model.update({"time_exponent": fit[0], "time_coefficient": math.exp(fit[1])})
    else:
        # Too few or too small runs to show a trend (start-up dominates): time ~ DOFs.
        ratios = sorted(t / d for d, t in timed) or [1.0]
        model.update({"time_exponent": 1.0, "time_coefficient": ratios[len(ratios) // 2]})
    return model


def cxx_lines(models, bias, shape_factor):
    lines = ["    // bench/run-all constants begin"]
    for m in models:
        lines.append(f"    {{{m['degree']}, {m['error_coefficient']:.4g}, {m['error_order']:.3g}, "
                     f"{m['dofs_coefficient']:.4g}, {m['dofs_exponent']:.3g}, "
                     f"{m['time_exponent']:.3g}, {m['time_coefficient']:.3g}, "
                     f"{m['coarsest_across']:.4g}, {m['finest_across']:.4g}}},")
    lines.append("    // bench/run-all constants end")
    bias_lines = ["    // bench/run-all bias begin"]
    for factor, b in sorted(bias.items()):
        bias_lines.append(f"    {{{factor:g}, {max(b, 0.0):.3g}}},")
    bias_lines.append("    // bench/run-all bias end")
    bias_lines += ["    // bench/run-all shape factor begin", f"    {shape_factor:.3g}",
                   "    // bench/run-all shape factor end"]
    return lines, bias_lines


def compiled_constants():
    """The constants app/accuracy_target.cc holds now: (models, bias, real-shape factor)."""
    try:
        with open(SOURCE) as f:
            text = f.read()
    except OSError:
        return [], {}, 1.0
    block = re.search(r"constants begin(.*?)// bench/run-all constants end", text, re.S)
    models = []
    for line in (block.group(1) if block else "").splitlines():
        nums = re.findall(r"[-+0-9.eE]+", line.split("//")[0])
        if len(nums) == 9:
            v = [float(x) for x in nums]
            models.append({"degree": int(v[0]), "error_coefficient": v[1], "error_order": v[2],
                           "dofs_coefficient": v[3], "dofs_exponent": v[4],
                           "time_exponent": v[5], "time_coefficient": v[6],
                           "coarsest_across": v[7], "finest_across": v[8]})
    block = re.search(r"bias begin(.*?)// bench/run-all bias end", text, re.S)
    bias = {}
    for line in (block.group(1) if block else "").splitlines():
        nums = re.findall(r"[-+0-9.eE]+", line.split("//")[0])
        if len(nums) == 2:
            bias[float(nums[0])] = float(nums[1])
    block = re.search(r"shape factor begin(.*?)// bench/run-all shape factor end", text, re.S)
    nums = re.findall(r"[-+0-9.eE]+", block.group(1)) if block else []
    return models, bias, float(nums[0]) if nums else 1.0


def choose(models, bias, tolerance, length_km, volume_km3, compliance=25.0, bracket=1e-3,
           end_distance=1.5, shape_factor=1.0, analytic=True):
    """The rule of app/accuracy_target.cc (mirrored for the table): dict or the reason."""
    budget = DISCRETISATION_SHARE * tolerance
    best = None
    # A shape file gets P2 only: the real-shape factor is measured for P2 (section 3).
    if not analytic:
        models = [m for m in models if m["degree"] == 2]
    for m in models:
        needed = (shape_factor * m["error_coefficient"] / budget) ** (1 / m["error_order"])
        n = max(needed, m["coarsest_across"])
        if n > EXTRAPOLATION * m["finest_across"]:
            continue
        h = length_km / n
        dofs = m["dofs_coefficient"] * (volume_km3 / h ** 3) ** m["dofs_exponent"]
        time = m["time_coefficient"] * dofs ** m["time_exponent"]
        if best is None or time < best["time"]:
            best = {"degree": m["degree"], "across": n, "h_km": h, "dofs": dofs, "time": time,
                    "error": shape_factor * m["error_coefficient"] * n ** -m["error_order"]}
    if best is None:
        reach = min(2 * shape_factor * m["error_coefficient"]
                    * (EXTRAPOLATION * m["finest_across"])
                    ** -m["error_order"] for m in models) if models else None
        return {"unreachable": reach}
    factor, b = compliance, _bias(bias, compliance)
    if b > CRITERION_SHARE * tolerance:
        factor, b = LOSS_OF_EQUILIBRIUM_FACTOR, 0.0
        for f, fb in sorted(bias.items()):
            if f > compliance and fb <= CRITERION_SHARE * tolerance:
                factor, b = f, fb
                break
    best.update({"compliance": factor, "bias": b,
                 "bracket": min(bracket, BRACKET_SHARE * tolerance * end_distance)})
    return best


def _bias(bias, factor):
    if factor >= LOSS_OF_EQUILIBRIUM_FACTOR:
        return 0.0
    value = math.inf
    for f, b in sorted(bias.items()):
        if f <= factor:
            value = b
    return value


def differs(a, b, rel=0.1):
    return abs(a - b) > rel * max(abs(a), abs(b), 1e-30)


def run(ctx, shared):
    deeve = shared.get("deeve", [])
    d_fe, reference_size = fe_limit(deeve)
    models = [m for m in (fit_degree(deeve, k, d_fe, reference_size) for k in (1, 2)) if m] \
        if d_fe else []
    measured_bias = shared.get("compliance_bias", {})
    compiled_models, compiled_bias, compiled_shape = compiled_constants()
    # A term the study could not measure keeps its compiled-in value.
    for m in compiled_models:
        if not any(f["degree"] == m["degree"] for f in models):
            models.append(dict(m, kept=True))
    models.sort(key=lambda m: m["degree"])
    bias = {f: max(b, 0.0) for f, b in measured_bias.items()} or dict(compiled_bias)
    # Real-shape factor: section 3's Richardson error of d_collapse at its reference size over
    # what the DEEVE model predicts there for P2 (never below 1: the DEEVE is the easy case).
    phobos = shared.get("phobos", {}).get("richardson", {})
    collapse = phobos.get("d_collapse_mid_RM") if phobos else None
    p2 = next((m for m in models if m["degree"] == 2), None)
    shape_factor, shape_note = compiled_shape, "compiled-in (section 3 gave no estimate)"
    if p2 and collapse and collapse.get("default_error") is not None:
        n = PHOBOS_LENGTH_KM / collapse["reference_size_km"]
        predicted = p2["error_coefficient"] * n ** -p2["error_order"]
        # Without a Richardson estimate the spread of the meshes stands in for the error (an
        # overstatement when the values oscillate, which is the safe side here).
        kind = "Richardson error" if collapse.get("converged") is not None else "mesh spread"
        shape_factor = max(1.0, collapse["default_error"] / predicted)
        shape_note = (f"{kind} of d_collapse {common.pct(collapse['default_error'])} at "
                      f"{collapse['reference_size_km']:g} km over the DEEVE model's "
                      f"{common.pct(predicted)} there")
    lines, bias_lines = cxx_lines(models, bias, shape_factor)
    constants = {"models": models, "compliance_bias": {str(k): v for k, v in bias.items()},
                 "real_shape_error_factor": shape_factor,
                 "cxx": lines + bias_lines, "quick": ctx.quick}
    path = os.path.join(ctx.work, "accuracy-constants.json")
    with open(path, "w") as f:
        json.dump(constants, f, indent=1)

    stale = []
    for m in models:
        old = next((c for c in compiled_models if c["degree"] == m["degree"]), None)
        if old is None or any(differs(m[k], old[k]) for k in
                              ("error_coefficient", "error_order", "finest_across")):
            stale.append(f"P{m['degree']}")
    for f, b in bias.items():
        if f not in compiled_bias or differs(b, compiled_bias[f], 0.25):
            stale.append(f"bias({f:g})")
    if differs(shape_factor, compiled_shape, 0.25):
        stale.append("real-shape factor")
    ctx.log("Distance-tolerance constants for app/accuracy_target.cc (also in " + path + "):")
    for line in lines + bias_lines:
        ctx.log(line)
    if stale:
        ctx.log("  -> differ from the compiled-in constants (" + ", ".join(stale)
                + "): paste them into app/accuracy_target.cc"
                + (" (quick mode: do not, these come from tiny meshes)" if ctx.quick else ""))
    else:
        ctx.log("  -> the compiled-in constants agree with this study (within 10 %)")

    table_rows = []
    for m in models:
        table_rows.append([f"P{m['degree']}", f"{m['error_coefficient']:.4g}",
                           f"{m['error_order']:.3g}", f"{m['dofs_coefficient']:.4g}",
                           f"{m['dofs_exponent']:.3g}", f"{m['time_exponent']:.3g}",
                           f"{m['coarsest_across']:.4g} – {EXTRAPOLATION * m['finest_across']:.4g}",
                           "compiled-in (no usable fit in this study)" if m.get("kept") else
                           m["fit"] + "; " + ", ".join(f"N={n:.3g}: {100 * e:.2g} %"
                                                       for n, e in m["points"])])
    choice_rows = []
    for body, length, volume, factor in (
            ("DEEVE", references.DEEVE_LENGTH_KM, references.DEEVE_VOLUME_KM3, 1.0),
            ("Phobos", PHOBOS_LENGTH_KM, PHOBOS_VOLUME_KM3, shape_factor)):
        for tolerance in (1e-2, 1e-3, 1e-4):
            c = choose(models, bias, tolerance, length, volume, shape_factor=factor,
                       analytic=body == "DEEVE")
            if "unreachable" in c:
                reach = c["unreachable"]
                choice_rows.append([body, common.pct(tolerance), "error: out of reach "
                                    + (f"(smallest reachable {common.pct(reach, 2)})"
                                       if reach else ""), "", "", "", ""])
            else:
                choice_rows.append([body, common.pct(tolerance), f"P{c['degree']}",
                                    f"{c['h_km']:.3g} km ({c['across']:.3g} across)",
                                    f"{c['dofs']:.2g}", f"{100 * c['error']:.2g} %",
                                    f"{c['compliance']:g} / {c['bracket']:.2g} R_M"])
    onset = phobos.get("d_onset_RM") if phobos else None
    check = []
    def estimate(a):
        if a["converged"] is not None:
            return f"Richardson error estimate {common.pct(a['default_error'])}"
        return f"spread {common.pct(a['default_error'])} (no Richardson estimate: {a['why']})"

    if p2 and collapse:
        size = collapse["reference_size_km"]
        n = PHOBOS_LENGTH_KM / size
        check.append(f"Check on the real shape: at {size:g} km (N = {n:.3g}) the model predicts "
                     f"{100 * p2['error_coefficient'] * n ** -p2['error_order']:.2g} % for P2; "
                     f"section 3 gives for d_collapse a {estimate(collapse)}"
                     + (f", for d_onset a {estimate(onset)}" if onset else "") + ".")
    md = ["## 4. The `Accuracy/Distance tolerance (%)` model\n",
          "`roche run` (and `roche solve`, which builds the same model) with "
          "`Accuracy/Distance tolerance (%) = τ` (default 0 = off) chooses the "
          "settings from this study (app/accuracy_target.cc, constants below). The tolerance is "
          "split: τ/2 for the discretisation, τ/4 for the collapse criterion, τ/4 for the "
          "collapse bracket.\n",
          "1. Discretisation: for each degree the coarsest mesh with S C_k N^-p_k ≤ τ/2, N = "
          "body length along x / element size, S = 1 for an ellipsoid or sphere and the "
          "real-shape factor below for a shape file, but not coarser than the coarsest mesh of the study "
          "and not finer than twice its finest (beyond that the fit is not trusted: the "
          "tolerance is refused with one line naming the parameter and the smallest reachable "
          "tolerance). Of the degrees that qualify, the one with the smaller predicted wall "
          "time (from the predicted DOFs); a shape file gets P2, the degree the real-shape "
          "factor was measured with (P1 also locks under isochoric plastic flow, "
          "docs/solver.md §8).\n",
          "2. Collapse criterion: `Orbit/Compliance divergence factor` is kept if its measured "
          "bias (section 2) is ≤ τ/4, else raised to the smallest studied factor that is, else "
          "to 1e6 (collapse only where equilibrium is lost; slower near collapse).\n",
          "3. Bracket: `Orbit/Collapse tolerance (primary radii)` ≤ τ/4 × `Orbit/End distance`.\n",
          "The choice is printed as one line and stored under `accuracy_target` in "
          "summary.json. The model is fitted on the collapse distance of the cohesionless "
          "DEEVE: the discretisation error is measured against the FE limit the series "
          "converges to, taken as the finest P2 run"
          + (f" (d = {d_fe:.5f} R_M at {reference_size:g} km)" if d_fe else "")
          + ", not against d_disrupt, because both degrees converge to a value "
          "~0.04 % beyond Holsapple's (section 1b), an offset the mesh does not change (an "
          "admissible average stress is necessary for equilibrium, not sufficient, so the FE "
          "body may fail slightly before the average reaches the cone). Errors below half the collapse bracket count at that resolution. "
          "d_onset converges more slowly (sections 1b, 3) and is not covered by the model.\n",
          common.table(["degree", "C", "p", "a (DOFs)", "q (DOFs)", "s (time ∝ DOFs^s)",
                        "N range", "fitted on (N: error)"], table_rows),
          f"Real-shape factor (multiplies the error model for shapes read from a file): "
          f"{shape_factor:.3g} — {shape_note}.\n",
          "Collapse-criterion bias used: "
          + (", ".join(f"factor {f:g}: {100 * b:.3g} %" for f, b in sorted(bias.items()))
             or "none measured") + ".\n",
          "What the rule chooses (mirrored here from app/accuracy_target.cc with the constants "
          "above; compliance factor / collapse tolerance for a run ending at 1.5 R_M):\n",
          common.table(["body", "tolerance", "degree", "element size", "DOFs",
                        "predicted discretisation error", "compliance factor / bracket"],
                       choice_rows)]
    md += [" ".join(check) + "\n" if check else "",
           "The constants as they go into `app/accuracy_target.cc` (bench/run-all prints them "
           "and writes `accuracy-constants.json` in its work folder; "
           + ("they **differ** from the compiled-in ones: " + ", ".join(stale)
              if stale else "the compiled-in ones agree within 10 %") + "):\n",
           "```\n" + "\n".join(lines + bias_lines) + "\n```\n"]
    return "\n".join(md)
