"""Observed orders of convergence, order assertions and the grid convergence index.

Ladders of mesh sizes ``h`` (or time steps ``dt``) may be given coarse to fine or fine to
coarse; tables and the rules "last"/"last2" always refer to the finest rungs.
The GCI follows Celik et al., J. Fluids Eng. 130 (2008) 078001.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

TEST_MODES = ("all", "last", "last2", "mean", "min", "fit")
#: the band on an observed order that the suite's convergence checks judge with
ORDER_TOL = 0.15


def _positive_finite(name: str, x) -> np.ndarray:
    a = np.asarray(x, dtype=float)
    if a.ndim != 1 or a.size < 2:
        raise ValueError(f"{name}: expected a 1-D sequence of at least 2 values, got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name}: all values must be finite, got {a.tolist()}")
    if np.any(a <= 0):
        raise ValueError(f"{name}: all values must be positive, got {a.tolist()}")
    return a


def _validate(h, errors, h_name: str = "h") -> tuple[np.ndarray, np.ndarray]:
    h = _positive_finite(h_name, h)
    e = _positive_finite("errors", errors)
    if h.size != e.size:
        raise ValueError(f"{h_name} and errors: lengths differ ({h.size} vs {e.size})")
    if np.unique(h).size != h.size:
        raise ValueError(f"{h_name}: values must be distinct, got {h.tolist()}")
    return h, e


def _coarse_to_fine(h, errors) -> tuple[np.ndarray, np.ndarray]:
    h, e = _validate(h, errors)
    idx = np.argsort(-h, kind="stable")
    return h[idx], e[idx]


def pairwise_orders(h, errors) -> np.ndarray:
    """Observed order between consecutive rungs, in the order given.

    p_k = log(e_k / e_{k+1}) / log(h_k / h_{k+1}),  k = 0 .. n-2.
    """
    h, e = _validate(h, errors)
    return np.log(e[:-1] / e[1:]) / np.log(h[:-1] / h[1:])


def fitted_order(h, errors, last: int | None = None) -> float:
    """Least-squares slope p of log e = p log h + c, over all rungs or the `last` finest ones."""
    h, e = _coarse_to_fine(h, errors)
    if last is not None:
        if not 2 <= last <= h.size:
            raise ValueError(f"last: must be between 2 and {h.size}, got {last}")
        h, e = h[-last:], e[-last:]
    return float(np.polyfit(np.log(h), np.log(e), 1)[0])


def order_from_dofs(dofs, errors, dim: int, last: int | None = None) -> float:
    """Fitted order with the effective mesh size h = dofs**(-1/dim)."""
    if dim not in (1, 2, 3):
        raise ValueError(f"dim: must be 1, 2 or 3, got {dim}")
    n = _positive_finite("dofs", dofs)
    return fitted_order(n ** (-1.0 / dim), errors, last=last)


def order_table(h, errors) -> pd.DataFrame:
    """Table sorted coarse to fine: h, error, ratio = e_{k-1}/e_k, order p_k (NaN on rung 0)."""
    h, e = _coarse_to_fine(h, errors)
    ratio = np.concatenate([[np.nan], e[:-1] / e[1:]])
    order = np.concatenate([[np.nan], pairwise_orders(h, e)])
    return pd.DataFrame({"h": h, "error": e, "ratio": ratio, "order": order})


def _judge(h, e, expected: float, tol: float, test: str) -> tuple[float, bool, str]:
    """Apply rule `test` to a coarse-to-fine ladder; return (observed order, passed, rule text).

    For "all" and "last2" the observed order is the checked one farthest from `expected`.
    """
    if test not in TEST_MODES:
        raise ValueError(f"test: must be one of {TEST_MODES}, got {test!r}")
    if test == "fit":
        p = fitted_order(h, e)
        return p, abs(p - expected) <= tol, f"|fitted order - {expected}| <= {tol}"
    orders = pairwise_orders(h, e)
    if test == "min":
        p = float(orders.min())
        return p, p >= expected - tol, f"min pairwise order >= {expected} - {tol}"
    if test == "mean":
        p = float(orders.mean())
        return p, abs(p - expected) <= tol, f"|mean pairwise order - {expected}| <= {tol}"
    checked = {"last": orders[-1:], "last2": orders[-2:], "all": orders}[test]
    p = float(checked[np.argmax(np.abs(checked - expected))])
    which = {
        "last": "finest pairwise order",
        "last2": "last two pairwise orders",
        "all": "every pairwise order",
    }[test]
    return p, bool(np.all(np.abs(checked - expected) <= tol)), f"{which}: |p - {expected}| <= {tol}"


def judge_order(h, errors, expected: float, tol: float = 0.15, test: str = "last"):
    """(observed order, passed, rule text) of a ladder under rule ``test`` (see below)."""
    h, e = _coarse_to_fine(h, errors)
    return _judge(h, e, expected, tol, test)


def assert_expected_order(
    h,
    errors,
    expected: float,
    tol: float = 0.15,
    test: str = "last",
    name: str = "",
    abs_floor: float | None = None,
) -> pd.DataFrame:
    """Assert the observed order of a ladder matches `expected`; return the judged table.

    Pairwise orders p_k = log(e_{k-1}/e_k)/log(h_{k-1}/h_k) on the ladder sorted coarse to fine.
    Modes (``test``):
      "all"   every p_k satisfies |p_k - expected| <= tol;
      "last"  the finest pair's order satisfies it;
      "last2" the two finest pairs' orders satisfy it (the last one if there is only one pair);
      "mean"  |mean(p_k) - expected| <= tol;
      "min"   min(p_k) >= expected - tol (superconvergence is accepted);
      "fit"   the least-squares slope of log e against log h over all rungs is within tol.
    If ``abs_floor`` is given and the finest error is below it, the orders are dominated by
    round-off and are not judged: AssertionError is raised explaining so.
    """
    table = order_table(h, errors)
    label = f"{name}: " if name else ""
    text = table.to_string(index=False, float_format=lambda v: f"{v:.6g}")
    finest = float(table["error"].iloc[-1])
    if abs_floor is not None and finest < abs_floor:
        raise AssertionError(
            f"{label}finest error {finest:.3e} is below abs_floor {abs_floor:.3e}; the ladder "
            f"has reached the round-off floor, so its orders cannot be judged. Use coarser "
            f"rungs or a larger error quantity.\n{text}"
        )
    observed, passed, rule = _judge(table["h"].to_numpy(), table["error"].to_numpy(), expected, tol, test)
    if not passed:
        raise AssertionError(
            f"{label}order check failed (test={test!r}): {rule}; observed {observed:.4f}, "
            f"expected {expected}\n{text}"
        )
    return table


def _expected_for(expected, field, norm, case=None) -> float:
    if expected is None:
        return math.nan
    if isinstance(expected, dict):
        for key in ((case, field, norm), (field, norm), field):
            if key in expected:
                return float(expected[key])
        return math.nan
    return float(expected)


def with_expected(df: pd.DataFrame, expected) -> tuple[pd.DataFrame, list[str]]:
    """``df`` with its ``expected`` column set from ``expected`` (a scene's own table, see
    :func:`convergence_table`), and one note per group whose stated order differed: a results
    directory cannot set the order it is judged against."""
    out = df.copy()
    own = [_expected_for(expected, r.field, r.norm, r.case) for r in out.itertuples()]
    notes = []
    if "expected" in out.columns:
        for key, group in out.assign(_own=own).groupby(GROUP_KEYS, sort=False, dropna=False):
            stated, mine = float(group["expected"].iloc[0]), float(group["_own"].iloc[0])
            if not (math.isnan(stated) and math.isnan(mine)) and stated != mine:
                name = " ".join(map(str, key))
                notes.append(f"{name}: stated expected order {stated:g}, judged against {mine:g}")
    out["expected"] = own
    return out, notes


def _ladder(group: pd.DataFrame, key) -> np.ndarray:
    """The ladder variable of a group: h if present and distinct on every rung, otherwise dt."""
    for col in ("h", "dt"):
        x = group[col].to_numpy(dtype=float)
        if np.all(np.isfinite(x)) and np.unique(x).size == x.size:
            return x
    raise ValueError(f"records: group {key!r} has neither distinct h nor distinct dt values")


GROUP_KEYS = ["case", "field", "norm"]
#: the columns of a convergence table (extra record keys such as wall_seconds follow them)
TABLE_COLUMNS = GROUP_KEYS + ["h", "dt", "dofs", "error", "order", "expected", "passed"]


def convergence_table(records, expected=None, tol: float = 0.15, test: str = "last"):
    """Tidy table [case, field, norm, h, dt, dofs, error, order, expected, passed].

    Rows are grouped by (case, field, norm) and sorted coarse to fine on the ladder variable
    x (h, or dt when h is absent or constant). order = log(e_{k-1}/e_k)/log(x_{k-1}/x_k), NaN
    on the first rung. ``expected`` is a number or a dict keyed by (case, field, norm),
    (field, norm) or field;
    ``passed`` applies the ``test`` rule of assert_expected_order to the whole group (NA when
    there is no expected order or only one rung).
    """
    cols = GROUP_KEYS + ["h", "dt", "dofs", "error"]
    df = pd.DataFrame.from_records(list(records))
    if df.empty or "error" not in df:
        raise ValueError("records: need a non-empty list of dicts with an 'error' key")
    for col in cols:
        if col not in df:
            df[col] = "" if col in GROUP_KEYS else np.nan
    extra = [c for c in df.columns if c not in cols]  # e.g. wall_seconds: carried along
    df = df[cols + extra].astype({"h": float, "dt": float, "dofs": float, "error": float})
    parts = []
    for key, group in df.groupby(GROUP_KEYS, sort=False, dropna=False):
        x = _ladder(group, key)
        idx = np.argsort(-x, kind="stable")
        group, x = group.iloc[idx].copy(), x[idx]
        e = group["error"].to_numpy()
        group["order"] = np.concatenate([[np.nan], pairwise_orders(x, e)])
        group["expected"] = _expected_for(expected, key[1], key[2], key[0])
        group["passed"] = _group_verdict(x, e, group["expected"].iloc[0], tol, test)[1]
        parts.append(group)
    out = pd.concat(parts, ignore_index=True)
    out["passed"] = out["passed"].astype("boolean")
    return out


def _group_verdict(x, e, expected: float, tol: float, test: str):
    if len(x) < 2 or not np.isfinite(expected):
        return math.nan, pd.NA
    observed, passed, _ = _judge(x, e, expected, tol, test)
    return observed, passed


def judge_table(df: pd.DataFrame, tol: float = 0.15, test: str = "last") -> pd.DataFrame:
    """One verdict row per (case, field, norm) of a convergence_table: observed, expected, passed.

    observed is the order the ``test`` rule judged (see assert_expected_order).
    """
    rows = []
    for key, group in df.groupby(GROUP_KEYS, sort=False, dropna=False):
        x = _ladder(group, key)
        idx = np.argsort(-x, kind="stable")
        exp = float(group["expected"].iloc[0])
        observed, passed = _group_verdict(x[idx], group["error"].to_numpy()[idx], exp, tol, test)
        verdict = dict(observed=observed, expected=exp, passed=passed)
        rows.append(dict(zip(GROUP_KEYS, key, strict=True), **verdict))
    out = pd.DataFrame(rows, columns=GROUP_KEYS + ["observed", "expected", "passed"])
    out["passed"] = out["passed"].astype("boolean")
    return out


def richardson_extrapolate(h, values, order: float) -> float:
    """Two-grid Richardson extrapolation with known order p.

    phi_ext = (r^p phi_f - phi_c) / (r^p - 1),  r = h_c / h_f > 1.
    """
    h = _positive_finite("h", h)
    v = np.asarray(values, dtype=float)
    if h.size != 2 or v.shape != (2,) or not np.all(np.isfinite(v)) or h[0] == h[1]:
        raise ValueError("h and values: need two distinct positive h and two finite values")
    if not order > 0:
        raise ValueError(f"order: must be positive, got {order}")
    fine, coarse = (0, 1) if h[0] < h[1] else (1, 0)
    rp = (h[coarse] / h[fine]) ** order
    return float((rp * v[fine] - v[coarse]) / (rp - 1.0))


@dataclass(frozen=True)
class GCIResult:
    """Celik (2008) three-grid results; grid 1 is the finest. Errors and GCIs are fractions."""

    h: tuple[float, float, float]
    values: tuple[float, float, float]
    r21: float
    r32: float
    eps21: float
    eps32: float
    oscillatory: bool
    order: float
    iterations: int
    phi_ext21: float
    phi_ext32: float
    e_a21: float
    e_a32: float
    e_ext21: float
    e_ext32: float
    gci_fine21: float
    gci32: float
    asymptotic_ratio: float


def _apparent_order(r21, r32, eps21, eps32, s, rtol=1e-12, maxiter=500) -> tuple[float, int]:
    """Fixed point of p = |ln|eps32/eps21| + q(p)| / ln r21, q(p) = ln((r21^p - s)/(r32^p - s))."""
    lne = math.log(abs(eps32 / eps21))
    p = abs(lne) / math.log(r21)
    for it in range(1, maxiter + 1):
        q = math.log((r21**p - s) / (r32**p - s))
        p_new = abs(lne + q) / math.log(r21)
        if abs(p_new - p) <= rtol * max(1.0, p_new):
            return p_new, it
        p = p_new
    raise RuntimeError(f"apparent order iteration did not converge in {maxiter} steps (p={p})")


def gci(h_or_cells, values, dim: int | None = None, safety_factor: float = 1.25) -> GCIResult:
    """Grid convergence index of three grids, Celik et al. (2008) procedure.

    Sizes h1 < h2 < h3 (fine first); with ``dim``, cell counts N1 > N2 > N3 and h = (1/N)^(1/dim).
    r21 = h2/h1, r32 = h3/h2, eps21 = phi2 - phi1, eps32 = phi3 - phi2, s = sign(eps32/eps21)
    (s < 0: oscillatory). Apparent order p by fixed-point iteration (see _apparent_order).
    phi_ext21 = (r21^p phi1 - phi2)/(r21^p - 1), phi_ext32 = (r32^p phi2 - phi3)/(r32^p - 1).
    e_a21 = |(phi1 - phi2)/phi1|, e_a32 = |(phi2 - phi3)/phi2|,
    e_ext21 = |(phi_ext21 - phi1)/phi_ext21|, e_ext32 = |(phi_ext32 - phi2)/phi_ext32|.
    GCI_fine21 = Fs e_a21/(r21^p - 1); GCI32 = Fs e_a32/(r32^p - 1) (as in the paper's Table 1).
    asymptotic_ratio = GCI32 / (r21^p GCI_fine21), close to 1 in the asymptotic range.
    """
    x = _positive_finite("h_or_cells", h_or_cells)
    phi = np.asarray(values, dtype=float)
    if x.size != 3 or phi.shape != (3,) or not np.all(np.isfinite(phi)):
        raise ValueError("h_or_cells and values: need exactly three grids and three finite values")
    if dim is not None:
        if not np.all(np.diff(x) < 0):
            raise ValueError(f"h_or_cells: cell counts must decrease (fine first): {x.tolist()}")
        x = (1.0 / x) ** (1.0 / dim)
    elif not np.all(np.diff(x) > 0):
        raise ValueError(f"h_or_cells: sizes must increase (fine first), got {x.tolist()}")
    r21, r32 = x[1] / x[0], x[2] / x[1]
    phi1, phi2, phi3 = phi
    eps21, eps32 = phi2 - phi1, phi3 - phi2
    if eps21 == 0 or eps32 == 0:
        raise ValueError("values: consecutive grids give identical values; order is undefined")
    s = float(np.sign(eps32 / eps21))
    p, iterations = _apparent_order(r21, r32, eps21, eps32, s)
    if p == 0:
        raise ValueError("values: apparent order is zero; extrapolation is undefined")
    rp21, rp32 = r21**p, r32**p
    phi_ext21 = (rp21 * phi1 - phi2) / (rp21 - 1.0)
    phi_ext32 = (rp32 * phi2 - phi3) / (rp32 - 1.0)
    e_a21, e_a32 = abs((phi1 - phi2) / phi1), abs((phi2 - phi3) / phi2)
    gci21 = safety_factor * e_a21 / (rp21 - 1.0)
    gci32 = safety_factor * e_a32 / (rp32 - 1.0)
    return GCIResult(
        h=tuple(float(v) for v in x),
        values=tuple(float(v) for v in phi),
        r21=float(r21),
        r32=float(r32),
        eps21=float(eps21),
        eps32=float(eps32),
        oscillatory=s < 0,
        order=float(p),
        iterations=iterations,
        phi_ext21=float(phi_ext21),
        phi_ext32=float(phi_ext32),
        e_a21=float(e_a21),
        e_a32=float(e_a32),
        e_ext21=float(abs((phi_ext21 - phi1) / phi_ext21)),
        e_ext32=float(abs((phi_ext32 - phi2) / phi_ext32)),
        gci_fine21=float(gci21),
        gci32=float(gci32),
        asymptotic_ratio=float(gci32 / (rp21 * gci21)),
    )


def missing_rungs(table: pd.DataFrame, rungs: dict[str, int], judged) -> list[str]:
    """What a convergence table lacks: for each case (``rungs``: case -> rungs the scene runs)
    and each judged (field, norm), fewer rows than the scene's ladder has; one line each.
    A ladder cut short still yields an order from its last pair, of coarser rungs than the
    scene judges, so the count is checked, not only the presence."""
    out = []
    for case, n in rungs.items():
        for field, norm in judged:
            have = int(((table["case"] == case) & (table["field"] == field) & (table["norm"] == norm)).sum())
            if have < n:
                out.append(f"table 'convergence': case {case!r}, {field} {norm}: {have} of {n} rungs")
    return out
