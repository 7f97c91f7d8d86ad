"""``lcverify sweep SCENE --set NAME=v1,v2 [--set OTHER=a,b]``: a scene over a grid of settings.

The points are the Cartesian product of the listed values (a value itself holding a comma
cannot be swept). Every point is validated by the scene's settings before any worker starts;
each runs in a worker process (``spawn`` context) and writes its Run to
``OUT/<name=value,...>/``, which is also its checkpoint folder. ``OUT/sweep.csv`` collects one
row per point: the swept settings, the status (``ran``, ``stored`` or ``error``), the checks
passed and failed, each check's value, the headline observables (a scene's optional
``headline_observables``, else every observable at the last output time) and the wall seconds.
A rerun reuses every point whose run.json reads back valid with the same level and swept
values, so an interrupted sweep resumes where it stopped.
"""

from __future__ import annotations

import itertools
import os
import re
import sys
from concurrent.futures import as_completed
from pathlib import Path

import pandas as pd

from lcverify import scenes
from lcverify.errors import SettingError
from lcverify.outdir import locked
from lcverify.pool import worker_pool


def default_workers() -> int:
    return min(2, os.cpu_count() or 1)


def parse_grid(items: list[str]) -> dict[str, list[str]]:
    """--set NAME=v1,v2 items as {name: [texts]} (one value is a fixed setting)."""
    grid: dict[str, list[str]] = {}
    for item in items or []:
        name, sep, values = item.partition("=")
        name = name.strip()
        texts = [v.strip() for v in values.split(",")]
        if not sep or not name or not all(texts):
            raise SettingError(f"--set expects NAME=VALUE[,VALUE...], got {item!r}")
        if name in grid:
            raise SettingError(f"--set {name}: given twice; list every value in one --set")
        grid[name] = texts
    if not grid:
        raise SettingError("sweep needs at least one --set NAME=v1,v2,...")
    return grid


def _text(value) -> str:
    return repr(value) if isinstance(value, float) else str(value)


def points(scene, grid: dict[str, list[str]]) -> list[tuple[str, dict]]:
    """(folder name, typed overrides) per point, every value checked by the scene's settings."""
    typed = {}
    for name, texts in grid.items():
        values = [scene.resolve({name: t})[name] for t in texts]  # unknown name, bad value: SettingError
        dupes = sorted({_text(v) for v in values if values.count(v) > 1})
        if dupes:
            raise SettingError(f"--set {name}: value {dupes[0]} listed twice")
        typed[name] = values
    out = []
    for combo in itertools.product(*typed.values()):
        overrides = dict(zip(typed, combo))
        scene.resolve(overrides)
        label = ",".join(f"{k}={_text(v)}" for k, v in overrides.items())
        out.append((re.sub(r"[^A-Za-z0-9_.,:=+-]", "_", label), overrides))
    folders = [f for f, _ in out]
    if len(set(folders)) != len(folders):
        raise SettingError("two sweep points map to one folder name; use plainer values")
    return out


def row(scene, run, overrides: dict, status: str, folder: str) -> dict:
    """One sweep.csv row: settings, status, verdicts, headline observables, wall seconds."""
    verdicts = scene.judge(run)
    failed = [v.check for v in verdicts if not v.passed]
    last = run.observables.iloc[-1]
    headline = getattr(scene, "headline_observables", None) or [c for c in run.observables if c != "t"]
    return {
        **{k: _text(v) for k, v in overrides.items()},
        "level": run.level,
        "status": status,
        "checks_passed": len(verdicts) - len(failed),
        "checks_failed": len(failed),
        "failed_checks": "; ".join(failed),
        **{f"check: {v.check}": v.value for v in verdicts},
        **{f"{c} (t = {last.t:g})": last[c] for c in headline if c in last},
        "wall_seconds": run.cost.wall_seconds,
        "dir": folder,
    }


def run_point(scene_name: str, level: int, overrides: dict, out_dir: str, folder: str) -> dict:
    """Worker: run one point, write its Run to out_dir/folder, return its row."""
    scene = scenes.get(scene_name)
    from lcverify.outdir import remove_checkpoints

    where = str(Path(out_dir) / folder)
    run = scene.run(level, scene.resolve(overrides), progress=None, workdir=where)
    scene.stamped(run).write(where)
    remove_checkpoints(where)
    return row(scene, run, overrides, "ran", folder)


def stored(scene, level: int, overrides: dict, point_dir: Path):
    """The valid stored Run of this point, or (None, why not)."""
    from lcverify.runs import read_run

    if not (point_dir / "run.json").exists():
        return None, ""
    try:
        run = read_run(point_dir)
    except ValueError as exc:
        return None, f"stored run unreadable ({exc}); rerunning"
    swept = {k: run.parameters.get(k) for k in overrides}
    if run.scene != scene.name or run.level != level or swept != overrides:
        return None, f"stored run is {run.scene} level {run.level} {swept}; rerunning"
    return run, ""


def sweep(scene_name: str, grid, level=None, workers=None, out_dir="sweep-out", say=None) -> tuple[Path, int]:
    """Run (or reuse) every point; write OUT/sweep.csv; return (its path, points that failed)."""
    say = say or (lambda msg: print(msg, file=sys.stderr, flush=True))
    scene = scenes.get(scene_name)
    level = scene.check_level(scene.default_level if level is None else level)
    workers = default_workers() if workers is None else workers
    if not isinstance(workers, int) or workers < 1:
        raise SettingError(f"--workers = {workers!r}: must be at least 1")
    todo = points(scene, grid)  # everything validated before a worker starts
    with locked(out_dir) as out:  # usable, and no second sweep writing into it
        return _sweep(scene, level, workers, todo, out, say)


def _sweep(scene, level, workers, todo, out, say):
    rows: dict[str, dict] = {}
    pending = []
    for folder, overrides in todo:
        run, why = stored(scene, level, overrides, out / folder)
        if run is None:
            if why:
                say(f"  {folder}: {why}")
            pending.append((folder, overrides))
        else:
            rows[folder] = row(scene, run, overrides, "stored", folder)
            say(f"[stored] {folder}: {_verdict_text(rows[folder])}")
    say(f"{scene.name}: {len(todo)} points, {len(todo) - len(pending)} stored, {len(pending)} to run")
    if pending:
        _run_pending(scene, level, pending, min(workers, len(pending)), out, rows, todo, say)
    table = _write_table(out, rows, todo)
    return table, sum(r["status"] == "error" for r in rows.values())


def _run_pending(scene, level, pending, workers, out, rows, todo, say):
    with worker_pool(workers) as pool:
        futures = {
            pool.submit(run_point, scene.name, level, overrides, str(out), folder): (folder, overrides)
            for folder, overrides in pending
        }
        try:
            _collect(futures, level, out, rows, todo, say)
        except KeyboardInterrupt:
            pool.shutdown(wait=False, cancel_futures=True)  # finished points stay stored: rerun resumes
            raise


def _collect(futures, level, out, rows, todo, say):
    for k, future in enumerate(as_completed(futures), 1):
        folder, overrides = futures[future]
        try:
            rows[folder] = future.result()
        except Exception as exc:  # a point's failure is recorded; the others go on
            rows[folder] = {**{n: _text(v) for n, v in overrides.items()}, "level": level}
            rows[folder].update({"status": "error", "error": f"{type(exc).__name__}: {exc}", "dir": folder})
        say(f"[{k}/{len(futures)}] {folder}: {_verdict_text(rows[folder])}")
        _write_table(out, rows, todo)


def _verdict_text(r: dict) -> str:
    if r["status"] == "error":
        return f"ERROR {r['error']}"
    total = r["checks_passed"] + r["checks_failed"]
    return f"{r['checks_passed']}/{total} checks passed ({r['wall_seconds']:.2f} s)"


def _write_table(out: Path, rows: dict, todo) -> Path:
    from lcverify.runs import atomic_write

    table = pd.DataFrame([rows[f] for f, _ in todo if f in rows])
    path = out / "sweep.csv"
    atomic_write(path, table.to_csv(index=False))
    return path
