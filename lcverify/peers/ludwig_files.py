"""Ludwig's native output (src/field.c: field_io_write; src/io_subfile.c, io_metadata.c): the
``input`` file, the JSON metadata beside each field, and the field files themselves, binary or
ASCII, read without a Ludwig utility."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np


def read_input(path: str | Path) -> dict:
    """Ludwig's ``input`` file as {key: value string} (comments after #)."""
    keys = {}
    for line in Path(path).read_text(encoding="utf-8").splitlines():
        line = line.split("#", 1)[0].strip()
        if line:
            key, _, value = line.partition(" ")
            keys[key] = value.strip()
    return keys


def read_metadata(path: str | Path) -> dict:
    """The JSON metadata file Ludwig writes next to a field (``q-metadata.001-001``)."""
    return json.loads(Path(path).read_text(encoding="utf-8"))


_FILE = re.compile(r"^(?P<stub>[a-z_]+)-(?P<step>\d{8,9})\.(?P<index>\d{3})-(?P<n>\d{3})(?P<gz>\.gz)?$")


def metadata_path(path: str | Path) -> Path:
    """The metadata file of a data file ``NAME-STEP.001-001``: ``NAME-metadata.001-001``."""
    p = Path(path)
    m = _FILE.match(p.name)
    if not m:
        raise ValueError(f"{p}: not a Ludwig data file name (NAME-STEP.III-NNN)")
    return p.with_name(f"{m['stub']}-metadata.{m['index']}-{m['n']}")


def read_field(path: str | Path, meta: dict | None = None) -> np.ndarray:
    """A Ludwig field file as an array (Lx, Ly, Lz, Count), binary or ASCII (as its metadata
    says), single file (I/O grid 1 1 1). ``meta``: the metadata (default: read from the file
    beside it). A ``.gz`` file is decompressed first."""
    p = Path(path)
    meta = read_metadata(metadata_path(p)) if meta is None else meta
    sub, element, options = meta["io_subfile"], meta["io_element"], meta["io_options"]
    if sub.get("Number of files", 1) != 1:
        raise ValueError(f"{p}: {sub['Number of files']} subfiles; only single-file output is read")
    shape = tuple(int(n) for n in sub["File size (sites)"])
    count = int(element["Count"])
    raw = p.read_bytes()
    if p.suffix == ".gz":
        import gzip

        raw = gzip.decompress(raw)
    if options["Record format"] == "binary":
        if element.get("MPI_Datatype", "MPI_DOUBLE") != "MPI_DOUBLE" or int(element["Size (bytes)"]) != 8:
            raise ValueError(f"{p}: only MPI_DOUBLE records are read")
        order = "<" if element.get("Endianness", "LITTLE_ENDIAN") == "LITTLE_ENDIAN" else ">"
        data = np.frombuffer(raw, dtype=f"{order}f8")
    elif options["Record format"] == "ascii":
        data = np.array(raw.decode("ascii").split(), dtype=float)
    else:
        raise ValueError(f"{p}: record format {options['Record format']!r}")
    expected = math.prod(shape) * count
    if data.size != expected:
        raise ValueError(f"{p}: {data.size} values, the metadata says {shape} x {count} = {expected}")
    return data.reshape(*shape, count).astype(float)


def q_tensor(q5: np.ndarray) -> np.ndarray:
    """The full 3x3 Q (..., 3, 3) from Ludwig's five components (xx, xy, xz, yy, yz)."""
    xx, xy, xz, yy, yz = (q5[..., i] for i in range(5))
    zz = -(xx + yy)
    return np.stack([np.stack([xx, xy, xz], -1), np.stack([xy, yy, yz], -1), np.stack([xz, yz, zz], -1)], -2)


def snapshots(run_dir: str | Path, stub: str = "q") -> list[tuple[int, Path]]:
    """(step, path) of a run folder's ``STUB-STEP.001-001`` files, in step order."""
    out = []
    for p in Path(run_dir).iterdir():
        m = _FILE.match(p.name)
        if m and m["stub"] == stub:
            out.append((int(m["step"]), p))
    return sorted(out)
