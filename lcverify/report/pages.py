"""The report's pages: run the quick suite (or read its stored runs) and write
``reports/summary.md`` and ``reports/SCENE.md``."""

from __future__ import annotations

import time
from pathlib import Path

import pandas as pd

from lcverify import scenes
from lcverify.report.tables import markdown_table, scene_status, verdict_table
from lcverify.runs import provenance, read_run


def _fresh(stored: Path) -> None:
    """Remove a scene's checkpoints: the report runs every scene from its start, so that a state
    saved by an older version of the code is never resumed (checkpoints name the problem, not
    the code); and its field snapshots, so that none of an older run is left beside the new one."""
    for old in [*Path(stored).glob("checkpoint-*.npz"), *Path(stored).glob("fields/*.vtu")]:
        old.unlink()


def _run_and_store(name: str, level: int | None, stored: str) -> str:
    """Worker: run one scene at its report settings and write the Run (a separate process)."""
    scene = scenes.get(name)
    lvl = scene.check_level(scene.default_level if level is None else level)
    _fresh(stored)
    run = scene.run(lvl, scene.resolve(scene.report_settings), workdir=stored)
    _store(scene.stamped(run), stored)
    return name


def _store(run, stored) -> None:
    """Write the run, then remove its checkpoints: a finished run leaves none to resume."""
    from lcverify.outdir import remove_checkpoints

    run.write(stored)
    remove_checkpoints(stored)


def _run_in_workers(names, level, out: Path, jobs: int, progress) -> None:
    """Run the scenes in ``jobs`` worker processes, the slowest first (by their stored wall
    time), each with its share of the BLAS threads."""
    from concurrent.futures import as_completed

    from lcverify.pool import worker_pool

    def last_wall(name):
        try:
            return read_run(out / "data" / name).cost.wall_seconds
        except Exception:  # no or unreadable stored run: unknown cost, run it early
            return float("inf")

    ordered = sorted(names, key=last_wall, reverse=True)
    with worker_pool(jobs) as pool:
        futures = [pool.submit(_run_and_store, n, level, str(out / "data" / n)) for n in ordered]
        for done in as_completed(futures):
            name = done.result()
            if progress:
                progress(f"{name}: done")


def write_page(path: Path, scene, run, verdicts, out: Path, reproduce: str, title: str | None = None) -> Path:
    """One scene's page: what it checks, the cost, the verdicts, its figures, the command."""
    page = [
        f"# {title or scene.name}\n",
        scene.summary + "\n",
        f"Level {run.level}; cost: {run.cost.dofs} DOFs, {run.cost.steps} steps, "
        f"{run.cost.newton_iterations} Newton iterations, {run.cost.wall_seconds:.2f} s wall, "
        f"peak memory {run.cost.peak_memory_mb:.0f} MB ({memory_note(run)}).\n",
        "## Checks\n",
        verdict_table(verdicts, scene) + "\n",
    ]
    if hasattr(scene, "report_section"):
        page.append(scene.report_section(run, out))
    page.append(f"\nReproduce: `{reproduce}`\n")
    path.write_text("\n".join(page))
    return path


def memory_note(run) -> str:
    """What the peak memory of ``run`` is: its own (format 2 runs, VmHWM reset at the run's
    start) or, for runs stored in the earlier format, the lifetime maximum of the process."""
    if not str(run.code.get("name", "")).startswith("lcverify"):
        return "as the implementation measured it"
    if run.versions:
        return "the run's own: its process's peak from the start of the run"
    return "the lifetime maximum of the process that ran it: a run stored in format 1"


def write_report_from(out_dir: str | Path, dirs: list[str], progress=None) -> Path:
    """Pages for results directories of any code (``lcverify report --from DIR ...``): each is
    read as hostile input, judged by its scene, drawn, and listed in OUT/summary.md."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rows, sections = [], []
    for k, d in enumerate(dirs):
        run = read_run(d, scenes.names())
        scene = scenes.get(run.scene)
        scene.settings_of(run, f"{d}/run.json")
        scene.check_versions(run, f"{d}/run.json")
        verdicts = scene.judge(run)
        folder = out / f"{k:02d}-{run.scene}"  # its own figures/: two runs of one scene side by side
        (folder / "figures").mkdir(parents=True, exist_ok=True)
        page = f"{folder.name}/{run.scene}.md"
        code = f"{run.code.get('name', 'unknown')} {run.code.get('version', '')}".strip()
        write_page(
            out / page,
            scene,
            run,
            verdicts,
            folder,
            f"lcverify check {run.scene} --from {d}",
            f"{run.scene}: {d} ({code})",
        )
        sections.append(
            {
                "results": f"[{d}]({page})",
                "scene": run.scene,
                "code": code,
                "status": scene_status(scene, verdicts),
                "wall seconds": run.cost.wall_seconds,
            }
        )
        rows += [{"results": d, "check": v.check, "status": scene.status(v)} for v in verdicts]
        if progress:
            progress(f"{d}: {scene_status(scene, verdicts)}")
    lines = [
        "# lcverify: results judged\n",
        f"Generated {time.strftime('%Y-%m-%d %H:%M %Z')} by `lcverify report --from`.\n",
        markdown_table(pd.DataFrame(sections)) + "\n",
        "## Every check\n",
        markdown_table(pd.DataFrame(rows)) + "\n",
    ]
    summary = out / "summary.md"
    summary.write_text("\n".join(lines))
    return summary


def write_report(
    out_dir: str | Path,
    names: list[str],
    level: int | None = None,
    progress=None,
    reuse: bool = False,
    jobs: int = 1,
) -> Path:
    """Run each scene (or, with ``reuse``, read its stored run from out_dir/data/SCENE) and
    write the pages. ``jobs`` > 1 runs the scenes in that many worker processes first.

    The summary lists every registered scene: those in ``names`` as just run, the others from
    their stored runs under out_dir/data (their pages are left as they are), so regenerating a
    few scenes keeps the rest of the summary.
    """
    out = Path(out_dir)
    (out / "figures").mkdir(parents=True, exist_ok=True)
    if jobs > 1 and not reuse:
        _run_in_workers(names, level, out, jobs, progress)
        reuse = True  # every scene has just been stored: the pages read them back
    results = {}
    for name in names:
        scene = scenes.get(name)
        lvl = scene.check_level(scene.default_level if level is None else level)
        if progress:
            progress(f"{name} (level {lvl})")
        stored = out / "data" / name
        if reuse and (stored / "run.json").exists():
            run = read_run(stored)
            lvl = run.level
        else:
            _fresh(stored)
            run = scene.run(lvl, scene.resolve(scene.report_settings), progress=progress, workdir=str(stored))
            _store(scene.stamped(run), stored)
        verdicts = scene.judge(run)
        sets = "".join(f" --set {k}={v}" for k, v in scene.report_settings.items())
        reproduce = f"lcverify check {name} --level {lvl}{sets} --json"
        write_page(out / f"{name}.md", scene, run, verdicts, out, reproduce)
        results[name] = (verdicts, run.cost.wall_seconds)
    for name in scenes.names():  # the scenes not rerun: from their stored runs
        stored = out / "data" / name
        if name not in results and (stored / "run.json").exists():
            try:
                run = read_run(stored)
                results[name] = (scenes.get(name).judge(run), run.cost.wall_seconds)
            except (ValueError, KeyError) as exc:  # a run of an older scene: left out, and said
                if progress:
                    progress(f"{name}: stored run left out of the summary ({exc})")
    order = [n for n in scenes.names() if n in results] + [n for n in results if n not in scenes.names()]
    summary_rows, sections = [], []
    for name in order:
        verdicts, wall = results[name]
        scene = scenes.get(name) if name in scenes.names() else None
        for v in verdicts:
            summary_rows.append(
                {
                    "scene": f"[{name}]({name}.md)",
                    "check": v.check,
                    "status": (scene.status(v) if scene else ("PASS" if v.passed else "**FAIL**"))
                    + (" (sanity)" if getattr(v, "sanity", False) else ""),
                }
            )
        plain = "PASS" if all(v.passed for v in verdicts) else "**FAIL**"
        sections.append((name, scene_status(scene, verdicts) if scene else plain, wall))
    prov = provenance()
    lines = [
        "# lcverify verification summary\n",
        f"Generated {time.strftime('%Y-%m-%d %H:%M %Z')} by `make verify` (`lcverify report`).\n",
        "## Scenes\n",
        markdown_table(
            pd.DataFrame(
                [
                    {"scene": f"[{n}]({n}.md)", "status": status, "wall seconds": t}
                    for n, status, t in sections
                ]
            )
        )
        + "\n",
        "## Every check\n",
        markdown_table(pd.DataFrame(summary_rows)) + "\n",
        "## Provenance\n",
        markdown_table(pd.DataFrame([{"item": k, "value": v} for k, v in prov.items()])) + "\n",
    ]
    summary = out / "summary.md"
    summary.write_text("\n".join(lines))
    return summary
