"""One cell of the kill matrix: a scene run and judged under one mutant (or none), in its own process.

``python -m lcverify.mutants.job MUTANT SCENE LEVEL OUT.json`` (MUTANT ``none`` for the
unmutated baseline) writes a JSON object: mutant, scene, level, settings, status ("ok" or
"error"), the verdicts (check, passed, value, reference, detail), the error's one-line text and
the wall seconds. Exit status 0 whenever the file was written.
"""

from __future__ import annotations

import json
import math
import os
import sys
import time
import traceback
from pathlib import Path

BASELINE = "none"

#: settings of the matrix runs where a scene's report settings are more than a mutant needs: the
#: retraction scenes judge one rung, cahn 0.04 (their level-0 decay-time check), not the ladder
#: the energy budget of the full model two mobilities (its checks need two), the Saturn ring two
#: sizes (its trend needs two)
MATRIX_SETTINGS: dict[str, dict] = {
    "newtonian-retraction-axi": {"rungs": 1, "cahn": 0.04},
    "newtonian-retraction-planar": {"rungs": 1},
    "energy-budget-full": {"gammas": "0.05,0.0125"},
    "saturn-ring": {"sizes": "5,10"},
}


def settings_for(scene) -> dict:
    return {**scene.report_settings, **MATRIX_SETTINGS.get(scene.name, {})}


def split_column(column: str) -> tuple[str, dict]:
    """A matrix column, ``scene`` or ``scene[name=value,...]`` (a mutant that needs a regime the
    scene's own settings do not reach), as (scene name, the extra settings)."""
    name, _, rest = column.partition("[")
    extra = {}
    for item in rest.rstrip("]").split(","):
        if "=" in item:
            key, value = item.split("=", 1)
            extra[key.strip()] = value.strip()
    return name, extra


def _number(x):
    try:
        x = float(x)
    except (TypeError, ValueError):
        return None
    return x if math.isfinite(x) else None


def run_cell(mutant: str, column: str, level: int | None) -> dict:
    from lcverify import mutants, scenes

    scene_name, extra = split_column(column)
    scene = scenes.get(scene_name)
    level = scene.default_level if level is None else level
    overrides = {**settings_for(scene), **extra}
    record = {
        "mutant": mutant,
        "scene": column,
        "level": level,
        "settings": {k: str(v) for k, v in overrides.items()},
    }
    start = time.perf_counter()
    try:
        if mutant != BASELINE:
            os.environ[mutants.ENVIRONMENT] = mutant  # for the worker processes a scene spawns
            mutants.apply_from_environment()
        settings = scene.resolve(overrides)
        run = scene.run(level, settings)
        verdicts = scene.checks(run)
        record["status"] = "ok"
        record["verdicts"] = [
            {
                "check": v.check,
                "passed": bool(v.passed),
                "sanity": bool(getattr(v, "sanity", False)),
                "value": _number(v.value),
                "reference": _number(v.reference),
                "detail": str(v.detail)[:300],
            }
            for v in verdicts
        ]
    except Exception as exc:  # noqa: BLE001 - any failure of a mutated run is a result
        record["status"] = "error"
        last = traceback.extract_tb(exc.__traceback__)[-1] if exc.__traceback__ else None
        where = f" ({Path(last.filename).name}:{last.lineno})" if last else ""
        record["error"] = f"{type(exc).__name__}: {str(exc).splitlines()[0][:300] if str(exc) else ''}{where}"
        record["verdicts"] = []
    record["seconds"] = time.perf_counter() - start
    return record


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 4:
        print("usage: python -m lcverify.mutants.job MUTANT SCENE LEVEL OUT.json", file=sys.stderr)
        return 2
    mutant, scene, level, out = argv
    record = run_cell(mutant, scene, None if level == "default" else int(level))
    out = Path(out)
    tmp = out.with_suffix(".tmp")
    tmp.write_text(json.dumps(record, indent=1))
    tmp.replace(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
