"""Markdown tables: of a data frame, of a scene's verdicts, and a scene's line in the summary."""

from __future__ import annotations

import pandas as pd


def markdown_table(df: pd.DataFrame, float_format: str = "{:.4g}") -> str:
    """A GitHub-flavoured Markdown table of ``df``."""

    def cell(v):
        if isinstance(v, float):
            return "" if pd.isna(v) else float_format.format(v)
        return str(v).replace("|", "\\|")

    head = "| " + " | ".join(map(str, df.columns)) + " |"
    rule = "|" + "|".join("---" for _ in df.columns) + "|"
    rows = ["| " + " | ".join(cell(v) for v in row) + " |" for row in df.itertuples(index=False)]
    return "\n".join([head, rule, *rows])


def verdict_table(verdicts, scene=None) -> str:
    """The verdicts as a table; with ``scene``, its known failures are marked and explained."""
    df = pd.DataFrame(
        [
            {
                "check": v.check,
                "value": v.value,
                "reference": v.reference,
                "tolerance": v.tolerance,
                "status": (scene.status(v) if scene else ("PASS" if v.passed else "**FAIL**"))
                + (" (sanity)" if getattr(v, "sanity", False) else ""),
                "detail": v.detail,
            }
            for v in verdicts
        ]
    )
    table = markdown_table(df)
    known = [v for v in verdicts if scene and scene.status(v) == "KNOWN FAIL"]
    if known:
        table += "\n\nKnown failures of the reference solver (measured, not yet fixed):\n\n" + "\n".join(
            f"- *{v.check}*: {scene.known_failures[v.check]}" for v in known
        )
    return table


def scene_status(scene, verdicts) -> str:
    """A scene's line in the summary: PASS, KNOWN FAIL (every failure a known one, with its
    reason on the scene's page; ``lcverify check`` still exits 1), or **FAIL**."""
    marks = [scene.status(v) for v in verdicts]
    if "**FAIL**" in marks:
        return "**FAIL**"
    known = marks.count("KNOWN FAIL")
    return f"KNOWN FAIL ({known} of {len(marks)} checks; check exits 1)" if known else "PASS"
