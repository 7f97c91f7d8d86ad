"""``lcverify describe SCENE``: what a scene solves, its settings, its checks and what it costs.

The settings come from the scene's declaration (default, range or choices, meaning); the checks
from ``check_names`` at the default settings, each with its kind (judged, sanity, known
failure). Tolerances and cost are those of the report's stored run (``reports/data/SCENE``,
written by ``make verify``) when there is one: a scene declares its tolerances in its module,
and the stored run is where they were last applied.
"""

from __future__ import annotations

import inspect
import textwrap
from pathlib import Path

from lcverify import scenes
from lcverify.results_format import hardware_text

REPORTS = Path(__file__).resolve().parent.parent / "reports" / "data"


def _range(s) -> str:
    if s.choices is not None:
        return "one of " + ", ".join(map(str, s.choices))
    if s.low is not None or s.high is not None:
        low = "" if s.low is None else f"{s.low:g} <= "
        high = "" if s.high is None else f" <= {s.high:g}"
        return f"{low}value{high}"
    return type(s.default).__name__


def _stored(name: str, reports: Path):
    """The report's stored run of this scene and its verdicts by check, or (None, {})."""
    from lcverify.runs import read_run

    try:
        run = read_run(reports / name, scenes.names())
        return run, {v.check: v for v in scenes.get(name).judge(run)}
    except (OSError, ValueError, KeyError):
        return None, {}


def describe(name: str, reports: Path = REPORTS) -> str:
    """The description of scene ``name`` as Markdown text."""
    scene = scenes.get(name)
    doc = inspect.getdoc(inspect.getmodule(type(scene))) or ""
    lines = [f"# {scene.name}", "", scene.summary, ""]
    if doc:
        lines += [textwrap.shorten(doc.split("\n\n")[0], 600), ""]
    lines += [
        f"levels 0..{scene.max_level} (default {scene.default_level}); "
        f"problem kind: {scene.problem_kind or 'none (checks the model itself)'}",
        "",
        "## Settings (--set NAME=VALUE)",
        "",
        "| setting | default | allowed | meaning |",
        "|---|---|---|---|",
    ]
    for key, s in scene.settings.items():
        lines.append(f"| {key} | {s.default!r} | {_range(s)} | {s.doc} |")
    run, verdicts = _stored(name, reports)
    lines += ["", "## Checks", "", "| check | kind | tolerance (stored run) |", "|---|---|---|"]
    for check in scene.check_names(scene.resolve()):
        kind = (
            "known failure"
            if check in scene.known_failures
            else ("sanity" if check in scene.sanity_checks else "judged")
        )
        v = verdicts.get(check)
        lines.append(f"| {check} | {kind} | {'' if v is None else f'{v.tolerance:.3g}'} |")
    lines += ["", "## Cost", ""]
    if run is None:
        lines.append("no stored run under reports/data: run `lcverify report --scenes " + name + "`")
    else:
        lines.append(
            f"level {run.level} at the report's settings {scene.report_settings or '(defaults)'}: "
            f"{run.cost.wall_seconds:.1f} s wall, {run.cost.dofs} DOFs, {run.cost.steps} steps "
            f"({hardware_text(run.code.get('hardware', ''))})"
        )
    return "\n".join(lines) + "\n"
