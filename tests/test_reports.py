"""The committed report lists exactly the registered scenes (regenerate with `make verify`), and
every failing check it records is one its scene declares a known failure, with the reason."""

import re
from pathlib import Path

from lcverify import scenes
from lcverify.report.tables import scene_status, verdict_table
from lcverify.scenes.base import Scene, Verdict

SUMMARY = Path(__file__).resolve().parent.parent / "reports" / "summary.md"
CHECK_ROW = re.compile(r"^\| \[([a-z0-9-]+)\]\([a-z0-9-]+\.md\) \| (.+) \| ([A-Z* ]+) \|$", re.M)


def test_committed_summary_matches_the_registry():
    text = SUMMARY.read_text()
    listed = set(re.findall(r"^\| \[([a-z0-9-]+)\]\(", text, flags=re.M))
    assert listed == set(scenes.names()), (
        f"reports/summary.md is stale: missing {sorted(set(scenes.names()) - listed)}, "
        f"no longer registered {sorted(listed - set(scenes.names()))}; run `make verify`"
    )
    assert "**FAIL**" not in text, "the committed report records a failing check"


def test_every_recorded_failure_is_a_declared_known_failure():
    rows = CHECK_ROW.findall(SUMMARY.read_text())
    assert rows, "no check rows found in reports/summary.md"
    for scene, check, status in rows:
        assert status in ("PASS", "KNOWN FAIL"), (scene, check, status)
        if status == "KNOWN FAIL":
            assert check.replace("\\|", "|") in scenes.get(scene).known_failures, (scene, check)


class _Toy(Scene):
    name = "toy"
    known_failures = {"b": "measured: b fails because ..."}

    def check_names(self, settings):
        return ["a", "b", "c"]

    def run(self, level, settings, progress=None, workdir=None):
        raise AssertionError("the toy scene is never run")

    def checks(self, run):
        raise AssertionError("the toy scene is never judged")


def test_known_failures_are_marked_and_explained_and_others_stay_failures():
    toy = _Toy()
    cases = (("a", True), ("b", False), ("c", False))
    ok, known, bad = (Verdict("toy", c, 1.0, 0.0, 0.0, p) for c, p in cases)
    assert [toy.status(v) for v in (ok, known, bad)] == ["PASS", "KNOWN FAIL", "**FAIL**"]
    assert scene_status(toy, [ok, known]) == "KNOWN FAIL (1 of 2 checks; check exits 1)"
    assert scene_status(toy, [ok, known, bad]) == "**FAIL**"
    table = verdict_table([ok, known], toy)
    assert "KNOWN FAIL" in table and "measured: b fails because" in table
