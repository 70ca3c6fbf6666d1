"""Maps of the surface slope and of the outward normal acceleration on the body's shape, in three
views, for one orbital distance of `roche surface`.

usage: surface_map.py MESH_TXT FACETS_CSV OUT_PNG TITLE FRICTION_DEG

MESH_TXT: "nv nt", nv lines of vertex coordinates [km] (body frame), nt lines of 0-based
triangle vertex indices. FACETS_CSV: per facet slope_deg, normal_acceleration_m_s2,
acceleration_m_s2 and optionally lift_candidate (0 for the sliver facets left out of the d_lift
search; header line). The facet of largest a.n among the candidates (the one surface.json
reports) is marked with a star in the views that see it.
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.colors as mcolors  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402

# Views: (name, viewing direction toward the viewer, horizontal axis, vertical axis).
VIEWS = [
    ("from +x (toward the primary)", 0, (1, "y [km]"), (2, "z [km]"), +1),
    ("from +z (spin axis, above)", 2, (0, "x [km]"), (1, "y [km]"), +1),
    ("from -y (trailing side)", 1, (0, "x [km]"), (2, "z [km]"), -1),
]


def read_mesh(path):
    with open(path) as f:
        nv, nt = (int(v) for v in f.readline().split())
        data = np.loadtxt(f)
    return data[:nv, :3], data[nv:nv + nt, :3].astype(int)


def draw(ax, vertices, triangles, values, norm, cmap, view):
    _, axis, (h, hlabel), (v, vlabel), sign = view
    tri = vertices[triangles]
    normal = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    visible = sign * normal[:, axis] > 0
    depth = sign * tri[:, :, axis].mean(axis=1)
    order = np.argsort(depth[visible])
    idx = np.nonzero(visible)[0][order]
    # For views where (h, v, toward-viewer) is left-handed, mirror h so the picture is what the
    # viewer sees.
    flip = -1.0 if np.linalg.det(np.eye(3)[[h, v, axis]]) * sign < 0 else 1.0
    polys = np.stack([flip * tri[idx][:, :, h], tri[idx][:, :, v]], axis=-1)
    colours = cmap(norm(values[idx]))
    ax.add_collection(PolyCollection(polys, facecolors=colours, edgecolors=colours,
                                     linewidths=0.3, rasterized=True))
    ax.set_xlim(polys[:, :, 0].min() * 1.05, polys[:, :, 0].max() * 1.05)
    ax.set_ylim(polys[:, :, 1].min() * 1.05, polys[:, :, 1].max() * 1.05)
    ax.set_aspect("equal")
    ax.set_xlabel(("-" if flip < 0 else "") + hlabel)
    ax.set_ylabel(vlabel)
    ax.set_title(view[0], fontsize=9)
    return visible, flip


def main():
    mesh_txt, facets_csv, out_png, title, friction = sys.argv[1:6]
    friction = float(friction)
    vertices, triangles = read_mesh(mesh_txt)
    data = np.genfromtxt(facets_csv, delimiter=",", names=True)
    slope = data["slope_deg"]
    normal = data["normal_acceleration_m_s2"] * 1e3  # mm s^-2
    names = data.dtype.names
    candidate = (data["lift_candidate"] > 0.5 if "lift_candidate" in names
                 else np.ones(len(normal), dtype=bool))
    best = int(np.nanargmax(np.where(candidate, normal, -np.inf)))

    fig, axes = plt.subplots(2, 3, figsize=(14, 8.2), dpi=120, constrained_layout=True)
    slope_norm = mcolors.Normalize(0, max(90.0, float(np.nanmax(slope))))
    slope_cmap = plt.get_cmap("viridis")
    lim = float(np.nanmax(np.abs(normal))) or 1.0
    normal_norm = mcolors.TwoSlopeNorm(vmin=min(-lim, float(np.nanmin(normal))), vcenter=0.0,
                                       vmax=max(float(np.nanmax(normal)), 1e-3 * lim))
    normal_cmap = plt.get_cmap("RdBu_r")
    for k, view in enumerate(VIEWS):
        draw(axes[0, k], vertices, triangles, slope, slope_norm, slope_cmap, view)
        visible, flip = draw(axes[1, k], vertices, triangles, normal, normal_norm, normal_cmap,
                             view)
        if visible[best]:
            _, _, (h, _), (v, _), _ = view
            c = vertices[triangles[best]].mean(axis=0)
            axes[1, k].plot(flip * c[h], c[v], marker="*", markersize=13, color="gold",
                            markeredgecolor="black", linestyle="none",
                            label="max a.n = %.3g mm/s$^2$" % normal[best])
            axes[1, k].legend(loc="lower right", fontsize=7)
    sm = plt.cm.ScalarMappable(norm=slope_norm, cmap=slope_cmap)
    bar = fig.colorbar(sm, ax=axes[0, :].tolist(), shrink=0.9)
    bar.set_label("slope [deg]")
    bar.ax.axhline(friction, color="red", linewidth=1.5)
    sm = plt.cm.ScalarMappable(norm=normal_norm, cmap=normal_cmap)
    bar = fig.colorbar(sm, ax=axes[1, :].tolist(), shrink=0.9)
    bar.set_label("outward normal acceleration a.n [mm s$^{-2}$]")
    tri = vertices[triangles]
    area = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    fraction = float(np.sum(area[slope > friction]) / np.sum(area))
    n_excluded = int(np.count_nonzero(~candidate))
    fig.suptitle("%s\nslope: angle of the net acceleration from the inward normal; a.n > 0 "
                 "lifts off. Slope > friction angle %.0f deg (red mark) on %.1f %% of the area\n"
                 "max a.n = %.3g mm/s$^2$ at (%.2f, %.2f, %.2f) km (star, where in view%s)"
                 % ((title, friction, 100 * fraction, normal[best])
                    + tuple(vertices[triangles[best]].mean(axis=0))
                    + ("; %d sliver facet(s) not lift candidates" % n_excluded
                       if n_excluded else "",)),
                 fontsize=11)
    fig.savefig(out_png)


if __name__ == "__main__":
    main()
