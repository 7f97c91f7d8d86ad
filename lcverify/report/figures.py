"""Figures for the report: log-log convergence plots with fitted slopes, and error against wall
seconds (the speed-accuracy front)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402


def convergence_plot(
    table, x: str, y: str, group: list[str], path: Path, xlabel: str, ylabel: str = "error", title: str = ""
) -> Path:
    """One line per group of ``table``: y against x on log-log axes, slope of the last two rungs."""
    fig, ax = plt.subplots(figsize=(5.2, 4.0), dpi=110)
    for key, g in table.groupby(group, sort=False):
        g = g.sort_values(x, ascending=False)
        xs, ys = g[x].to_numpy(float), g[y].to_numpy(float)
        slope = np.polyfit(np.log(xs[-3:]), np.log(ys[-3:]), 1)[0] if len(xs) >= 2 else np.nan
        label = " ".join(map(str, key if isinstance(key, tuple) else (key,)))
        ax.loglog(xs, ys, "o-", label=f"{label} (slope {slope:.2f})")
    _style(ax, xlabel, ylabel, title)
    return _save(fig, path)


def _style(ax, xlabel, ylabel, title):
    ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title, fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    return path


def scene_figure(fig, out_dir: Path, name: str) -> Path:
    """Save a scene's report figure as out_dir/figures/NAME.png (110 dpi) and close it."""
    fig.set_dpi(110)
    return _save(fig, Path(out_dir) / "figures" / f"{name}.png")


def _loglog_groups(ax, table, x, title, xlabel):
    for key, g in table.groupby(["case", "field", "norm"], sort=False):
        g = g.sort_values(x, ascending=x != "dofs")
        xs, ys = g[x].to_numpy(float), g["error"].to_numpy(float)
        slope = np.polyfit(np.log(xs[-3:]), np.log(ys[-3:]), 1)[0]
        ax.loglog(xs, ys, "o-", label=f"{' '.join(map(str, key))} (slope {abs(slope):.2f})")
    _style(ax, xlabel, "error", title)


def convergence_figure(table, path: Path, title: str) -> Path:
    """Error against h and against DOFs (spatial ladders) and against dt (temporal ladders)."""
    space = table[table["h"].notna()]
    time_ = table[table["dt"].notna() & table["h"].isna()]
    panels = [
        p for p, ok in (("h", not space.empty), ("dofs", not space.empty), ("dt", not time_.empty)) if ok
    ]
    fig, axes = plt.subplots(1, len(panels), figsize=(4.6 * len(panels), 3.9), dpi=110, squeeze=False)
    for ax, panel in zip(axes[0], panels):
        data = time_ if panel == "dt" else space
        label = {"h": "h", "dofs": "degrees of freedom (2D: slope = order/2)", "dt": "time step"}[panel]
        _loglog_groups(ax, data, panel, f"{title}: error vs {label}", label)
    return _save(fig, path)


def cost_figure(table, path: Path, title: str) -> Path:
    """Error against wall seconds over a ladder: the speed-accuracy front, one line per field."""
    fig, ax = plt.subplots(figsize=(5.2, 4.0), dpi=110)
    for (field, norm), g in table.groupby(["field", "norm"], sort=False):
        ax.loglog(g["wall_seconds"], g["error"], "o-", label=f"{field} {norm}")
    _style(ax, "wall seconds per run", "error", title)
    return _save(fig, path)


def speed_accuracy_figure(
    table, path: Path, title: str, label: str = "case", error: str = "error", wall: str = "wall_seconds"
) -> Path:
    """|error| against wall seconds, one labelled point per row: the speed-accuracy front.

    Rows are the rungs of a ladder (joined, in order of cost) and derived values such as a
    Richardson extrapolation (rows whose ``eps`` is 0, drawn apart at the summed cost of the
    rungs they use). The sign of each error is in its label.
    """
    fig, ax = plt.subplots(figsize=(5.6, 4.0), dpi=110)
    derived = table["eps"].to_numpy(float) == 0 if "eps" in table else np.zeros(len(table), bool)
    rungs, extra = table[~derived], table[derived]
    if len(rungs):
        ax.loglog(rungs[wall], rungs[error].abs(), "o-", label="ladder rungs")
    if len(extra):
        ax.loglog(extra[wall], extra[error].abs(), "s", ms=8, label="extrapolated (rungs' summed cost)")
    for is_derived, (_, row) in zip(derived, table.iterrows()):
        name = "extrapolated" if is_derived else str(row[label])
        ax.annotate(
            f"{name}: {row[error]:+.2%}",
            (row[wall], abs(row[error])),
            textcoords="offset points",
            xytext=(5, 5),
            fontsize=7,
        )
    walls, errs = table[wall].to_numpy(float), table[error].abs().to_numpy(float)
    ax.set_xlim(walls.min() / 1.5, walls.max() * 4.0)  # room for the labels on the right
    ax.set_ylim(errs.min() / 2.0, errs.max() * 2.0)
    _style(ax, "wall seconds", "|relative error|", title)
    return _save(fig, path)
