"""Checkpoint files: versioned, checksummed, tied to the problem they belong to.

A checkpoint is an ``.npz`` archive (``np.savez``, no pickles) of named float arrays and
JSON strings, plus three entries this module owns:

- ``format``: :data:`FORMAT`, refused when different (an older or newer layout);
- ``problem``: the SHA-256 of the problem and discretisation (the caller's key): a checkpoint
  of another problem, even under the right file name, is refused;
- ``checksum``: the SHA-256 over every other entry's name, dtype, shape and bytes: a flipped
  byte, a truncated or emptied file, or an entry removed is refused.

Every refusal is a :class:`~lcverify.errors.CheckpointError`, one line naming the file, what is
wrong and the fix (``--restart`` starts over). Writes are atomic (a temporary name, then a
rename), so a kill during the write leaves the previous checkpoint whole.
"""

from __future__ import annotations

import hashlib
import json
import os
import zipfile
import zlib

import numpy as np

from lcverify.errors import CheckpointError

FORMAT = "lcverify-checkpoint/2"
_OWN = ("format", "problem", "checksum")
FIX = "remove it, or rerun with --restart to start over"


def problem_digest(key: str) -> str:
    """The SHA-256 of the problem key (its repr and the discretisation options)."""
    return hashlib.sha256(key.encode()).hexdigest()


def _checksum(entries: dict[str, np.ndarray]) -> str:
    digest = hashlib.sha256()
    for name in sorted(entries):
        a = np.ascontiguousarray(entries[name])
        digest.update(f"{name}|{a.dtype.str}|{a.shape}|".encode())
        digest.update(a.tobytes())
    return digest.hexdigest()


def save(path: str, key: str, arrays: dict, texts: dict) -> None:
    """Write ``arrays`` (float arrays) and ``texts`` (JSON-able values) to ``path`` atomically."""
    entries = {k: np.asarray(v, dtype=float) for k, v in arrays.items()}
    entries.update({k: np.array(json.dumps(v)) for k, v in texts.items()})
    entries["problem"] = np.array(problem_digest(key))
    entries["format"] = np.array(FORMAT)
    entries["checksum"] = np.array(_checksum(entries))
    tmp = f"{path}.tmp.npz"
    np.savez(tmp, **entries)
    os.chmod(tmp, 0o644)
    os.replace(tmp, path)


def refuse(path, why: str) -> CheckpointError:
    return CheckpointError(f"checkpoint {path}: {why}; {FIX}")


def load(path: str, key: str, arrays: tuple[str, ...], texts: tuple[str, ...]) -> tuple[dict, dict]:
    """(arrays, texts) read back from ``path``, each entry present, checksummed, of this problem,
    the arrays finite; anything else is refused with a :class:`CheckpointError`."""
    try:
        with np.load(path, allow_pickle=False) as data:
            names = set(data.files)
            missing = [n for n in (*_OWN, *arrays, *texts) if n not in names]
            if missing:
                raise refuse(path, f"entry {missing[0]!r} is missing (not a checkpoint of this solver?)")
            entries = {n: data[n] for n in names}
    except CheckpointError:
        raise
    except (OSError, EOFError, ValueError, KeyError, zipfile.BadZipFile, zlib.error) as exc:
        raise refuse(path, f"damaged or not a checkpoint ({type(exc).__name__}: {str(exc)[:60]})") from None
    if str(entries["format"]) != FORMAT:
        raise refuse(path, f"format {str(entries['format'])[:40]!r}, this solver writes {FORMAT!r}")
    own = {n: v for n, v in entries.items() if n != "checksum"}
    if str(entries["checksum"]) != _checksum(own):
        raise refuse(path, "its checksum does not match its content (damaged)")
    if str(entries["problem"]) != problem_digest(key):
        raise refuse(path, "it belongs to another problem or discretisation")
    out_arrays = {}
    for n in arrays:
        a = entries[n]
        if a.dtype.kind != "f" or not np.all(np.isfinite(a)):
            raise refuse(path, f"entry {n!r} holds NaN/Inf or is not numeric")
        out_arrays[n] = a
    out_texts = {}
    for n in texts:
        try:
            out_texts[n] = json.loads(str(entries[n]))
        except json.JSONDecodeError as exc:
            raise refuse(path, f"entry {n!r} is not JSON ({exc.msg})") from None
    return out_arrays, out_texts
