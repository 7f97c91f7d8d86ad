r"""Pictures of a drop's field snapshots in the style of the paper's Figs. 2, 3 and 7.

The grey scale is the concentration-weighted scalar order (1 - phi) q / 2 (black: isotropic or a
defect core; light: the ordered nematic, q = q_e), the solid black curve the nominal interface
phi = 0, the green points the defect cores of the run's ``cores`` table nearest that time, and
short line segments the director in the plane (where the nematic fraction is above 1/2).

A snapshot is any VTU or XDMF file of the results format (``docs/results_format.md``) with point
data ``phi``, ``weighted_order`` and ``theta`` on the quarter x0, x1 >= 0, whichever code wrote it.
The quarter is mirrored about both symmetry lines to show the whole drop (the meridional plane
of an axisymmetric drop, both halves); a mirror maps the director angle theta to -theta.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from lcverify.report.figures import plt, scene_figure
from lcverify.results_format import read_snapshot

#: the four mirror images of the quarter: (sign of x0, sign of x1)
MIRRORS = ((1, 1), (-1, 1), (-1, -1), (1, -1))
#: director segments on a grid of this many points per unit length
DIRECTOR_DENSITY = 8


def drop_snapshot_figure(
    run_dir: str | Path,
    snapshots: list,
    cores,
    out_dir: Path,
    name: str,
    q_e: float,
    axes=("x", "y"),
    titles=None,
) -> Path | None:
    """One panel per snapshot (module docstring), saved as out_dir/figures/NAME.png; None when
    there is no snapshot with the fields it draws. ``cores``: a table with t, core_x0, core_x1
    (core2_x0, core2_x1), or a list of such tables, one per snapshot; ``titles``: one per
    snapshot (default "t = ...")."""
    import matplotlib.tri as mtri

    per_panel = cores if isinstance(cores, list) else [cores] * len(snapshots)
    titles = titles or [f"t = {s['t']:.3g}" for s in snapshots]
    panels = [
        (s["t"], read_snapshot(run_dir, s), c, title) for s, c, title in zip(snapshots, per_panel, titles)
    ]
    panels = [pan for pan in panels if {"phi", "weighted_order", "theta"} <= set(pan[1].point_data)]
    if not panels:
        return None
    fig, axs = plt.subplots(1, len(panels), figsize=(3.3 * len(panels), 3.5), squeeze=False)
    for ax, (t, mesh, found, title) in zip(axs[0], panels):
        tri = mesh.cells_dict["triangle"]
        p = mesh.points[:, :2]
        data = {k: np.asarray(mesh.point_data[k], dtype=float) for k in ("phi", "weighted_order", "theta")}
        extent = float(p.max())
        for sx, sy in MIRRORS:
            tr = mtri.Triangulation(sx * p[:, 0], sy * p[:, 1], tri)
            ax.tripcolor(tr, data["weighted_order"], shading="gouraud", cmap="gray", vmin=0.0, vmax=q_e)
            ax.tricontour(tr, data["phi"], levels=[0.0], colors="k", linewidths=1.2)
            _director(ax, tr, data, (sx, sy), extent)
        _cores(ax, found, t)
        ax.set_xlim(-extent, extent)
        ax.set_ylim(-extent, extent)
        ax.set_aspect("equal")
        ax.set_title(title, fontsize=9)
        ax.set_xlabel(axes[0])
        ax.set_ylabel(axes[1])
    fig.suptitle(f"{name}: (1 - phi) q / 2, phi = 0 (black), defect cores (green)", fontsize=9)
    return scene_figure(fig, out_dir, f"{name}-fields")


def _director(ax, tr, data, mirror: tuple, extent: float) -> None:
    """Headless segments along the director, interpolated through (cos 2 theta, sin 2 theta) so
    that theta's jump by pi does not smear."""
    import matplotlib.tri as mtri

    n = int(DIRECTOR_DENSITY * extent)
    s = (np.arange(n) + 0.5) / n * extent
    X, Y = np.meshgrid(mirror[0] * s, mirror[1] * s)
    c2 = mtri.LinearTriInterpolator(tr, np.cos(2.0 * data["theta"]))(X, Y)
    s2 = mtri.LinearTriInterpolator(tr, np.sin(2.0 * mirror[0] * mirror[1] * data["theta"]))(X, Y)
    phi = mtri.LinearTriInterpolator(tr, data["phi"])(X, Y)
    keep = ~np.ma.getmaskarray(phi) & (np.ma.filled(phi, 1.0) < 0.0)
    theta = 0.5 * np.arctan2(np.ma.filled(s2, 0.0), np.ma.filled(c2, 1.0))
    u, v = np.cos(theta)[keep], np.sin(theta)[keep]
    ax.quiver(
        X[keep],
        Y[keep],
        u,
        v,
        pivot="middle",
        headwidth=0,
        headlength=0,
        headaxislength=0,
        scale=2.0 * n,
        width=0.004,
        color="tab:blue",
        alpha=0.7,
    )


def _cores(ax, cores, t: float) -> None:
    """The cores (core_x0, core_x1; core2_x0, core2_x1) of the row of ``cores`` nearest t, mirrored."""
    if cores is None or not len(cores):
        return
    row = cores.iloc[int(np.argmin(np.abs(cores.t.to_numpy(float) - t)))]
    for a, b in (("core_x0", "core_x1"), ("core2_x0", "core2_x1")):
        if a in row and np.isfinite(row[a]) and np.isfinite(row[b]):
            xs = [sx * row[a] for sx, _ in MIRRORS]
            ys = [sy * row[b] for _, sy in MIRRORS]
            ax.plot(xs, ys, "o", color="limegreen", markersize=5, markeredgecolor="k", markeredgewidth=0.5)
