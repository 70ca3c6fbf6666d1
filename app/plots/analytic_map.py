"""Draw the maps of Agrusa & Michel (2026) Figs. 1-2 from analytic-map.csv.

usage: analytic_map.py CSV OUTDIR BODY_A_OVER_B BODY_B_OVER_C TITLE PRIMARY DENSITY PHI_DEG
                       [BODY_D_STRIP BODY_STRIP_MINUS_DISRUPT]
(the last two, in primary radii, label the body's marker; "nan" when there is no value)
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main():
    csv, outdir, body_ab, body_bc, title, primary, density, phi = sys.argv[1:9]
    body_ab, body_bc = float(body_ab), float(body_bc)
    body_strip, body_diff = (float(v) for v in (sys.argv[9:11] + ["nan", "nan"])[:2])
    data = np.genfromtxt(csv, delimiter=",", names=True, dtype=None, encoding="utf-8")
    ab = np.unique(data["a_over_b"])
    bc = np.unique(data["b_over_c"])
    shape = (len(bc), len(ab))
    strip = data["d_strip_RM"].reshape(shape)
    diff = data["strip_minus_disrupt_RM"].reshape(shape)
    unit = "R$_\\mathrm{%s}$" % primary[0] if primary else "primary radii"

    def frame(ax, label):
        ax.set_xlabel("axis ratio a/b [dimensionless]")
        ax.set_ylabel("axis ratio b/c [dimensionless]")
        ax.plot([body_ab], [body_bc], marker="*", markersize=16, color="white",
                markeredgecolor="black", linestyle="none", label=label)
        # Below the axes, outside the map: inside it the box hid contour labels.
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.13), fontsize=8, frameon=False)
        ax.set_aspect("equal")

    fig, ax = plt.subplots(figsize=(6.2, 5.6), dpi=150)
    mesh = ax.pcolormesh(ab, bc, strip, shading="auto", cmap="viridis")
    levels = np.arange(np.floor(np.nanmin(strip) * 20) / 20, np.nanmax(strip), 0.05)
    cs = ax.contour(ab, bc, strip, levels=levels, colors="k", linewidths=0.6)
    ax.clabel(cs, fmt="%.2f", fontsize=7)
    fig.colorbar(mesh, ax=ax, label="d$_\\mathrm{strip}$ [%s]" % unit)
    ax.set_title("Second-order rigid-body Roche limit d$_\\mathrm{strip}$\n"
                 "homogeneous ellipsoid, %s kg/m$^3$, around %s" % (density.split(".")[0], primary),
                 fontsize=9)
    value = "" if np.isnan(body_strip) else ": d$_\\mathrm{strip}$ = %.3f %s" % (body_strip, unit)
    frame(ax, title + value)
    fig.tight_layout()
    fig.savefig(f"{outdir}/analytic-map-strip.png")
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(6.2, 5.6), dpi=150)
    limit = np.nanmax(np.abs(diff)) if np.isfinite(diff).any() else 1.0
    mesh = ax.pcolormesh(ab, bc, np.ma.masked_invalid(diff), shading="auto", cmap="RdBu_r",
                         vmin=-limit, vmax=limit)
    if np.isfinite(diff).any():
        step = 0.1
        levels = [v for v in np.arange(np.floor(np.nanmin(diff) / step) * step, np.nanmax(diff),
                                       step) if abs(v) > step / 2]
        if levels:
            thin = ax.contour(ab, bc, diff, levels=levels, colors="0.35", linewidths=0.5)
            ax.clabel(thin, fmt="%.1f", fontsize=7)
    if np.nanmin(diff) < 0 < np.nanmax(diff):
        zero = ax.contour(ab, bc, diff, levels=[0.0], colors="k", linewidths=1.5)
        ax.clabel(zero, fmt="0", fontsize=8)
    fig.colorbar(mesh, ax=ax, label="d$_\\mathrm{strip}$ $-$ d$_\\mathrm{disrupt}$ [%s]" % unit)
    ax.set_title("Stripping before internal failure where positive\n"
                 "cohesionless, friction angle %s$^\\circ$, volume-averaged Drucker-Prager"
                 % phi.rstrip("0").rstrip("."), fontsize=9)
    if not np.isfinite(diff).all():
        ax.text(0.02, 0.02, "blank: no d$_\\mathrm{disrupt}$ in range", transform=ax.transAxes,
                fontsize=7)
    value = "" if np.isnan(body_diff) else \
        ": d$_\\mathrm{strip}$ $-$ d$_\\mathrm{disrupt}$ = %+.3f %s" % (body_diff, unit)
    frame(ax, title + value)
    fig.tight_layout()
    fig.savefig(f"{outdir}/analytic-map-strip-minus-disrupt.png")
    plt.close(fig)


if __name__ == "__main__":
    main()
