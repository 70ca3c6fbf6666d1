"""d_onset and d_collapse of every sweep variant against the first swept parameter, with the
Holsapple volume-averaged d_disrupt curve (= d_bound_average) and the admissible-field bound
d_bound_admissible: for the ellipsoid the collapse lies between them (docs/theory.md).

usage: sweep.py TABLE_CSV HOLSAPPLE_CSV OUT_PNG PARAMETER_NAME
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return None


def main():
    table_csv, curve_csv, out_png, parameter = sys.argv[1:5]
    with open(table_csv) as f:
        rows = list(csv.DictReader(f))
    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=150)
    x = [number(r[parameter]) for r in rows]
    for key, label, marker in (("d_onset_RM", "FEM onset d$_\\mathrm{onset}$", "o"),
                               ("d_collapse_outer_RM", "FEM collapse (last converged)", "s"),
                               ("d_strip_RM", "d$_\\mathrm{strip}$ (DEEVE)", "^"),
                               ("d_lift_RM", "surface lift-off d$_\\mathrm{lift}$", "v")):
        pts = [(xi, number(r[key])) for xi, r in zip(x, rows) if xi is not None and number(r[key])]
        if pts:
            ax.plot(*zip(*sorted(pts)), marker=marker, ls="-" if key != "d_strip_RM" else ":",
                    label=label)
    failed = [xi for xi, r in zip(x, rows) if r["status"] != "ok" and xi is not None]
    for xi in failed:
        ax.axvline(xi, color="r", lw=0.8, ls=":")
    with open(curve_csv) as f:
        curve_rows = list(csv.DictReader(f))
    for key, style, label in (("d_disrupt_RM", "k-", "Holsapple d$_\\mathrm{disrupt}$ "
                               "(no equilibrium closer)"),
                              ("d_bound_admissible_RM", "k--", "admissible-field bound "
                               "(safe farther out)")):
        curve = [(number(r["value"]), number(r.get(key))) for r in curve_rows]
        curve = [c for c in curve if c[0] is not None and c[1] is not None]
        if curve:
            ax.plot(*zip(*curve), style, lw=1.2, label=label)
    ax.set_xlabel(parameter)
    ax.set_ylabel("orbital distance [primary radii]")
    ax.set_title("Sweep: %d variants%s" % (len(rows), ", %d failed (red)" % len(failed)
                                            if failed else ""), fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out_png)


if __name__ == "__main__":
    main()
