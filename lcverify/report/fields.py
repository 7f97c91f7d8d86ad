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


def interface_profile(mesh, angles_deg=tuple(range(0, 91, 5))):
    """f_a and the tangential velocity u_t along the phi = 0 contour of a snapshot, against the
    angle from the pole (the x1 axis: 0 at the pole, 90 at the equator); u_t > 0 points towards
    the equator. Points of the contour are read by linear interpolation on the snapshot's mesh."""
    import matplotlib.tri as mtri
    import pandas as pd

    p, tri = mesh.points[:, :2], mesh.cells_dict["triangle"]
    tr = mtri.Triangulation(p[:, 0], p[:, 1], tri)
    data = {k: np.asarray(mesh.point_data[k], dtype=float) for k in ("phi", "f_a", "v0", "v1")}
    fig = plt.figure()
    contour = plt.tricontour(tr, data["phi"], levels=[0.0])
    segments = [seg for level in contour.allsegs for seg in level]
    plt.close(fig)
    pts = np.vstack(segments)
    angle = np.degrees(np.arctan2(pts[:, 0], pts[:, 1]))
    order = np.argsort(angle)
    angle, pts = angle[order], pts[order]
    rows = []
    for target in angles_deg:
        x0, x1 = np.interp(target, angle, pts[:, 0]), np.interp(target, angle, pts[:, 1])
        values = {k: float(mtri.LinearTriInterpolator(tr, data[k])(x0, x1)) for k in ("f_a", "v0", "v1")}
        th = np.radians(target)
        u_t = values["v0"] * np.cos(th) - values["v1"] * np.sin(th)
        rows.append({"angle_from_pole": float(target), "x0": x0, "x1": x1, "f_a": values["f_a"], "u_t": u_t})
    return pd.DataFrame(rows)


def marangoni_figure(run_dir, snapshot: dict, out_dir: Path, name: str, axes=("r", "z")):
    """Fig. 10: the anchoring energy density f_a in grey, phi = 0 in black, the velocity as
    arrows, on the quarter; and f_a and u_t along the interface against the angle from the pole.
    (path, profile table), or None when the snapshot has no f_a and velocity."""
    import matplotlib.tri as mtri

    mesh = read_snapshot(run_dir, snapshot)
    if not {"f_a", "v0", "v1", "phi"} <= set(mesh.point_data):
        return None
    p, tri = mesh.points[:, :2], mesh.cells_dict["triangle"]
    tr = mtri.Triangulation(p[:, 0], p[:, 1], tri)
    f_a = np.asarray(mesh.point_data["f_a"], dtype=float)
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    shade = ax[0].tripcolor(tr, f_a, shading="gouraud", cmap="gray_r")
    fig.colorbar(shade, ax=ax[0], label="f_a  [L1 / R^2]")
    ax[0].tricontour(tr, np.asarray(mesh.point_data["phi"], dtype=float), levels=[0.0], colors="k")
    extent = float(p.max())
    n = 24
    s = (np.arange(n) + 0.5) / n * extent
    X, Y = np.meshgrid(s, s)
    U = mtri.LinearTriInterpolator(tr, np.asarray(mesh.point_data["v0"], dtype=float))(X, Y)
    V = mtri.LinearTriInterpolator(tr, np.asarray(mesh.point_data["v1"], dtype=float))(X, Y)
    ax[0].quiver(X, Y, U, V, color="tab:red")
    ax[0].set(xlabel=axes[0], ylabel=axes[1], aspect="equal", title=f"t = {snapshot['t']:.3g}")
    profile = interface_profile(mesh)
    ax[1].plot(profile.angle_from_pole, profile.f_a, "k.-", label="f_a on phi = 0")
    ax[1].set(xlabel="angle from the pole [deg]", ylabel="f_a  [L1 / R^2]")
    twin = ax[1].twinx()
    twin.plot(profile.angle_from_pole, profile.u_t, "r.-", label="u_t (to the equator > 0)")
    twin.axhline(0.0, color="r", lw=0.5)
    twin.set_ylabel("u_t  [R sigma / eta_i]", color="r")
    fig.legend(loc="upper center", fontsize=8, ncol=2)
    return scene_figure(fig, out_dir, f"{name}-marangoni"), profile
