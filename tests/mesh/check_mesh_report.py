"""Check the mesh-report.json that `roche mesh cases/phobos/phobos.prm` wrote (issue 3).

usage: check_mesh_report.py <mesh-report.json>

Asserts the keys the issue names and what the numbers must be for Phobos at the case's 2 km:
shape volume within 1 % of 5750 km^3, DEEVE within 2 % of (12.95, 11.30, 9.16) km
(docs/theory.md#data-and-constants), no inverted cell, the mesh within 5 % of the shape's volume, the density factor
making up the volume exactly (to 1e-9), and a proper rotation into the body frame.
"""
import json
import math
import sys

REQUIRED = ["n_cells", "n_vertices", "shape_volume_km3", "mesh_volume_km3", "deeve_km",
            "principal_moments", "min_quality", "min_dihedral_deg", "element_size_km",
            "mesh_deeve_km", "mean_quality", "geometry", "mass_correction", "density_scale",
            "remaining_volume_error_percent", "n_inverted", "body_frame"]


def main():
    with open(sys.argv[1]) as f:
        report = json.load(f)
    failures = [f"missing key {k}" for k in REQUIRED if k not in report]
    if failures:
        print("\n".join(failures))
        return 1

    def check(condition, message):
        if not condition:
            failures.append(message)

    check(report["n_cells"] > 1000 and report["n_vertices"] > 200,
          f"too few cells/vertices: {report['n_cells']}, {report['n_vertices']}")
    check(abs(report["shape_volume_km3"] / 5750 - 1) < 0.01,
          f"shape volume {report['shape_volume_km3']} km^3 not within 1 % of 5750")
    for got, paper in zip(report["deeve_km"], (12.95, 11.30, 9.16)):
        check(abs(got / paper - 1) < 0.02, f"DEEVE {got} km not within 2 % of {paper}")
    check(report["n_inverted"] == 0, f"{report['n_inverted']} inverted cells")
    check(report["element_size_km"] == 2, f"element size {report['element_size_km']} != 2 km")
    ratio = report["mesh_volume_km3"] / report["shape_volume_km3"]
    check(abs(ratio - 1) < 0.05, f"mesh volume ratio {ratio}")
    check(abs(100 * (ratio - 1) - report["remaining_volume_error_percent"]) < 1e-6,
          "remaining_volume_error_percent is not the mesh volume error")
    if report["mass_correction"] == "rescale density":
        check(abs(report["density_scale"] * ratio - 1) < 1e-9, "density scale does not conserve mass")
    moments = report["principal_moments"]
    check(len(moments) == 3 and 0 < moments[0] <= moments[1] <= moments[2],
          f"principal moments {moments} not ascending and positive")
    check(0 < report["min_quality"] <= report["mean_quality"] <= 1, "quality out of (0, 1]")
    check(0 < report["min_dihedral_deg"] < 70.53, f"min dihedral {report['min_dihedral_deg']}")
    r = report["body_frame"]["rotation"]
    det = (r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1])
           - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0])
           + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]))
    check(abs(det - 1) < 1e-9, f"body-frame rotation has determinant {det}")
    for i in range(3):
        check(abs(math.fsum(x * x for x in r[i]) - 1) < 1e-9, f"rotation row {i} not unit")
    print("\n".join("FAIL: " + f for f in failures) if failures else
          f"mesh-report.json OK: {report['n_cells']} cells, shape {report['shape_volume_km3']:.1f} "
          f"km^3, DEEVE {report['deeve_km']}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
