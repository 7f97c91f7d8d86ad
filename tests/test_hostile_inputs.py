"""Results directories, checkpoints and output folders under attack and under accident.

Every refusal is exit status 2 and one line naming the file (or option) and the field, with no
more than :data:`lcverify.results_format.EXCERPT` escaped characters of any file's content; a
verdict covers what its scene requires; a run killed with SIGKILL resumes to the same bits; two
runs into one ``--out`` cannot mix. The default run of this module stays under a minute: the one
solve it makes is a coarse planar retraction (about 6 s) run three times, concurrently and under
SIGKILL; the fuzzing with more examples is marked slow.
"""

from __future__ import annotations

import json
import os
import random
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from results_dirs import hand_written_copy

from lcverify import results_format as rf
from lcverify import scenes
from lcverify.cli import main
from lcverify.errors import SettingError
from lcverify.runs import read_run

ROOT = Path(__file__).resolve().parent.parent
SECRET = "root:$6$SECRETHASHSECRETHASH:19000:0:99999:7:::"
RETRACTION = "newtonian-retraction-planar"
CHEAP = [f"--set={k}" for k in ("cahn=0.2", "rungs=1", "cells_per_eps=1", "rtol=0.01", "domain_half=3")]


def refused(argv, capsys, *needles) -> str:
    """Run the CLI, expect exit 2 and one line holding every needle; that line."""
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    for needle in needles:
        assert needle in err[0], (needle, err[0])
    assert "SECRET" not in err[0]
    return err[0]


# --- results directories ----------------------------------------------------------------------
@pytest.fixture(scope="module")
def poisson(tmp_path_factory):
    """A stored mms-poisson-planar run (about a second)."""
    out = tmp_path_factory.mktemp("poisson") / "run"
    assert main(["run", "mms-poisson-planar", "--out", str(out), "--quiet"]) == 0
    return out


@pytest.fixture()
def secret(tmp_path):
    path = tmp_path / "shadow"
    path.write_text(SECRET + "\n")
    return path


@pytest.mark.parametrize("target", ["observables.csv", "tables/convergence.csv", "tables", "run.json"])
def test_a_symbolic_link_out_of_the_folder_is_refused_and_never_read(
    poisson, tmp_path, secret, capsys, target
):
    d = hand_written_copy(poisson, tmp_path / "linked")
    victim = d / target
    if victim.is_dir():
        shutil.rmtree(victim)
        (tmp_path / "elsewhere").mkdir()
        (tmp_path / "elsewhere" / "convergence.csv").write_text(SECRET)
        victim.symlink_to(tmp_path / "elsewhere")
    else:
        victim.unlink()
        victim.symlink_to(secret)
    refused(["check", "mms-poisson-planar", "--from", str(d)], capsys, "symbolic link")
    refused(["compare", str(poisson), str(d), "--out", str(tmp_path / "c")], capsys, "symbolic link")


def test_file_content_in_messages_is_short_and_escaped(poisson, tmp_path, capsys):
    d = hand_written_copy(poisson, tmp_path / "long")
    long_cell = "A" * 5000 + "\x1b[2J"
    (d / "observables.csv").write_text(f"t,err\n0.5,{long_cell}\n")
    line = refused(["check", "mms-poisson-planar", "--from", str(d)], capsys, "observables.csv", "'err'")
    assert "A" * (rf.EXCERPT + 1) not in line and "\x1b" not in line


@pytest.mark.parametrize(
    "cell, why",
    [
        ("1_0", "ASCII decimal"),
        ("\u0661\u0660", "ASCII decimal"),
        ("\uff11\uff10", "ASCII decimal"),
        ("nan", "finite"),
    ],
)
def test_numbers_are_ascii_decimal_only(poisson, tmp_path, capsys, cell, why):
    d = hand_written_copy(poisson, tmp_path / "digits")
    (d / "observables.csv").write_text(f"t,P1_L2_error\n0.5,{cell}\n")
    refused(["check", "mms-poisson-planar", "--from", str(d)], capsys, "'P1_L2_error', line 2", why)


def test_a_nul_byte_in_a_column_name_is_refused(poisson, tmp_path, capsys):
    d = hand_written_copy(poisson, tmp_path / "nul")
    (d / "observables.csv").write_text("t,bad\x00name\n0.5,1\n")
    refused(["check", "mms-poisson-planar", "--from", str(d)], capsys, "column #2", "control character")


def test_parsing_cost_is_bounded(poisson, tmp_path, capsys):
    d = hand_written_copy(poisson, tmp_path / "wide")
    n = 200_000
    (d / "observables.csv").write_text(
        ",".join(["t", *(f"c{k}" for k in range(n))]) + "\n" + "0," * n + "0\n"
    )
    refused(["check", "mms-poisson-planar", "--from", str(d)], capsys, "columns, above the bound of")


@pytest.mark.parametrize(
    "field, value, needle",
    [
        ("cost", {"steps": 10**400}, "field 'cost.steps'"),
        ("snapshots", [{"t": 10**400, "file": "fields/a.vtu"}], "field 'snapshots[0]'.t"),
        ("level", 99, "level = 99"),
        ("parameters", {"kappa": "1_0"}, "setting 'kappa'"),
        ("parameters", {"kappa": 1e9}, "setting 'kappa'"),
        ("parameters", {"coarsest_cells": 2.5}, "setting 'coarsest_cells'"),
    ],
)
def test_run_json_fields_are_validated_against_the_scene(poisson, tmp_path, capsys, field, value, needle):
    d = hand_written_copy(poisson, tmp_path / "meta")
    meta = json.loads((d / "run.json").read_text())
    meta[field] = {**meta[field], **value} if isinstance(value, dict) else value
    (d / "run.json").write_text(json.dumps(meta))
    refused(["check", "mms-poisson-planar", "--from", str(d)], capsys, "run.json", needle)


def test_a_folder_mixing_two_runs_is_refused(poisson, tmp_path, capsys):
    d = Path(shutil.copytree(poisson, tmp_path / "mixed"))
    header, row = (d / "observables.csv").read_text().splitlines()
    (d / "observables.csv").write_text(f"{header}\n{row.replace('0.0,', '0.25,', 1)}\n")  # another run's
    refused(["check", "mms-poisson-planar", "--from", str(d)], capsys, "observables.csv", "SHA-256")


def test_a_ladder_missing_its_P2_rows_fails(poisson, tmp_path, capsys):
    d = hand_written_copy(poisson, tmp_path / "noP2")
    table = d / "tables" / "convergence.csv"
    rows = table.read_text().splitlines()
    table.write_text("\n".join([rows[0], *(r for r in rows[1:] if not r.startswith("P2,"))]) + "\n")
    assert main(["check", "mms-poisson-planar", "--from", str(d)]) == 1
    out = capsys.readouterr().out
    assert "FAIL  P2 L2 order" in out and "FAIL  coverage" in out and "'P2', u L2: 0 of 4 rungs" in out


def test_a_ladder_cut_short_fails(poisson, tmp_path, capsys):
    d = hand_written_copy(poisson, tmp_path / "short")
    table = d / "tables" / "convergence.csv"
    rows = table.read_text().splitlines()
    keep = [r for r in rows[1:] if not (r.startswith("P1,") and ",0.03125" in r)]
    table.write_text("\n".join([rows[0], *keep]) + "\n")
    assert main(["check", "mms-poisson-planar", "--from", str(d)]) == 1
    assert "'P1', u L2: 3 of 4 rungs" in capsys.readouterr().out


def test_configs_that_name_nothing_are_refused(capsys):
    refused(["check", "mms-chns-planar", "--set", "configs=,,,"], capsys, "setting 'configs'", "names no")
    refused(["check", "mms-chns-planar", "--set", "configs=base,base"], capsys, "twice")


def test_a_compare_without_common_points_fails(poisson, tmp_path, capsys):
    d = hand_written_copy(poisson, tmp_path / "other")
    table = d / "tables" / "convergence.csv"
    rows = table.read_text().splitlines()
    table.write_text("\n".join([rows[0], *(r.replace("P1,", "Q1,").replace("P2,", "Q2,") for r in rows[1:])]))
    assert main(["compare", str(poisson), str(d), "--out", str(tmp_path / "c"), "--no-figures"]) == 1
    err = capsys.readouterr().err
    assert "covers 0 of the 16 rows" in err and "rows compared 1 of 17" in err


def test_a_compare_against_a_single_time_row_fails(tmp_path, capsys):
    a, b = tmp_path / "a", tmp_path / "b"
    for d, times in ((a, np.linspace(0, 1, 11)), (b, [0.0])):
        d.mkdir()
        (d / "run.json").write_text(json.dumps({"scene": "shear-uniform", "level": 0, "parameters": {}}))
        (d / "observables.csv").write_text("t,x\n" + "".join(f"{t},{t}\n" for t in times))
    assert main(["compare", str(a), str(b), "--out", str(tmp_path / "c"), "--no-figures"]) == 1
    assert "covers 1 of the 11 rows" in capsys.readouterr().err


# --- options ----------------------------------------------------------------------------------
def test_options_that_cannot_apply_are_refused(poisson, tmp_path, capsys):
    refused(["check", "mms-poisson-planar", "--set", "kappa=1", "--set", "kappa=2"], capsys, "given twice")
    refused(
        ["check", "mms-poisson-planar", "--from", str(poisson), "--level", "3", "--set", "kappa=2"],
        capsys,
        "--set, --level",
    )
    refused(["run", "mms-poisson-planar", "--out", ""], capsys, "--out ''")
    refused(["check", "mms-poisson-planar", "--set", "kappa=1_0"], capsys, "setting 'kappa'", "ASCII")


def test_an_unusable_out_is_refused_before_solving(tmp_path, capsys, monkeypatch):
    def no_solve(*args, **kwargs):
        raise AssertionError("the scene ran before --out was checked")

    monkeypatch.setattr(type(scenes.get("mms-poisson-planar")), "run", no_solve)
    (tmp_path / "file").write_text("")
    refused(["run", "mms-poisson-planar", "--out", str(tmp_path / "file")], capsys, "not a directory")
    refused(["run", "mms-poisson-planar", "--out", "/dev/null"], capsys, "not a directory")
    refused(["compare", "a", "b", "--out", "/dev/null"], capsys, "not a directory")
    refused(
        ["report", "--scenes", "mms-poisson-planar", "--out", str(tmp_path / "file")],
        capsys,
        "not a directory",
    )
    if os.geteuid() != 0:  # root writes anywhere
        (tmp_path / "ro").mkdir(mode=0o555)
        refused(["run", "mms-poisson-planar", "--out", str(tmp_path / "ro")], capsys, "cannot write")


def test_another_scenes_results_are_not_overwritten(poisson, tmp_path, capsys):
    d = Path(shutil.copytree(poisson, tmp_path / "taken"))
    refused(["run", "anchoring-mappings", "--out", str(d)], capsys, "scene 'mms-poisson-planar'", "--force")
    refused(["run", "mms-poisson-planar", "--set", "kappa=2", "--out", str(d)], capsys, "other settings")
    assert read_run(d).scene == "mms-poisson-planar"
    assert main(["run", "mms-poisson-planar", "--set", "kappa=2", "--out", str(d), "--force", "--quiet"]) == 0
    assert read_run(d).parameters["kappa"] == 2.0


def test_result_files_are_readable_by_others(poisson):
    for path in [poisson / "run.json", poisson / "observables.csv", poisson / "tables" / "convergence.csv"]:
        assert path.stat().st_mode & 0o777 == 0o644, path


# --- hypothesis: no input reaches a traceback --------------------------------------------------
text = st.text(st.characters(codec="utf-8", exclude_categories=("Cs",)), max_size=30)


@settings(max_examples=80)
@given(name=st.sampled_from(["kappa", "coarsest_cells", "dt_coarsest", "solver", "nope"]), value=text)
def test_any_set_value_is_taken_or_refused_by_name(name, value):
    scene = scenes.get("mms-poisson-planar")
    try:
        settings_ = scene.resolve({name: value})
    except SettingError as exc:
        assert repr(name) in str(exc) and "\n" not in str(exc)
        return
    s = scene.settings[name]
    v = settings_[name]
    assert type(v) is type(s.default)
    assert s.low is None or s.low <= v <= s.high


@settings(max_examples=80)
@given(cells=st.lists(st.lists(text, min_size=1, max_size=4), min_size=1, max_size=5))
def test_any_csv_is_read_or_refused_in_one_line(tmp_path_factory, cells):
    path = tmp_path_factory.mktemp("csv") / "t.csv"
    path.write_text("\n".join(",".join(row) for row in cells), encoding="utf-8")
    try:
        rf.read_csv(path)
    except rf.ResultsError as exc:
        assert "\n" not in str(exc) and str(path) in str(exc)


# --- checkpoints, SIGKILL and two writers ------------------------------------------------------
def _cli(out, *extra):
    env = {**os.environ, "OMP_NUM_THREADS": "1", "PYTHONPATH": str(ROOT)}
    argv = [sys.executable, "-m", "lcverify", "run", RETRACTION, *CHEAP, "--out", str(out), "--quiet", *extra]
    return subprocess.Popen(
        argv, cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )


@pytest.fixture(scope="module")
def two_writers(tmp_path_factory):
    """Two runs started into one --out: (the folder, the second run's exit status and stderr)."""
    out = tmp_path_factory.mktemp("shared") / "out"
    first = _cli(out)
    deadline = time.time() + 60
    while not (out / ".lcverify.lock").exists() and time.time() < deadline:
        time.sleep(0.05)
    second = _cli(out)
    err2 = second.communicate(timeout=120)[1]
    assert first.wait(timeout=300) == 0, first.stderr.read()
    return out, second.returncode, err2


def test_two_runs_into_one_out_one_is_refused_the_other_complete(two_writers, capsys):
    out, status, err = two_writers
    assert status == 2 and "another run is writing into it" in err and len(err.strip().splitlines()) == 1
    run = read_run(out)  # checksums hold: one run's files only
    assert run.scene == RETRACTION and not list(out.glob("checkpoint-*.npz"))  # the finished run's removed
    assert main(["check", RETRACTION, "--from", str(out)]) in (0, 1)  # judged, not refused
    assert "coverage" not in capsys.readouterr().out


@pytest.fixture(scope="module")
def killed(tmp_path_factory):
    """A run killed with SIGKILL once its first checkpoint exists (plus a random delay), its
    checkpoint kept aside, then rerun to the end: (the folder, the checkpoint's copy)."""
    out = tmp_path_factory.mktemp("killed") / "out"
    proc = _cli(out)
    deadline = time.time() + 120
    while not list(out.glob("checkpoint-*.npz")) and time.time() < deadline and proc.poll() is None:
        time.sleep(0.02)
    time.sleep(random.uniform(0.0, 0.5))
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert proc.returncode == -signal.SIGKILL, "the run finished before it could be killed"
    (ckpt,) = out.glob("checkpoint-*.npz")
    kept = Path(shutil.copy(ckpt, out.parent / "kept.npz"))
    assert _cli(out).wait(timeout=300) == 0
    return out, kept, ckpt.name


def test_a_run_killed_mid_way_resumes_to_the_same_bits(killed, two_writers):
    out, _, _ = killed
    resumed, whole = read_run(out), read_run(two_writers[0])
    assert resumed.parameters["resumed_from_checkpoint"] and not whole.parameters["resumed_from_checkpoint"]
    assert resumed.observables.columns.equals(whole.observables.columns)
    assert np.array_equal(resumed.observables.to_numpy(), whole.observables.to_numpy())


def _rewrite(src: Path, dst: Path, **changes) -> None:
    """A copy of checkpoint ``src`` with entries changed and a valid checksum (None: removed)."""
    from reference_solver.common.checkpoint import _checksum

    with np.load(src) as data:
        entries = {k: data[k] for k in data.files}
    for k, v in changes.items():
        if v is None:
            entries.pop(k)
        else:
            entries[k] = v(entries[k]) if callable(v) else v
    entries.pop("checksum")
    entries["checksum"] = np.array(_checksum(entries))
    np.savez(dst, **entries)


def _flip(src, dst):
    data = bytearray(src.read_bytes())
    data[len(data) // 2] ^= 0xFF
    dst.write_bytes(bytes(data))


DAMAGE = {
    "truncated": lambda s, d: d.write_bytes(s.read_bytes()[: s.stat().st_size // 2]),
    "emptied": lambda s, d: d.write_bytes(b""),
    "byte-flipped": _flip,
    "key-less": lambda s, d: _rewrite(s, d, past=None),
    "NaN": lambda s, d: _rewrite(
        s, d, past=lambda a: np.where(np.arange(a.size).reshape(a.shape) == 7, np.nan, a)
    ),
    "beyond t_end": lambda s, d: _rewrite(s, d, t=np.array(1e6)),
    "foreign": lambda s, d: _rewrite(s, d, problem=np.array("0" * 64)),
    "other format": lambda s, d: _rewrite(s, d, format=np.array("lcverify-checkpoint/1")),
}
WHY = {
    "truncated": "damaged",
    "emptied": "damaged",
    "byte-flipped": "damaged",
    "key-less": "entry 'past' is missing",
    "NaN": "entry 'past' holds NaN",
    "beyond t_end": "lies outside this run's",
    "foreign": "another problem",
    "other format": "format",
}


@pytest.mark.parametrize("damage", list(DAMAGE))
def test_a_damaged_checkpoint_is_refused_with_the_fix(killed, tmp_path, capsys, damage):
    out, kept, name = killed
    d = tmp_path / "out"
    d.mkdir()
    DAMAGE[damage](kept, d / name)
    line = refused(
        ["run", RETRACTION, *CHEAP, "--out", str(d), "--quiet"], capsys, name, WHY[damage], "--restart"
    )
    assert len(line) < 400


def test_restart_starts_over_past_a_damaged_checkpoint(killed, tmp_path):
    out, kept, name = killed
    d = tmp_path / "out"
    d.mkdir()
    DAMAGE["byte-flipped"](kept, d / name)
    assert main(["run", RETRACTION, *CHEAP, "--out", str(d), "--quiet", "--restart"]) == 0
    assert not list(d.glob("checkpoint-*.npz")) and not read_run(d).parameters["resumed_from_checkpoint"]


# --- random damage: judged (0, 1) or refused (2) in one line, never a traceback -----------------
TOKENS = [
    "nan",
    "1e999",
    "-inf",
    "\u0661",
    "\uff11",
    "1_0",
    "\x00",
    "",
    "abc",
    str(10**400),
    '"',
    "P2",
    "1e-400",
]
FILES = ["run.json", "observables.csv", "tables/convergence.csv"]


def _damage(rng: random.Random, d: Path) -> str:
    path = d / rng.choice(FILES)
    data = path.read_bytes()
    kind = rng.choice(["truncate", "flip", "insert", "drop line", "repeat line", "token"])
    k = rng.randrange(max(1, len(data)))
    if kind == "truncate":
        data = data[:k]
    elif kind == "flip":
        data = data[:k] + bytes([data[k] ^ (1 << rng.randrange(8))]) + data[k + 1 :] if data else data
    elif kind == "insert":
        data = data[:k] + rng.choice(TOKENS).encode() + data[k:]
    else:
        lines = data.split(b"\n")
        j = rng.randrange(len(lines))
        if kind == "drop line":
            del lines[j]
        elif kind == "repeat line":
            lines.insert(j, lines[j])
        else:
            cells = lines[j].split(b",")
            cells[rng.randrange(len(cells))] = rng.choice(TOKENS).encode()
            lines[j] = b",".join(cells)
        data = b"\n".join(lines)
    path.write_bytes(data)
    return f"{kind} in {path.name}"


def _judged_or_refused(argv, capsys, what):
    status = main(argv)
    captured = capsys.readouterr()
    assert status in (0, 1, 2), what
    if status == 2:
        lines = captured.err.strip().splitlines()
        assert len(lines) == 1 and len(lines[0]) < 600, (what, lines)


def _random_damage(poisson, tmp_path, capsys, seed):
    rng = random.Random(seed)
    d = hand_written_copy(poisson, tmp_path / f"d{seed}")
    what = [_damage(rng, d) for _ in range(rng.randint(1, 3))]
    _judged_or_refused(["check", "mms-poisson-planar", "--from", str(d)], capsys, what)
    _judged_or_refused(
        ["compare", str(poisson), str(d), "--out", str(tmp_path / "c"), "--no-figures"], capsys, what
    )


@pytest.mark.parametrize("seed", range(40))
def test_random_damage_is_judged_or_refused(poisson, tmp_path, capsys, seed):
    _random_damage(poisson, tmp_path, capsys, seed)


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(40, 2040))
def test_random_damage_is_judged_or_refused_thoroughly(poisson, tmp_path, capsys, seed):
    _random_damage(poisson, tmp_path, capsys, seed)
