"""End-to-end checks of `roche analytic`, `roche analytic-map` and `roche print-parameters`
against closed forms recomputed here, independently of the C++ code (standard library + numpy).

usage: check_analytic_cli.py --roche BIN --source DIR --workdir DIR CHECK
CHECK: json_values | bounds | no_root | default_output | map_values | map_png |
       print_parameters | error_locations
Exits 1 with one line per failed assertion.
"""
import argparse
import json
import math
import os
import shutil
import struct
import subprocess
import sys

import numpy as np

G = 6.67430e-11
ELLIPSOID = "cases/phobos-ellipsoid/phobos-ellipsoid.prm"
REQUIRED_KEYS = ["d_rrl_RM", "d_rrl_rotating_RM", "d_frl_RM", "d_strip_RM", "d_strip_full_RM",
                 "d_disrupt_RM", "d_bound_average_RM", "d_bound_admissible_RM", "deeve_km", "A",
                 "inputs"]
failures = []


def check(condition, message):
    if not condition:
        failures.append(message)


def close(value, expected, rel, what):
    check(value is not None and abs(value - expected) <= rel * abs(expected),
          f"{what} = {value}, expected {expected:.12g} (relative tolerance {rel:g})")


def roche(options, args, cwd=None, expect_ok=True):
    run = subprocess.run([options.roche] + args, capture_output=True, text=True, timeout=300,
                         cwd=cwd or options.source)
    print("$ roche " + " ".join(args))
    print(run.stdout)
    print(run.stderr, file=sys.stderr)
    if expect_ok and run.returncode != 0:
        failures.append(f"roche {' '.join(args)} exited {run.returncode}: {run.stderr.strip()}")
    return run


def shape_integrals(a, b, c):
    """A_i of the paper (Sect. 2.2) by Gauss-Legendre quadrature after u = t^2/(1-t)^2."""
    alpha, beta = c / a, b / a
    t, w = np.polynomial.legendre.leggauss(400)
    result = []
    for which in range(3):
        total = 0.0
        # Split t in [0, 1) where the integrand varies: near the small axis ratios.
        edges = [0.0] + sorted({x / (1 + x) for x in (alpha, beta, 1.0)}) + [1.0]
        for lo, hi in zip(edges[:-1], edges[1:]):
            s = 0.5 * (hi - lo) * t + 0.5 * (hi + lo)
            u = (s / (1 - s)) ** 2
            du = 2 * s / (1 - s) ** 3
            p = [u + 1, u + beta ** 2, u + alpha ** 2]
            f = 1 / (np.sqrt(p[0] * p[1] * p[2]) * p[which])
            total += 0.5 * (hi - lo) * np.sum(w * f * du)
        result.append(alpha * beta * total)
    return result


def bisect(f, lo, hi):
    flo = f(lo)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if (f(mid) > 0) == (flo > 0):
            lo, flo = mid, f(mid)
        else:
            hi = mid
    return 0.5 * (lo + hi)


def independent_limits(GM, R, rho2, a, b, c, C, phi_deg):
    """Every distance of analytic.json [R1], from the paper's equations."""
    rho1 = 3 * GM / (4 * math.pi * G * R ** 3)
    M1, M2 = GM / G, 4 / 3 * math.pi * a * b * c * rho2
    alpha, beta = c / a, b / a
    out = {"d_rrl_RM": (2 * rho1 / rho2) ** (1 / 3), "d_rrl_rotating_RM": (3 * rho1 / rho2) ** (1 / 3),
           "d_frl_RM": 2.455 * (rho1 / rho2) ** (1 / 3)}
    out["d_strip_RM"] = (10 / (alpha * beta * (16 - 3 * alpha ** 2 - 3 * beta ** 2))) ** (1 / 3) \
        * out["d_rrl_rotating_RM"]
    A_, B_, C_ = M2 * (b * b + c * c) / 5, M2 * (a * a + c * c) / 5, M2 * (a * a + b * b) / 5

    def net(d):  # paper Eq. 12
        return (-G * M2 / a ** 2 - 1.5 * G / a ** 4 * (B_ + C_ - 2 * A_) + G * M1 / (d - a) ** 2
                - G * M1 / d ** 2 + G * (M1 + M2) * a / d ** 3)
    d0 = out["d_strip_RM"] * R
    out["d_strip_full_RM"] = bisect(net, 0.8 * d0, 1.2 * d0) / R
    A = shape_integrals(a, b, c)
    out["A"] = A
    phi = math.radians(phi_deg)
    k = 6 * C * math.cos(phi) / (math.sqrt(3) * (3 - math.sin(phi)))
    s = 2 * math.sin(phi) / (math.sqrt(3) * (3 - math.sin(phi)))

    def excess(d, scale=1.0):  # Holsapple (2008) Eq. 13 as in the paper, then Drucker-Prager
        w2, tide, self = G * (M1 + M2) / d ** 3, GM / d ** 3, 2 * math.pi * rho2 ** 2 * G
        sx = (rho2 * w2 - self * A[0] + 2 * rho2 * tide) * a * a / 5
        sy = (rho2 * w2 - self * A[1] - rho2 * tide) * b * b / 5
        sz = (-self * A[2] - rho2 * tide) * c * c / 5
        J2 = ((sx - sy) ** 2 + (sy - sz) ** 2 + (sz - sx) ** 2) / 6
        # scale 5/2: the centre of the admissible field (5/2) sigma_bar (1 - sum x_i^2/a_i^2)
        return scale * (math.sqrt(J2) + s * (sx + sy + sz)) - k
    # Dense scan inward from 100 R1 (the excess is convex in d^-3: one sign change at most).
    ds = np.geomspace(100 * R, R + a, 4000)
    for key, scale in (("d_disrupt_RM", 1.0), ("d_bound_admissible_RM", 2.5)):
        out[key] = None
        f = lambda d: excess(d, scale)  # noqa: E731
        for hi, lo in zip(ds[:-1], ds[1:]):
            if f(hi) < 0 <= f(lo):
                out[key] = bisect(f, lo, hi) / R
                break
    return out


def check_json_values(options):
    out = os.path.join(options.workdir, "ellipsoid")
    roche(options, ["analytic", "--output", out, ELLIPSOID])
    data = json.load(open(os.path.join(out, "analytic.json")))
    for key in REQUIRED_KEYS:
        check(key in data, f"analytic.json lacks the key {key}")
    expected = independent_limits(4.282837e13, 3389.5e3, 1861, 12.95e3, 11.30e3, 9.16e3, 0.0, 35)
    for key in ["d_rrl_RM", "d_rrl_rotating_RM", "d_frl_RM", "d_strip_RM", "d_strip_full_RM",
                "d_disrupt_RM"]:
        close(data.get(key), expected[key], 1e-8, key)  # JSON holds 10 significant digits
    for i in range(3):
        close(data["A"][i], expected["A"][i], 1e-9, f"A[{i}]")
    close(sum(data["A"]), 2.0, 1e-9, "A_x + A_y + A_z")
    check(data.get("deeve_km") == [12.95, 11.3, 9.16], f"deeve_km = {data.get('deeve_km')}")
    check(abs(data["d_strip_RM"] - 2.03) <= 0.01, f"d_strip = {data['d_strip_RM']}, paper 2.03")
    inputs = data.get("inputs", {})
    for key, value in [("density_kg_m3", 1861), ("cohesion_kPa", 0), ("friction_angle_deg", 35),
                       ("primary_radius_km", 3389.5), ("primary_GM_m3_s2", 4.282837e13)]:
        check(inputs.get(key) == value, f"inputs.{key} = {inputs.get(key)}, expected {value}")
    # Another body through --set: 0.4 kPa, 30 deg, a (20, 12, 8) km ellipsoid at 2000 kg/m^3.
    out = os.path.join(options.workdir, "other")
    roche(options, ["analytic", "--output", out, "--set", "Material/Cohesion (kPa)=0.4",
                    "--set", "Material/Friction angle (deg)=30", "--set",
                    "Body/Semiaxes (km)=20, 12, 8", "--set", "Body/Density (kg m-3)=2000",
                    ELLIPSOID])
    data = json.load(open(os.path.join(out, "analytic.json")))
    expected = independent_limits(4.282837e13, 3389.5e3, 2000, 20e3, 12e3, 8e3, 400.0, 30)
    for key in ["d_rrl_RM", "d_strip_RM", "d_strip_full_RM", "d_disrupt_RM"]:
        close(data.get(key), expected[key], 1e-8, "(20, 12, 8) km: " + key)


def check_bounds(options):
    # The limit-analysis bracket of the ellipsoid (docs/theory.md#admissible-field-bound): both
    # keys, d_bound_average = d_disrupt, d_bound_admissible against the paper's stresses scaled
    # by 5/2 (1e-8), the two equal without cohesion and ordered with it, and C_crit of the
    # admissible field = 5/2 of Holsapple's at every Orbit distance.
    previous = None
    for C in (0.0, 0.4, 4.0, 40.0):
        out = os.path.join(options.workdir, f"C{C:g}")
        run = roche(options, ["analytic", "--output", out, "--set",
                              f"Material/Cohesion (kPa)={C:g}", ELLIPSOID])
        data = json.load(open(os.path.join(out, "analytic.json")))
        for key in ("d_bound_average_RM", "d_bound_admissible_RM"):
            check(isinstance(data.get(key), float), f"C = {C:g} kPa: analytic.json {key} = "
                  f"{data.get(key)}")
            check(key.replace("_RM", "") in run.stdout, f"the table does not print {key}")
        if not all(isinstance(data.get(k), float)
                   for k in ("d_bound_average_RM", "d_bound_admissible_RM")):
            continue
        lower, upper = data["d_bound_average_RM"], data["d_bound_admissible_RM"]
        check(lower == data["d_disrupt_RM"], f"C = {C:g}: d_bound_average != d_disrupt")
        expected = independent_limits(4.282837e13, 3389.5e3, 1861, 12.95e3, 11.30e3, 9.16e3,
                                      C * 1e3, 35)
        close(upper, expected["d_bound_admissible_RM"], 1e-8, f"C = {C:g} kPa: d_bound_admissible")
        if C == 0:
            close(upper, lower, 1e-10, "C = 0: d_bound_admissible vs d_bound_average")
        else:
            check(lower < upper, f"C = {C:g} kPa: bounds not ordered: {lower} >= {upper}")
        if previous:
            check(upper < previous, f"C = {C:g} kPa: d_bound_admissible does not fall with C")
        previous = upper
        for row in data["critical_cohesion"]:
            close(row["C_crit_admissible_kPa"], 2.5 * row["C_crit_kPa"], 1e-9,
                  f"C_crit_admissible at {row['d_RM']} R_M")


def check_no_root(options):
    out = os.path.join(options.workdir, "strong")
    run = roche(options, ["analytic", "--output", out, "--set", "Material/Cohesion (kPa)=1e5",
                          ELLIPSOID])
    data = json.load(open(os.path.join(out, "analytic.json")))
    check("d_disrupt_RM" in data and data["d_disrupt_RM"] is None,
          f"100 MPa of cohesion: d_disrupt_RM = {data.get('d_disrupt_RM')}, expected null")
    check("no root in range" in data.get("d_disrupt_status", ""), "status does not say 'no root'")
    check("no root in range" in run.stdout and "searched d =" in run.stdout,
          "the table does not say that d_disrupt has no root in the searched range")


def check_default_output(options):
    cwd = os.path.join(options.workdir, "cwd")
    os.makedirs(cwd, exist_ok=True)
    case = os.path.join(options.source, ELLIPSOID)
    roche(options, ["analytic", case], cwd=cwd)
    check(os.path.isfile(os.path.join(cwd, "results", "phobos-ellipsoid", "analytic.json")),
          "no --output: results/<Output/Case name>/analytic.json not written")
    # Without Output/Case name the case name is the file's stem.
    text = open(case).read()
    text = text[:text.index("subsection Output")]
    with open(os.path.join(cwd, "my-body.prm"), "w") as f:
        f.write(text)
    roche(options, ["analytic", "my-body.prm"], cwd=cwd)
    check(os.path.isfile(os.path.join(cwd, "results", "my-body", "analytic.json")),
          "no --output, no Case name: results/<file stem>/analytic.json not written")


def check_map_values(options):
    # The time (< 5 s required) is printed by the command and measured outside the test suite
    # (bench/README.md); here only the values are checked.
    out = os.path.join(options.workdir, "map")
    roche(options, ["analytic-map", "--output", out, "--set", "Output/Plots=false", ELLIPSOID])
    rows = open(os.path.join(out, "analytic-map.csv")).read().splitlines()
    check(len(rows) == 200 * 200 + 1, f"analytic-map.csv has {len(rows) - 1} rows, not 40000")
    header = rows[0].split(",")
    R = 3389.5e3
    volume_radius = (12.95e3 * 11.30e3 * 9.16e3) ** (1 / 3)
    for line in rows[1::997]:  # every 997th shape against the closed form
        row = dict(zip(header, line.split(",")))
        # The grid is 1 + i/199; the CSV holds 6 decimals: recover the exact grid value.
        p, q = (1 + round((float(row[k]) - 1) * 199) / 199 for k in ("a_over_b", "b_over_c"))
        a = volume_radius * (p * p * q) ** (1 / 3)
        expected = independent_limits(4.282837e13, R, 1861, a, a / p, a / p / q, 0.0, 35)
        close(float(row["d_strip_RM"]), expected["d_strip_RM"], 1e-7, f"d_strip at {p}, {q}")
        close(float(row["d_disrupt_RM"]), expected["d_disrupt_RM"], 1e-7, f"d_disrupt at {p}, {q}")


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n":
        return None
    return struct.unpack(">II", head[16:24])


def check_map_png(options):
    out = os.path.join(options.workdir, "map-png")
    roche(options, ["analytic-map", "--points", "60", "--output", out, ELLIPSOID])
    for name in ["analytic-map-strip.png", "analytic-map-strip-minus-disrupt.png"]:
        path = os.path.join(out, name)
        size = png_size(path) if os.path.isfile(path) else None
        check(size is not None and size[0] >= 600 and size[1] >= 600,
              f"{name}: not a PNG of at least 600 x 600 pixels ({size})")


def check_print_parameters(options):
    run = roche(options, ["print-parameters", "analytic"])
    lines = run.stdout.splitlines()
    sets = [i for i, line in enumerate(lines) if line.strip().startswith("set ")]
    check(len(sets) > 40, f"only {len(sets)} parameters listed")
    for i in sets:
        comments = []
        j = i - 1
        while j >= 0 and lines[j].strip().startswith("#"):
            comments.insert(0, lines[j].strip())
            j -= 1
        text = " ".join(comments)
        check("# Allowed:" in text, f"no allowed values above '{lines[i].strip()}'")
        check(len(text) > len("# Allowed: ") + 20, f"no documentation above '{lines[i].strip()}'")
    check(any("set Cohesion (kPa)" in line and "= 0" in line for line in lines),
          "Cohesion (kPa) default 0 not listed")
    check(any("0 <= v <= 90" in line for line in lines), "friction angle range not listed")
    # The listing is a valid parameter file of the defaults.
    listing = os.path.join(options.workdir, "defaults.prm")
    with open(listing, "w") as f:
        f.write(run.stdout)
    roche(options, ["analytic", "--output", os.path.join(options.workdir, "defaults"), listing])


def check_error_locations(options):
    def error(args, *needles):
        run = roche(options, args, expect_ok=False)
        lines = [line for line in run.stderr.splitlines() if line.strip()]
        check(run.returncode != 0, f"roche {' '.join(args)}: exit 0 on bad input")
        check(len(lines) == 1, f"roche {' '.join(args)}: {len(lines)} error lines, expected 1")
        for needle in needles:
            check(lines and needle in lines[0], f"error {lines[:1]} does not contain {needle!r}")
    source = open(os.path.join(options.source, ELLIPSOID)).read().splitlines()
    out = ["--output", os.path.join(options.workdir, "errors")]

    def bad_file(name, old, new):
        path = os.path.join(options.workdir, name)
        lines = [line.replace(old, new) if old in line else line for line in source]
        number = next(i + 1 for i, line in enumerate(source) if old in line)
        with open(path, "w") as f:
            f.write("\n".join(lines) + "\n")
        return path, number
    path, n = bad_file("negative.prm", "Density (kg m-3) = 1861", "Density (kg m-3) = -1861")
    error(["analytic"] + out + [path], f"{path}:{n}:", "Body/Density (kg m-3)", "> 0")
    path, n = bad_file("b-gt-a.prm", "Semiaxes (km) = 12.95, 11.30, 9.16",
                       "Semiaxes (km) = 9.16, 11.30, 12.95")
    error(["analytic"] + out + [path], f"{path}:{n}:", "Body/Semiaxes (km)", "a >= b >= c")
    path, n = bad_file("phi90.prm", "Friction angle (deg) = 35", "Friction angle (deg) = 90")
    error(["analytic"] + out + [path], f"{path}:{n}:", "Material/Friction angle (deg)")
    path, n = bad_file("phi95.prm", "Friction angle (deg) = 35", "Friction angle (deg) = 95")
    error(["analytic"] + out + [path], f"Line <{n}> of file <{path}>", "Friction angle (deg)")
    path, n = bad_file("malformed.prm", "Cohesion (kPa) = 0", "Cohesion (kPa) 0")
    error(["analytic"] + out + [path], f"Line <{n}> of file <{path}>", "Cohesion (kPa) 0")
    path, n = bad_file("unknown.prm", "Cohesion (kPa) = 0", "Cohesion (Pa) = 0")
    error(["analytic"] + out + [path], f"Line <{n}> of file <{path}>", "Cohesion (Pa)")
    error(["analytic"] + out + ["--set", "Body/Density (kg m-3)=-5", ELLIPSOID],
          "--set 'Body/Density (kg m-3)=-5'", "must be > 0")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--roche", required=True)
    parser.add_argument("--source", required=True)
    parser.add_argument("--workdir", required=True)
    parser.add_argument("check")
    options = parser.parse_args()
    options.roche = os.path.abspath(options.roche)
    options.workdir = os.path.abspath(options.workdir)
    shutil.rmtree(options.workdir, ignore_errors=True)
    os.makedirs(options.workdir)
    globals()["check_" + options.check](options)
    for failure in failures:
        print("FAILED: " + failure)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
