"""The least bulk cohesion that survives each distance: the FE collapse and the FE onset (each
with its bisection bracket), Holsapple's volume average and the admissible-field bound of the
DEEVE (for a homogeneous ellipsoid the collapse lies between the two; docs/theory.md), and the
DEEVE's exact elastic first yield (the cohesion below which the elastic ellipsoid yields before d).

usage: critical_cohesion.py CRITICAL_COHESION_CSV OUT_PNG BODY_NAME
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def column(rows, key):
    return [float(r[key]) for r in rows]


def main():
    table, out_png, body = sys.argv[1:4]
    with open(table) as f:
        rows = sorted(csv.DictReader(f), key=lambda r: float(r["d_RM"]))
    d = column(rows, "d_RM")
    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=150)
    ax.fill_between(d, column(rows, "C_crit_average_kPa"), column(rows, "C_crit_admissible_kPa"),
                    color="0.85", label="limit-analysis bracket of the DEEVE")
    # Markers too, so that a single distance shows its bounds.
    ax.plot(d, column(rows, "C_crit_average_kPa"), "k-", marker="_", ms=10, lw=1.2,
            label="Holsapple volume average (no equilibrium below)")
    ax.plot(d, column(rows, "C_crit_admissible_kPa"), "k--", marker="_", ms=10, lw=1.2,
            label="admissible-field bound (safe above)")
    if rows and "C_crit_elastic_kPa" in rows[0]:
        ax.plot(d, column(rows, "C_crit_elastic_kPa"), ":", color="C2", marker="_", ms=10, lw=1.4,
                label="DEEVE elastic first yield (closed form; also safe above)")
    for key, label, marker, colour in (("collapse", "FE collapse", "s", "C0"),
                                       ("onset", "FE onset", "o", "C3")):
        upper = column(rows, f"C_crit_{key}_kPa")
        lower = column(rows, f"C_crit_{key}_lower_kPa")
        ax.errorbar(d, upper, yerr=[[u - lo for u, lo in zip(upper, lower)], [0] * len(upper)],
                    marker=marker, color=colour, capsize=3, lw=1.2,
                    label=f"{label} (bar: bisection bracket)")
        for x, y, r in zip(d, upper, rows):
            if r[f"{key}_status"] != "converged":
                ax.annotate(r[f"{key}_status"], (x, y), fontsize=6, color=colour,
                            textcoords="offset points", xytext=(4, 4))
    ax.set_xlabel("orbital distance d [primary radii]")
    ax.set_ylabel("least bulk cohesion that survives d [kPa]")
    ax.set_title(f"Critical cohesion: {body}", fontsize=9)
    ax.set_ylim(bottom=0)
    ax.invert_xaxis()
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out_png)


if __name__ == "__main__":
    main()
