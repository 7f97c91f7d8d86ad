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


FIELD_ORDER = ("u", "v", "p", "phi", "mu", "Q", "H")
NORM_STYLE = {"L2": "-", "H1": "--"}


def last_pair_slope(xs, ys) -> float:
    """The observed order on the last pair of rungs (finest two), what the order checks judge
    (the scalar scenes judge the last two such pairs, the lenient rule their minimum)."""
    if len(xs) < 2:
        return float("nan")
    return float(np.log(ys[-2] / ys[-1]) / np.log(xs[-2] / xs[-1]))


def slope_triangle(ax, x, y, order: float, label: bool = True) -> None:
    """A reference triangle of slope ``order`` below the point (x, y) (x decreasing to the
    right on a ladder): legs over a factor 2 in x, annotated with the order."""
    x0, x1 = x * 2.0, x
    y1 = y / 2.0
    y0 = y1 * 2.0**order
    ax.plot([x0, x1, x0, x0], [y1, y1, y0, y1], color="0.35", lw=0.8)
    if label:
        ax.annotate(
            f"{order:g}", (x0, np.sqrt(y0 * y1)), textcoords="offset points", xytext=(-12, 0), fontsize=7
        )


def _field_panel(ax, data, x, expected, title):
    """One field's ladders against ``x``: colour per case, line style per norm, the slope on the
    last pair in the legend, a reference triangle per expected order."""
    orders_drawn = set()
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, (case, g_case) in enumerate(data.groupby("case", sort=False)):
        for norm, g in g_case.groupby("norm", sort=False):
            g = g.sort_values(x, ascending=False)
            xs, ys = g[x].to_numpy(float), g["error"].to_numpy(float)
            p = last_pair_slope(xs, ys)
            ax.loglog(
                xs,
                ys,
                NORM_STYLE.get(norm, ":"),
                marker="o",
                ms=3.5,
                color=colours[k % len(colours)],
                label=f"{case} {norm}: {p:.2f}",
            )
            order = expected(case, g["field"].iloc[0], norm) if expected else None
            if order and order not in orders_drawn and len(xs):
                slope_triangle(ax, xs[-1], ys[-1], order)
                orders_drawn.add(order)
    ax.set_title(title, fontsize=9)
    ax.set_xlabel({"h": "h", "dt": "time step"}[x], fontsize=8)
    ax.set_ylabel("error", fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    ax.tick_params(labelsize=7)
    ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.legend(
        fontsize=6.5,
        loc="upper left",
        bbox_to_anchor=(1.01, 1.0),
        title="slope, last pair",
        title_fontsize=6.5,
    )


def convergence_figure(table, path: Path, title: str, expected=None) -> Path:
    """Error against h (spatial ladders) and against dt (temporal ladders), one row of panels
    per field, legends outside, the slope on the last pair of rungs (what the checks judge) in
    each label and a reference triangle of each expected order (``expected(case, field, norm)``,
    or the table's ``expected`` column)."""
    if expected is None and "expected" in table:
        lookup = {
            (r.case, r.field, r.norm): r.expected for r in table.itertuples() if np.isfinite(r.expected)
        }
        expected = lambda c, f, n: lookup.get((c, f, n))  # noqa: E731
    space = table[table["h"].notna()]
    time_ = table[table["dt"].notna() & table["h"].isna()]
    panels = [(x, d) for x, d in (("h", space), ("dt", time_)) if not d.empty]
    present = [f for f in FIELD_ORDER if f in set(table["field"])] + sorted(
        set(table["field"]) - set(FIELD_ORDER)
    )
    fig, axes = plt.subplots(
        len(present),
        len(panels),
        figsize=(6.4 * len(panels), 2.5 * len(present) + 0.6),
        dpi=110,
        squeeze=False,
    )
    for row, field in zip(axes, present):
        for ax, (x, data) in zip(row, panels):
            part = data[data["field"] == field]
            if part.empty:
                ax.set_visible(False)
                continue
            _field_panel(ax, part, x, expected, f"{field}: error vs {'h' if x == 'h' else 'dt'}")
    fig.suptitle(f"{title}: observed orders (triangles: the expected ones)", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.98))
    return _save(fig, path)


def cost_figure(table, path: Path, title: str) -> Path:
    """Error against wall seconds over a ladder: the speed-accuracy front, one line per field
    (a field "SCHEME FIELD" gets its scheme's colour and its field's marker)."""
    fig, ax = plt.subplots(figsize=(6.8, 4.0), dpi=110)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    markers = "os^vDP*X"
    groups = list(table.groupby(["field", "norm"], sort=False))
    schemes = list(dict.fromkeys(str(f).rsplit(" ", 1)[0] if " " in str(f) else "" for (f, _), _ in groups))
    fields = list(dict.fromkeys(str(f).rsplit(" ", 1)[-1] for (f, _), _ in groups))
    for (field, norm), g in groups:
        scheme, name = str(field).rsplit(" ", 1) if " " in str(field) else ("", str(field))
        ax.loglog(
            g["wall_seconds"],
            g["error"],
            NORM_STYLE.get(norm, ":"),
            marker=markers[fields.index(name) % len(markers)],
            ms=4,
            color=colours[(schemes.index(scheme) if len(schemes) > 1 else fields.index(name)) % len(colours)],
            label=f"{field} {norm}",
        )
    _style(ax, "wall seconds per run", "error", title)
    _label_decades(ax.xaxis, table["wall_seconds"].to_numpy(float))
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    return _save(fig, path)


def _label_decades(axis, values) -> None:
    """Numbers on a log axis whose data span less than a decade (else it shows none)."""
    values = values[np.isfinite(values) & (values > 0)]
    if values.size and values.max() / values.min() < 30:
        axis.set_minor_formatter(matplotlib.ticker.LogFormatter(labelOnlyBase=False, minor_thresholds=(3, 1)))
        axis.set_major_formatter(matplotlib.ticker.LogFormatter(labelOnlyBase=False))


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
