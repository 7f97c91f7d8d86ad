"""run.json's JSON Schema (format 2) and the reader agree; the suite writes what the schema asks;
a reference stated in the results is never the one judged against."""

import json
import shutil

import jsonschema
import pytest
from test_results_format import _doc_blocks

from lcverify import results_format as rf
from lcverify.cli import main
from lcverify.runs import read_run

SCHEMA = json.loads(rf.SCHEMA.read_text())


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    out = tmp_path_factory.mktemp("schema") / "run"
    assert main(["run", "mms-poisson-planar", "--out", str(out), "--quiet"]) == 0
    return out


def test_the_suite_writes_format_2_as_the_schema_says(written):
    meta = json.loads((written / "run.json").read_text())
    jsonschema.validate(meta, SCHEMA)
    assert meta["format"] == rf.FORMAT and meta["versions"]["scene"] == 1
    assert meta["code"]["hardware"]["cores"] >= 1 and meta["code"]["hardware"]["memory_gib"] > 0


def test_the_documented_example_meets_the_schema():
    jsonschema.validate(json.loads(_doc_blocks()["json"]), SCHEMA)


def _hardware(**changes):
    def edit(meta):
        meta["code"]["hardware"].update(changes)
        for k, v in changes.items():
            if v is None:
                del meta["code"]["hardware"][k]

    return edit


VIOLATIONS = {
    "no code": (lambda m: m.pop("code"), "field 'code.name'"),
    "no url": (lambda m: m["code"].pop("url"), "field 'code.url'"),
    "hardware a string": (lambda m: m["code"].update(hardware="16 cores"), "field 'code.hardware'"),
    "no cores": (_hardware(cores=None), "field 'code.hardware.cores'"),
    "zero cores": (_hardware(cores=0), "field 'code.hardware.cores'"),
    "memory a string": (_hardware(memory_gib="lots"), "field 'code.hardware.memory_gib'"),
    "no cpu": (_hardware(cpu=None), "field 'code.hardware.cpu'"),
    "level 1000": (lambda m: m.update(level=1000), "field 'level'"),
    "format 3": (lambda m: m.update(format="lcverify-results/3"), "field 'format'"),
    "versions.scene a string": (lambda m: m["versions"].update(scene="one"), "field 'versions.scene'"),
    "a bad checksum": (lambda m: m["files"].update({"observables.csv": "abc"}), "files.'observables.csv'"),
    "a steps count beyond int64": (lambda m: m["cost"].update(steps=2**70), "field 'cost.steps'"),
}


@pytest.mark.parametrize("case", list(VIOLATIONS))
def test_a_schema_violation_is_refused_by_the_reader_naming_the_field(written, tmp_path, capsys, case):
    edit, field = VIOLATIONS[case]
    d = shutil.copytree(written, tmp_path / "bad")
    meta = json.loads((d / "run.json").read_text())
    edit(meta)
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(meta, SCHEMA)
    (d / "run.json").write_text(json.dumps(meta))
    assert main(["check", "mms-poisson-planar", "--from", str(d)]) == 2
    err = capsys.readouterr().err
    assert field in err and len(err.strip().splitlines()) == 1, err


def test_results_of_another_scene_version_are_refused(written, tmp_path, capsys):
    d = shutil.copytree(written, tmp_path / "old")
    meta = json.loads((d / "run.json").read_text())
    meta["versions"]["scene"] = 7
    meta["versions"]["catalogue"]["poisson-planar"] = 1
    (d / "run.json").write_text(json.dumps(meta))
    assert main(["check", "mms-poisson-planar", "--from", str(d)]) == 2
    assert "field 'versions.scene': results of version 7" in capsys.readouterr().err


def test_an_edited_reference_is_judged_against_the_suites(tmp_path, capsys):
    blocks = _doc_blocks()
    meta = json.loads(blocks["json"])
    meta["parameters"]["tau_theory"] = 2.03  # "our decay time is the theory": the measured one
    (tmp_path / "run.json").write_text(json.dumps(meta))
    (tmp_path / "observables.csv").write_text(blocks["csv"])
    assert main(["check", meta["scene"], "--from", str(tmp_path), "--json"]) == 0
    verdicts = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    rate = next(v for v in verdicts if v.get("check") == "decay time of D against small-deformation theory")
    assert rate["reference"] == 2.0 and "tau_theory 2.03, not used" in rate["detail"]
    assert read_run(tmp_path).code["hardware"]["cores"] == 16
