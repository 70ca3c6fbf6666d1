"""End-to-end check of `roche material-path` on a case of cases/material-paths/.

usage: check_material_path.py --roche BIN --case FILE.prm --workdir DIR [--set "A/B=v" ...]

Runs the command, then checks material-path.csv against closed forms computed here, independently
of the C++ code (docs/materials.md):
- every column the issue asks for is present: strain, stress, invariants, yield value, region,
  state (accumulated plastic strain and the plastic strain tensor), utilisation;
- I1 and sqrt(J2) are the invariants of the stress columns; the volumetric plastic strain is the
  trace of the plastic strain columns; the accumulated plastic strain never decreases and the
  plastic strain is unchanged by elastic steps;
- elastic rows lie inside the cone with yield value f(sigma) and utilisation
  sqrt(J2)/(k - s I1); plastic rows lie on the cone of k(accumulated plastic strain), f = 0;
- the stress-controlled components hold their target; the final state is the closed form:
  triaxial limit deviator (outer: Mohr-Coulomb compression strength, inner: extension
  strength), hydrostatic tension at the apex mean stress k/(3s) = C cot(phi);
- material-path.png is a PNG.
Tolerances: 1e-8 relative (the CSV carries 10 significant digits).
"""
import argparse
import csv
import math
import os
import re
import shutil
import subprocess
import sys

COLUMNS = ["step", "control_strain_percent", "eps_xx", "eps_yy", "eps_zz", "eps_xy", "eps_xz",
           "eps_yz", "sigma_xx_kPa", "sigma_yy_kPa", "sigma_zz_kPa", "sigma_xy_kPa",
           "sigma_xz_kPa", "sigma_yz_kPa", "I1_kPa", "sqrt_J2_kPa", "yield_value_kPa", "region",
           "accumulated_plastic_strain", "volumetric_plastic_strain", "eps_p_xx", "eps_p_yy",
           "eps_p_zz", "eps_p_xy", "eps_p_xz", "eps_p_yz", "utilisation", "newton_iterations"]
REL = 1e-8


def read_prm(path, overrides):
    """{'Material/Cohesion (kPa)': '0.4', ...} from the `set` lines, then the --set overrides."""
    values, section = {}, []
    with open(path) as f:
        for line in f:
            line = line.split("#", 1)[0].strip()
            if line.startswith("subsection "):
                section.append(line[len("subsection "):].strip())
            elif line == "end":
                section.pop()
            elif line.startswith("set "):
                name, value = line[4:].split("=", 1)
                values["/".join(section + [name.strip()])] = value.strip()
    for o in overrides:
        name, value = o.split("=", 1)
        values[name.strip()] = value.strip()
    return values


def cone(matching, C, phi):
    """(k [kPa], s) of the Drucker-Prager cone f = sqrt(J2) + s I1 - k, tension positive."""
    sp = math.sin(phi)
    if matching == "outer":
        den = math.sqrt(3) * (3 - sp)
    elif matching == "inner":
        den = math.sqrt(3) * (3 + sp)
    else:
        raise SystemExit(f"check_material_path.py: matching {matching} not covered")
    return 6 * C * math.cos(phi) / den, 2 * sp / den


def sqrt_j2(r):
    sxx, syy, szz = r["sigma_xx_kPa"], r["sigma_yy_kPa"], r["sigma_zz_kPa"]
    sxy, sxz, syz = r["sigma_xy_kPa"], r["sigma_xz_kPa"], r["sigma_yz_kPa"]
    return math.sqrt(((sxx - syy) ** 2 + (syy - szz) ** 2 + (szz - sxx) ** 2) / 6
                     + sxy ** 2 + sxz ** 2 + syz ** 2)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--roche", required=True)
    ap.add_argument("--case", required=True)
    ap.add_argument("--workdir", required=True)
    ap.add_argument("--set", action="append", default=[])
    a = ap.parse_args()
    shutil.rmtree(a.workdir, ignore_errors=True)
    os.makedirs(a.workdir)
    cmd = [a.roche, "material-path", "--output", a.workdir]
    for s in a.set:
        cmd += ["--set", s]
    run = subprocess.run(cmd + [a.case], capture_output=True, text=True, timeout=600)
    print("$ " + " ".join(cmd + [a.case]) + "\n" + run.stdout + run.stderr)
    if run.returncode != 0:
        sys.exit(f"FAIL: exit {run.returncode}")

    prm = read_prm(a.case, a.set)
    get = lambda name, default: prm.get(name, default)  # noqa: E731
    C0 = float(get("Material/Cohesion (kPa)", "0"))
    phi = math.radians(float(get("Material/Friction angle (deg)", "35")))
    matching = get("Material/Drucker-Prager matching", "outer")
    softening = get("Material/Cohesion softening", "false") == "true"
    C_res = float(get("Material/Residual cohesion (kPa)", "0"))
    e_soft = float(get("Material/Softening plastic strain", "0.01"))
    kind = get("Path/Kind", "triaxial compression")
    p0 = float(get("Path/Confining stress (kPa)", "10"))
    k0, s = cone(matching, C0, phi)

    def k_at(e):  # k [kPa] at accumulated plastic strain e (linear cohesion softening)
        if not softening:
            return k0
        C = C_res if e >= e_soft else C0 - (C0 - C_res) * e / e_soft
        return cone(matching, C, phi)[0]

    with open(os.path.join(a.workdir, "material-path.csv"), newline="") as f:
        reader = csv.DictReader(f)
        header = reader.fieldnames
        rows = [{key: (v if key == "region" else float(v)) for key, v in r.items()}
                for r in reader]
    failures = []

    def check(ok, what):
        if not ok:
            failures.append(what)

    check(header == COLUMNS, f"CSV columns {header}")
    steps = int(get("Path/Number of steps", "100"))
    check(len(rows) == steps + 1, f"{len(rows)} rows for {steps} steps")
    worst = {"invariants": 0.0, "on cone": 0.0, "held stress": 0.0}
    plastic_rows = 0
    for i, r in enumerate(rows):
        scale = max(abs(r[c]) for c in COLUMNS[8:14]) + k0
        i1 = r["sigma_xx_kPa"] + r["sigma_yy_kPa"] + r["sigma_zz_kPa"]
        q = sqrt_j2(r)
        worst["invariants"] = max(worst["invariants"], abs(i1 - r["I1_kPa"]) / scale,
                                  abs(q - r["sqrt_J2_kPa"]) / scale)
        trace_p = r["eps_p_xx"] + r["eps_p_yy"] + r["eps_p_zz"]
        check(abs(trace_p - r["volumetric_plastic_strain"])
              <= REL * (abs(trace_p) + 1e-12) + 1e-15, f"row {i}: volumetric plastic strain")
        check(r["region"] in ("elastic", "cone", "apex", "tension cutoff"), f"row {i}: region")
        if i > 0:
            prev = rows[i - 1]
            check(r["accumulated_plastic_strain"] >= prev["accumulated_plastic_strain"],
                  f"row {i}: accumulated plastic strain decreases")
            if r["region"] == "elastic":
                for c in COLUMNS[20:26] + ["accumulated_plastic_strain"]:
                    check(r[c] == prev[c], f"row {i}: {c} changed in an elastic step")
        k = k_at(r["accumulated_plastic_strain"])
        f_sigma = q + s * i1 - k
        if r["region"] == "elastic":
            check(f_sigma <= REL * (k + abs(i1)), f"row {i}: elastic row outside the cone")
            if i > 0:  # the trial stress is the stress (row 0 is the prestress, reached from 0)
                check(abs(r["yield_value_kPa"] - f_sigma) <= REL * (k + abs(i1)),
                      f"row {i}: yield value {r['yield_value_kPa']} vs f {f_sigma}")
            if k - s * i1 > 0:
                u = q / (k - s * i1)
                check(abs(r["utilisation"] - u) <= REL * (u + 1e-3), f"row {i}: utilisation")
        elif r["region"] in ("cone", "apex"):
            plastic_rows += 1
            worst["on cone"] = max(worst["on cone"], abs(f_sigma) / (k + abs(i1)))
            check(r["yield_value_kPa"] > 0, f"row {i}: plastic row with yield value <= 0")
            check(r["utilisation"] == 1, f"row {i}: utilisation {r['utilisation']} on the cone")
        # Stress-controlled components hold their target.
        held = []
        if kind.startswith("triaxial"):
            held = ["sigma_xx_kPa", "sigma_yy_kPa"]
        elif "shear" in kind:
            held = ["sigma_yy_kPa"]
        for c in held:
            worst["held stress"] = max(worst["held stress"], abs(r[c] + p0) / p0)
    check(worst["invariants"] <= REL, f"invariants off by {worst['invariants']}")
    check(worst["on cone"] <= REL, f"plastic rows off the cone by {worst['on cone']}")
    check(worst["held stress"] <= REL, f"held stress off by {worst['held stress']}")
    check(plastic_rows > 0, "the path never yields")

    last = rows[-1]
    if kind.startswith("triaxial"):
        D = abs(last["sigma_zz_kPa"] - last["sigma_xx_kPa"])
        compression = kind == "triaxial compression"
        # Drucker-Prager limit deviator, and Mohr-Coulomb on the meridian the cone matches.
        D_dp = (k0 + 3 * s * p0) / (1 / math.sqrt(3) + (-s if compression else s))
        sp = math.sin(phi)
        D_mc = 2 * (C0 * math.cos(phi) + p0 * sp) / ((1 - sp) if compression else (1 + sp))
        print(f"[check] limit deviator {D:.10g} kPa, DP closed form {D_dp:.10g} kPa, "
              f"Mohr-Coulomb {D_mc:.10g} kPa")
        check(abs(D - D_dp) <= REL * D_dp, f"limit deviator {D} vs DP {D_dp}")
        if (matching == "outer") == compression:
            check(abs(D - D_mc) <= REL * D_mc, f"limit deviator {D} vs Mohr-Coulomb {D_mc}")
        check(re.search(r"Drucker-Prager closed form", run.stdout) is not None,
              "closed form not printed")
    elif kind == "hydrostatic tension":
        apex = k0 / (3 * s)
        mean = last["I1_kPa"] / 3
        print(f"[check] final mean stress {mean:.10g} kPa, apex k/(3s) {apex:.10g} kPa, "
              f"C cot(phi) {C0 / math.tan(phi):.10g} kPa")
        check(last["region"] == "apex", f"final region {last['region']}")
        check(abs(mean - apex) <= REL * apex + 1e-12, f"mean stress {mean} vs apex {apex}")
        check(abs(apex - C0 / math.tan(phi)) <= 1e-12 * apex, "apex is not C cot(phi)")
        check(last["sqrt_J2_kPa"] <= 1e-12, "deviator at the apex")
    print(f"[check] {len(rows)} rows, {plastic_rows} plastic; worst relative: "
          + ", ".join(f"{key} {v:.3g}" for key, v in worst.items()))

    with open(os.path.join(a.workdir, "material-path.png"), "rb") as f:
        check(f.read(8) == b"\x89PNG\r\n\x1a\n", "material-path.png is not a PNG")
    for failure in failures[:20]:
        print("FAIL: " + failure, file=sys.stderr)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
