"""`lcverify compare`: runs of one scene side by side, judged by tolerance bands."""

import json

import numpy as np
import pandas as pd
import pytest
from results_dirs import hand_written_copy

from lcverify import compare as cmp
from lcverify import scenes
from lcverify.cli import main
from lcverify.convergence import ORDER_TOL
from lcverify.errors import SettingError
from lcverify.results_format import ResultsError
from lcverify.runs import Cost, Run, read_run
from lcverify.scenes.drops.retraction import RATE_TOL
from lcverify.scenes.nematic.anchoring_mappings import QUADRATURE_TOL


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Two cheap scenes, each at levels 0 and 1."""
    root = tmp_path_factory.mktemp("compare")
    out = {}
    for scene in ("anchoring-mappings", "mms-poisson-planar"):
        for level in (0, 1):
            d = root / f"{scene}-{level}"
            assert main(["run", scene, "--level", str(level), "--out", str(d), "--quiet"]) == 0
            out[scene, level] = d
    return out


def _json_lines(capsys):
    return [json.loads(line) for line in capsys.readouterr().out.splitlines()]


def test_two_levels_of_a_level_independent_scene_agree(runs, tmp_path, capsys):
    a, b = runs["anchoring-mappings", 0], runs["anchoring-mappings", 1]
    out = tmp_path / "report"
    assert main(["compare", str(a), str(b), "--out", str(out), "--json"]) == 0
    rows = _json_lines(capsys)
    assert rows and all(r["within"] for r in rows)
    observed = {r["observable"] for r in rows if r["table"] == "observables"}
    assert observed == set(read_run(a).observables.columns) - {"t"}
    fe = next(r for r in rows if r["table"] == "fe_ladder" and r["observable"] == "error")
    assert fe["points"] == len(read_run(a).tables["fe_ladder"])  # level 0's rungs are level 1's first
    text = (out / "compare.md").read_text()
    assert "| observable | run |" in text and "**BEYOND**" not in text
    figures = sorted(p.name for p in (out / "figures").glob("*.png"))
    assert len(figures) == len(rows) and all(f"figures/{name}" in text for name in figures)


def test_a_shifted_observable_is_beyond_its_band(runs, tmp_path, capsys):
    a = runs["anchoring-mappings", 0]
    b = hand_written_copy(a, tmp_path / "doctored")
    obs = pd.read_csv(b / "observables.csv")
    obs["sigma_quadrature"] *= 1 + 1e-6  # the scene's quadrature band is 1e-8
    obs.to_csv(b / "observables.csv", index=False)
    argv = ["compare", str(a), str(b), "--out", str(tmp_path / "c"), "--json", "--no-figures"]
    assert main(argv) == 1
    beyond = [r for r in _json_lines(capsys) if not r["within"]]
    assert [r["observable"] for r in beyond] == ["sigma_quadrature"]
    assert beyond[0]["max_rel"] == pytest.approx(1e-6, rel=1e-6)
    assert main([*argv, "--tolerance", "sigma_*=1e-5"]) == 0  # a wider band, asked for


def test_finest_errors_differ_across_levels_but_common_rungs_agree(runs, tmp_path, capsys):
    a, b = runs["mms-poisson-planar", 0], runs["mms-poisson-planar", 1]
    assert main(["compare", str(a), str(b), "--out", str(tmp_path / "c"), "--json", "--no-figures"]) == 1
    rows = _json_lines(capsys)
    beyond = {r["observable"] for r in rows if not r["within"]}
    assert beyond == set(read_run(a).observables.columns) - {"t"}  # the finest rung moved
    table = [r for r in rows if r["table"] == "convergence"]
    assert table and all(r["within"] and r["max_abs"] == 0 for r in table)


def _series(tmp_path, name, t, D, scene="newtonian-retraction-planar"):
    obs = pd.DataFrame({"t": t, "D": D, "volume": np.full_like(t, np.pi)})
    return Run(scene, 0, {"tau_theory": 2.0}, obs, Cost(dofs=10)).write(tmp_path / name)


def test_time_series_are_interpolated_on_the_overlap(tmp_path, capsys):
    line = lambda t: 0.05 - 0.01 * t  # noqa: E731 - exact under linear interpolation
    ta, tb = np.linspace(0.0, 4.0, 9), np.linspace(0.25, 4.25, 9)
    a, b = _series(tmp_path, "a", ta, line(ta)), _series(tmp_path, "b", tb, line(tb))
    c = cmp.compare([str(a), str(b)])
    obs = c.aligned[0]
    assert obs.x[0] == tb[0] and obs.x[-1] == ta[-1]  # the overlap [0.25, 4]
    assert len(obs.x) == np.count_nonzero(ta >= 0.25) + np.count_nonzero(tb <= 4.0)  # union of times
    assert all(d.within and d.max_abs < 1e-15 for d in c.diffs)
    shifted = _series(tmp_path, "shifted", tb, line(tb) * (1 + 2 * RATE_TOL))
    assert main(["compare", str(a), str(shifted), "--out", str(tmp_path / "c"), "--json"]) == 1
    rows = {r["observable"]: r for r in _json_lines(capsys)}
    assert rows["D"]["within"] is False and rows["volume"]["within"] is True
    assert rows["D"]["max_rel"] == pytest.approx(2 * RATE_TOL)
    assert (tmp_path / "c" / "figures" / "observables-D.png").stat().st_size > 0


def test_refusals(runs, tmp_path, capsys):
    a = runs["anchoring-mappings", 0]
    other = runs["mms-poisson-planar", 0]
    assert main(["compare", str(a), str(other), "--out", str(tmp_path / "c")]) == 2
    err = capsys.readouterr().err
    assert (
        f"{other}/run.json" in err
        and "field 'scene' is 'mms-poisson-planar', not 'anchoring-mappings'" in err
    )
    assert main(["compare", str(a), "--out", str(tmp_path / "c")]) == 2
    assert "two or more" in capsys.readouterr().err
    late = _series(tmp_path, "late", np.array([5.0, 6.0]), np.array([0.01, 0.02]))
    early = _series(tmp_path, "early", np.array([0.0, 1.0]), np.array([0.01, 0.02]))
    assert main(["compare", str(early), str(late), "--out", str(tmp_path / "c")]) == 2
    assert "column 't': the time ranges do not overlap" in capsys.readouterr().err
    assert main(["compare", str(a), str(a), "--tolerance", "x=-1"]) == 2
    assert "--tolerance expects" in capsys.readouterr().err


def test_bands_come_from_the_options_then_the_scene():
    scene = scenes.get("anchoring-mappings")
    bands = cmp.bands_for(scene, [("sigma_quadrature", cmp.Band(0.5, 0.1))])
    assert cmp.band_of(bands, "observables", "sigma_quadrature") == cmp.Band(0.5, 0.1)
    assert cmp.band_of(bands, "observables", "quartic_quadrature").rtol == QUADRATURE_TOL
    assert cmp.band_of(bands, "fe_ladder", "order").atol == ORDER_TOL
    assert cmp.band_of(bands, "fe_ladder", "value") == cmp.GENERIC


def test_a_value_missing_in_one_table_is_a_difference(runs, tmp_path, capsys):
    a = runs["mms-poisson-planar", 0]
    b = hand_written_copy(a, tmp_path / "blank")
    table = pd.read_csv(b / "tables" / "convergence.csv")
    table.loc[0, "error"] = np.nan  # written as an empty cell: "not applicable"
    table.to_csv(b / "tables" / "convergence.csv", index=False)
    argv = ["compare", str(a), str(b), "--out", str(tmp_path / "c"), "--json", "--no-figures"]
    assert main(argv) == 1
    beyond = [r for r in _json_lines(capsys) if not r["within"]]
    assert [(r["table"], r["observable"], r["max_abs"]) for r in beyond] == [("convergence", "error", None)]
    assert beyond[0]["worst_at"].startswith(" ".join(table.loc[0, ["case", "field", "norm"]]))


def test_from_time_leaves_out_an_initial_layer_and_says_so(tmp_path):
    """Two runs that differ only before t = 0.5 (by 10 %, beyond D's 3 % band): beyond their
    band over the whole overlap, within it from --from-time 0.5 on; the report names the start."""
    t = np.linspace(0.0, 4.0, 17)
    early = np.where(t < 0.5, 1.1, 1.0)
    a = _series(tmp_path, "a", t, 0.05 * np.exp(-t / 2))
    b = _series(tmp_path, "b", t, 0.05 * np.exp(-t / 2) * early)
    out = tmp_path / "c"
    assert main(["compare", str(a), str(b), "--out", str(out), "--no-figures"]) == 1
    assert main(["compare", str(a), str(b), "--out", str(out), "--no-figures", "--from-time", "0.5"]) == 0
    assert "compared from t = 0.5 on" in (out / "compare.md").read_text()
    with pytest.raises(SettingError, match="from-time"):
        cmp.compare([str(a), str(b)], t_from=float("nan"))
    with pytest.raises(ResultsError, match="do not overlap"):
        cmp.compare([str(a), str(b)], t_from=5.0)


def test_a_time_series_table_is_aligned_by_time_not_by_row(tmp_path):
    """The oblate drop of an axisymmetric retraction (tables/oblate.csv): two runs with different
    steps agree on a function linear in t; aligned by row they would not."""
    line = lambda t: -0.05 + 0.01 * t  # noqa: E731
    ta, tb = np.linspace(0.0, 4.0, 9), np.linspace(0.0, 4.0, 13)
    dirs = []
    for name, t in (("a", ta), ("b", tb)):
        obs = pd.DataFrame({"t": t, "D": -line(t), "volume": np.pi})
        oblate = pd.DataFrame({"t": t, "D": line(t), "volume": np.pi})
        params = {"tau_theory": 2.1875}
        run = Run("newtonian-retraction-axi", 0, params, obs, Cost(dofs=10), tables={"oblate": oblate})
        dirs.append(str(run.write(tmp_path / name)))
    c = cmp.compare(dirs)
    series = [a for a in c.aligned if a.table == "oblate"]
    assert series and len(series[0].x) == np.unique(np.concatenate([ta, tb])).size
    assert all(d.within and d.max_abs < 1e-15 for d in c.diffs if d.table == "oblate")
    assert cmp.is_series(pd.DataFrame({"t": [0.0, 1.0]}))
    assert not cmp.is_series(pd.DataFrame({"t": [1.0, 0.0]}))
