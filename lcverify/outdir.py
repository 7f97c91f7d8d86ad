"""The output directory of a run (``--out DIR``): checked before the solve, locked while it runs.

:func:`claim` is entered before a scene runs and held until its files are written:

- DIR must be a directory we can write (created with its parents when absent): checked by
  writing a probe file, so an unusable ``--out`` (a file, /dev/null, a read-only folder, '')
  is refused in one line *before* the solve, not after it;
- a lock (``DIR/.lcverify.lock``, an exclusive ``flock``) keeps a second run out while the first
  writes: the second is refused at once, naming the directory;
- a DIR that already holds the results of another scene, level or setting is refused unless
  ``force``: rerunning the same scene and settings into it is allowed (that is how a killed run
  resumes from its checkpoints);
- ``restart`` removes the checkpoints a killed run left, so that the run starts over.

Why not write into a temporary sibling and rename it into place: DIR holds the lock and the
checkpoints a killed run resumes from, and a directory cannot be renamed atomically over a
non-empty one on POSIX. :meth:`lcverify.runs.Run.write` removes the old run.json first and
writes the new one last, listing the SHA-256 of every file; a directory left half-written or
mixed by a crash has no run.json or one whose checksums fail, and is refused when read.
"""

from __future__ import annotations

import contextlib
import errno
import fcntl
import os
from pathlib import Path

from lcverify.errors import SettingError

LOCK = ".lcverify.lock"
CHECKPOINTS = ("checkpoint-*.npz",)


def usable(out) -> Path:
    """Create ``out`` if needed and prove it writable, or refuse naming it; its Path."""
    if not str(out).strip():  # Path("") is the current directory
        raise SettingError(f"--out {str(out)!r}: name a directory")
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise SettingError(f"--out {out}: exists and is not a directory")
    try:
        out.mkdir(parents=True, exist_ok=True)
        probe = out / f".lcverify-probe-{os.getpid()}"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as exc:
        raise SettingError(f"--out {out}: cannot write there ({exc.strerror or exc})") from None
    return out


def _lock(out: Path):
    fd = os.open(out / LOCK, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError as exc:
        os.close(fd)
        if exc.errno in (errno.EAGAIN, errno.EACCES):
            raise SettingError(
                f"--out {out}: another run is writing into it (lock {out / LOCK}); wait for it or use "
                "another directory"
            ) from None
        raise
    os.ftruncate(fd, 0)
    os.write(fd, f"{os.getpid()}\n".encode())
    return fd


def _foreign(out: Path, scene: str, level: int, settings: dict) -> str | None:
    """Why the results already in ``out`` belong to another run, or None (none, or the same)."""
    from lcverify.results_format import ResultsError, read_json

    if not (out / "run.json").exists():
        return None
    try:
        meta = read_json(out / "run.json", root=out)
    except ResultsError:
        return "it holds a run.json that cannot be read"
    if meta.get("scene") != scene:
        return f"it holds results of scene {str(meta.get('scene'))[:60]!r}"
    if meta.get("level") != level:
        return f"it holds results of level {str(meta.get('level'))[:20]}"
    stored = meta.get("parameters") if isinstance(meta.get("parameters"), dict) else {}
    changed = sorted(k for k in settings if k in stored and stored[k] != settings[k])
    if changed:
        return f"it holds results of other settings ({', '.join(changed[:4])})"
    return None


def remove_checkpoints(out: str | Path) -> None:
    """Remove the checkpoints in ``out`` (a finished run's, or before a restart)."""
    for pattern in CHECKPOINTS:
        for path in Path(out).glob(pattern):
            path.unlink(missing_ok=True)


@contextlib.contextmanager
def locked(out):
    """``out`` made (if needed), proven writable and locked against a second writer; its Path."""
    out = usable(out)
    fd = _lock(out)
    try:
        yield out
    finally:
        os.close(fd)


@contextlib.contextmanager
def claim(out, scene: str, level: int, settings: dict, force: bool = False, restart: bool = False):
    """Hold ``out`` for one run of ``scene`` (see the module docstring); yields its Path (None
    for no ``out``)."""
    if out is None:
        yield None
        return
    with locked(out) as out:
        why = _foreign(out, scene, level, _jsonable(settings))
        if why and not force:
            raise SettingError(f"--out {out}: {why}; use another directory, or --force to replace them")
        if restart or (why and force):
            remove_checkpoints(out)
        yield out


def _jsonable(settings: dict) -> dict:
    import json

    return json.loads(json.dumps(settings, default=str))
