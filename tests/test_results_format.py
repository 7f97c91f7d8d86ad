"""Results directories: the metadata written, the documented example, and hostile input refused.

Every malformed input must be refused by both `lcverify check --from` and `lcverify compare`
with exit status 2 and one line naming the file and the offending field.
"""

import builtins
import json
import pickle
import re
from pathlib import Path

import pandas as pd
import pytest
from results_dirs import hand_written_copy

from lcverify import results_format as rf
from lcverify.cli import main
from lcverify.runs import read_run

DOC = Path(__file__).resolve().parent.parent / "docs" / "results_format.md"
SCENE = "anchoring-mappings"


@pytest.fixture(scope="module")
def stored(tmp_path_factory):
    out = tmp_path_factory.mktemp("runs") / "mappings"
    assert main(["run", SCENE, "--out", str(out), "--quiet"]) == 0
    return out


def test_run_json_records_code_units_and_cost(stored):
    meta = json.loads((stored / "run.json").read_text())
    assert meta["format"] == rf.FORMAT and meta["units"] == "nondimensional"
    assert set(rf.CODE_FIELDS) <= set(meta["code"]) and all(meta["code"][k] for k in rf.CODE_FIELDS)
    assert meta["cost"]["wall_seconds"] > 0 and meta["cost"]["dofs"] > 0
    run = read_run(stored)
    assert run.code == meta["code"] and run.units == "nondimensional"
    assert run.parameters == meta["parameters"]


def _doc_blocks():
    text = DOC.read_text()
    return {lang: re.search(rf"```{lang}\n(.*?)```", text, re.S)[1] for lang in ("json", "csv")}


def test_the_documented_example_is_accepted_and_passes(tmp_path, capsys):
    blocks = _doc_blocks()
    (tmp_path / "run.json").write_text(blocks["json"])
    (tmp_path / "observables.csv").write_text(blocks["csv"])
    run = read_run(tmp_path)
    assert run.code["name"] == json.loads(blocks["json"])["code"]["name"]
    assert main(["check", run.scene, "--from", str(tmp_path), "--json"]) == 0
    *verdicts, summary = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert len(verdicts) == 4 and all(v["passed"] for v in verdicts)


# --- damage: (what, function of the run dir, file named, field named) ---------------------------
def _csv_edit(name, edit):
    def damage(d):
        path = d / name
        path.write_text(edit(path.read_text()))

    return damage


def _cell(column, value):
    def edit(text):
        obs = pd.read_csv(pd.io.common.StringIO(text))
        obs[column] = obs[column].astype(object)
        obs.loc[0, column] = value
        return obs.to_csv(index=False)

    return edit


def _meta(**changes):
    def damage(d):
        meta = json.loads((d / "run.json").read_text())
        meta.update(changes)
        (d / "run.json").write_text(json.dumps(meta))

    return damage


def _truncate_json_in(field):
    def damage(d):
        text = (d / "run.json").read_text()
        (d / "run.json").write_text(text[: text.index(f'"{field}"') + len(field) + 8])

    return damage


def _truncate_csv_row(d):
    lines = (d / "observables.csv").read_text().splitlines()
    lines[1] = ",".join(lines[1].split(",")[:3])
    (d / "observables.csv").write_text("\n".join(lines) + "\n")


def _non_utf8(d):
    header, row, *rest = (d / "observables.csv").read_bytes().split(b"\n")
    cells = row.split(b",")
    k = header.split(b",").index(b"sigma_reference")
    cells[k] = cells[k][:1] + b"\xff\xfe" + cells[k][1:]
    (d / "observables.csv").write_bytes(b"\n".join([header, b",".join(cells), *rest]))


def _pickled(name):
    def damage(d):
        obj = json.loads((d / "run.json").read_text()) if name == "run.json" else pd.read_csv(d / name)
        (d / name).write_bytes(pickle.dumps(obj))

    return damage


def _huge(d):
    with open(d / "observables.csv", "r+b") as fh:
        fh.truncate(1 << 30)  # sparse: no gigabyte is written


def _time_backwards(d):
    obs = pd.read_csv(d / "observables.csv")
    later = obs.copy()
    later["t"] = obs["t"] - 1.0
    pd.concat([obs, later]).to_csv(d / "observables.csv", index=False)


def _duplicate_column(d):
    lines = (d / "observables.csv").read_text().splitlines()
    first = lines[0].split(",")
    lines = [line + "," + line.split(",")[first.index("sigma_reference")] for line in lines]
    (d / "observables.csv").write_text("\n".join(lines) + "\n")


def _drop_column(d):
    pd.read_csv(d / "observables.csv").drop(columns="sigma_quadrature").to_csv(
        d / "observables.csv", index=False
    )


DAMAGES = [
    ("missing column", _drop_column, "observables.csv", "sigma_quadrature"),
    (
        "NaN",
        _csv_edit("observables.csv", _cell("sigma_reference", "nan")),
        "observables.csv",
        "sigma_reference",
    ),
    (
        "Inf",
        _csv_edit("observables.csv", _cell("quartic_quadrature", "-inf")),
        "observables.csv",
        "quartic_quadrature",
    ),
    ("wrong units", _meta(units="SI"), "run.json", "'units'"),
    ("truncated CSV row", _truncate_csv_row, "observables.csv", "missing 'quartic_quadrature'"),
    ("JSON cut mid-way", _truncate_json_in("units"), "run.json", "'units'"),
    ("non-UTF-8 bytes", _non_utf8, "observables.csv", "'sigma_reference'"),
    ("pickle as run.json", _pickled("run.json"), "run.json", "pickle"),
    ("pickle as CSV", _pickled("observables.csv"), "observables.csv", "pickle"),
    ("1 GiB sparse file", _huge, "observables.csv", "64 MiB cap"),
    ("time not increasing", _time_backwards, "observables.csv", "column 't'"),
    ("duplicate column", _duplicate_column, "observables.csv", "'sigma_reference': appears twice"),
    ("unknown scene", _meta(scene="no-such-scene"), "run.json", "'scene'"),
    ("NaN in JSON", _meta(cost={"wall_seconds": float("nan")}), "run.json", "'wall_seconds'"),
    ("negative cost", _meta(cost={"dofs": -3}), "run.json", "'cost.dofs'"),
]


@pytest.mark.parametrize("command", ["check", "compare"])
@pytest.mark.parametrize("what,damage,filename,field", DAMAGES, ids=[d[0] for d in DAMAGES])
def test_malformed_results_exit_2_naming_file_and_field(
    stored, tmp_path, capsys, command, what, damage, filename, field
):
    bad = tmp_path / "bad"
    hand_written_copy(stored, bad)
    damage(bad)
    argv = (
        ["check", SCENE, "--from", str(bad), "--quiet"]
        if command == "check"
        else ["compare", str(stored), str(bad), "--out", str(tmp_path / "cmp"), "--no-figures"]
    )
    assert main(argv) == 2
    errors = [line for line in capsys.readouterr().err.splitlines() if line.startswith("lcverify: error:")]
    assert len(errors) == 1, errors
    assert str(bad) in errors[0] and filename in errors[0] and field in errors[0], errors[0]


def test_a_huge_file_is_refused_before_it_is_opened(stored, tmp_path, monkeypatch):
    bad = tmp_path / "bad"
    hand_written_copy(stored, bad)
    _huge(bad)

    def guarded_open(path, *args, **kwargs):
        assert Path(path).name != "observables.csv", "the reader opened a file above the cap"
        return builtins.open(path, *args, **kwargs)

    monkeypatch.setattr(rf, "open", guarded_open, raising=False)
    with pytest.raises(rf.ResultsError, match="above the 64 MiB cap"):
        read_run(bad)


def test_hostile_json_shapes(tmp_path):
    path = tmp_path / "run.json"
    for text, needle in (
        ('{"a": 1, "a": 2}', "field 'a': appears twice"),
        ("[" * 100000 + "]" * 100000, "nested 100000 deep, above the bound of 32"),
        ('{"cost": {"dofs": 1, "steps": NaN}}', "field 'steps'"),
        ('{"parameters": {"kappa": 1e999}}', "field 'kappa'"),
        ("[1, 2]", "expected a JSON object"),
    ):
        path.write_text(text)
        with pytest.raises(rf.ResultsError, match=re.escape(needle)):
            rf.read_json(path)


def test_a_folder_in_place_of_a_file_is_refused(stored, tmp_path):
    bad = tmp_path / "bad"
    hand_written_copy(stored, bad)
    (bad / "observables.csv").unlink()
    (bad / "observables.csv").mkdir()
    with pytest.raises(rf.ResultsError, match="observables.csv: cannot read: whole file: not a regular file"):
        read_run(bad)


def test_field_snapshots_with_meshio(stored, tmp_path):
    meshio = pytest.importorskip("meshio", reason="field snapshots need meshio (pip install meshio)")
    import numpy as np

    d = tmp_path / "with-fields"
    hand_written_copy(stored, d)
    (d / "fields").mkdir()
    points = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    phi = np.array([-1.0, 0.2, 1.0])
    meshio.write(d / "fields" / "phi_0.vtu", meshio.Mesh(points, [("triangle", [[0, 1, 2]])], {"phi": phi}))
    entry = {"t": 0.0, "file": "fields/phi_0.vtu"}
    _meta(snapshots=[entry])(d)
    run = read_run(d)
    assert run.snapshots == [entry]
    assert np.array_equal(rf.read_snapshot(d, run.snapshots[0]).point_data["phi"], phi)
    phi[1] = np.nan
    meshio.write(d / "fields" / "phi_0.vtu", meshio.Mesh(points, [("triangle", [[0, 1, 2]])], {"phi": phi}))
    with pytest.raises(rf.ResultsError, match="point data 'phi'"):
        rf.read_snapshot(d, entry)
    for bad in ("../outside.vtu", "/etc/passwd.vtu", "fields/phi.pkl"):
        _meta(snapshots=[{"t": 0.0, "file": bad}])(d)
        with pytest.raises(rf.ResultsError, match=r"field 'snapshots\[0\]'.file"):
            read_run(d)
