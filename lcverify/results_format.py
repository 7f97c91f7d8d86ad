"""The results directory format, read as hostile input (docs/results_format.md).

A results directory holds ``run.json`` (scene, level, parameters, cost, units, code,
provenance) and ``observables.csv``, optionally ``tables/NAME.csv`` and field snapshots
(VTU/XDMF). Every file is checked to be a regular file no larger than :data:`MAX_BYTES`
before a byte of it is read, then decoded as strict UTF-8 and parsed: JSON by :func:`json.loads`
(NaN, Infinity and repeated keys refused), CSV by the :mod:`csv` module with every row's field
count checked (pandas only receives the parsed cells). Nothing is imported, executed or
unpickled. Each refusal is a :class:`ResultsError` whose one-line message names the file and the
field (JSON key, CSV column and line) at fault.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import re
import stat
from pathlib import Path

import numpy as np
import pandas as pd

MAX_BYTES = 64 * 2**20
#: bounds that keep the cost of reading a hostile file linear and small
MAX_COLUMNS = 4096
MAX_ROWS = 1_000_000
MAX_NAME = 200
MAX_JSON_DEPTH = 32
#: the longest excerpt of a file's content a message may carry (escaped with repr)
EXCERPT = 80
#: a number in a results file: ASCII decimal digits only (no '1_0', no other scripts' digits)
NUMBER = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?", re.ASCII)
#: the largest integer a count may hold (int64)
MAX_INT = 2**63 - 1
FORMAT = "lcverify-results/2"
#: the earlier format: ``format`` absent or "lcverify-results/1", ``code`` an object of strings
LEGACY = "lcverify-results/1"
#: the schema of format 2 (JSON Schema 2020-12), the rules :func:`validate_meta` implements
SCHEMA = Path(__file__).resolve().parent / "schemas" / "run-2.schema.json"
#: the only unit system the suite's scenes are written in: lengths in R (the drop radius),
#: time in eta_host R / sigma, stresses in sigma / R (each scene's docstring gives its scales)
UNITS = ("nondimensional",)
CODE_FIELDS = ("name", "version", "commit", "hardware")
#: format 2: what ``code`` must hold, and its ``hardware``
CODE_REQUIRED = ("name", "version", "url", "hardware")
HARDWARE_REQUIRED = ("cores", "memory_gib", "cpu")
COST_NUMBERS = ("dofs", "steps", "newton_iterations", "wall_seconds", "peak_memory_mb")
SNAPSHOT_SUFFIXES = (".vtu", ".xdmf")
_BINARY = {b"\x80": "a Python pickle", b"PK\x03\x04": "a zip/npz archive", b"\x93NUMPY": "a numpy .npy file"}
_BINARY.update({b"\x89HDF": "an HDF5 file", b"\x1f\x8b": "a gzip file"})


class ResultsError(ValueError):
    """A results file refused; the message is one line naming the file and the field."""


def unreadable(path, where: str, why: str) -> ResultsError:
    """A file that cannot be parsed at all: 'PATH: cannot read: WHERE: WHY'."""
    return refuse(path, f"cannot read: {where}", why)


def excerpt(value, limit: int = EXCERPT) -> str:
    """``value`` as an escaped, quoted excerpt of at most ``limit`` characters (file content in
    a message is never echoed longer, nor unescaped)."""
    text = repr(value if isinstance(value, str) else str(value))
    return text if len(text) <= limit else text[: limit - 4] + "...'"


def refuse(path, where: str | None, why: str) -> ResultsError:
    """'PATH: WHERE: WHY' on one line, whatever the parts held (``where`` None: 'PATH: WHY')."""
    text = f"{path}: {why}" if where is None else f"{path}: {where}: {why}"
    return ResultsError(" ".join(text.split()))


# --- bytes and text ----------------------------------------------------------------------------
def check_file(path: str | Path, root: str | Path | None = None) -> int:
    """The size of ``path``, refused unless it is a regular file of at most MAX_BYTES that is
    not a symbolic link, nor reached through one below ``root`` (the results directory): a link
    could point out of the directory, and its target's content would be read."""
    path = Path(path)
    for part in _below(path, root):
        try:
            if stat.S_ISLNK(os.lstat(part).st_mode):
                raise unreadable(
                    path, "whole file", f"{part} is a symbolic link; results are read from regular files only"
                )
        except FileNotFoundError:
            break
    try:
        st = os.lstat(path)
    except OSError as exc:
        raise unreadable(path, "whole file", str(exc.strerror or exc)) from None
    if not stat.S_ISREG(st.st_mode):
        raise unreadable(path, "whole file", "not a regular file")
    if st.st_size > MAX_BYTES:
        raise unreadable(
            path, "whole file", f"{st.st_size} bytes, above the {MAX_BYTES >> 20} MiB cap; not read"
        )
    return st.st_size


def _below(path: Path, root) -> list[Path]:
    """The components of ``path`` strictly below ``root`` (its folders, then itself)."""
    if root is None:
        return [path]
    root = Path(root)
    try:
        rel = path.relative_to(root)
    except ValueError:
        return [path]
    return [root.joinpath(*rel.parts[: k + 1]) for k in range(len(rel.parts))]


def read_bytes(path: str | Path, root: str | Path | None = None) -> bytes:
    """The bytes of a regular file of at most MAX_BYTES, refused by its size before reading
    (and, with ``root``, refused when it or a folder below ``root`` is a symbolic link)."""
    path = Path(path)
    check_file(path, root)
    with open(path, "rb", opener=_no_follow) as fh:
        data = fh.read(MAX_BYTES + 1)
    if len(data) > MAX_BYTES:
        raise unreadable(path, "whole file", f"grew above the {MAX_BYTES >> 20} MiB cap while read")
    return data


def _no_follow(path, flags):
    """open() that refuses a symbolic link at the last component (a link swapped in after the
    check)."""
    return os.open(path, flags | getattr(os, "O_NOFOLLOW", 0))


def _text(path: Path, data: bytes, locate) -> str:
    """Strict UTF-8; binary formats are named, an undecodable byte is located by ``locate``."""
    for magic, what in _BINARY.items():
        if data.startswith(magic):
            raise unreadable(
                path, "whole file", f"{what}, not text; results are parsed, never loaded or unpickled"
            )
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        prefix = data[: exc.start].decode("utf-8", errors="replace")
        raise unreadable(
            path, locate(prefix), f"byte 0x{data[exc.start]:02x} at offset {exc.start} is not UTF-8"
        ) from None


# --- JSON --------------------------------------------------------------------------------------
class _NonFinite:
    def __init__(self, token):
        self.token = token


def _json_scan(prefix: str) -> tuple[list[str], bool]:
    """The JSON keys open at the end of ``prefix`` (innermost last) and whether anything is open."""
    stack: list[list] = []
    last, i, in_string = None, 0, False
    while i < len(prefix):
        c = prefix[i]
        if c == '"':
            j = i + 1
            while j < len(prefix) and prefix[j] != '"':
                j += 2 if prefix[j] == "\\" else 1
            last, i, in_string = prefix[i + 1 : j], j + 1, j >= len(prefix)
            continue
        if c in "{[":
            stack.append([c, None])
        elif c in "}]" and stack:
            stack.pop()
        elif c == ":" and stack and stack[-1][0] == "{":
            stack[-1][1] = last
        i += 1
    return [k for kind, k in stack if kind == "{" and k is not None], bool(stack) or in_string


def _json_field_at(prefix: str) -> str:
    """'field a.b' for the innermost JSON keys open at the end of ``prefix`` (where parsing stopped)."""
    keys = _json_scan(prefix)[0]
    return f"field {'.'.join(keys)!r}" if keys else "whole file"


def _has_nonfinite(v) -> bool:
    if isinstance(v, _NonFinite) or isinstance(v, float) and not math.isfinite(v):  # NaN, or 1e999
        return True
    return isinstance(v, list) and any(map(_has_nonfinite, v))


def _json_depth(text: str) -> int:
    """The deepest nesting of brackets outside strings, in one pass."""
    depth = deepest = 0
    in_string = escaped = False
    for c in text:
        if in_string:
            if escaped:
                escaped = False
            elif c == "\\":
                escaped = True
            elif c == '"':
                in_string = False
        elif c == '"':
            in_string = True
        elif c in "{[":
            depth += 1
            deepest = max(deepest, depth)
        elif c in "}]":
            depth -= 1
    return deepest


def read_json(path: str | Path, root: str | Path | None = None) -> dict:
    """A JSON object from ``path``; NaN/Infinity, repeated keys and deep nesting are refused."""
    path = Path(path)
    text = _text(path, read_bytes(path, root), _json_field_at)

    def pairs(items):
        seen = {}
        for key, value in items:
            if key in seen:
                raise refuse(path, f"field {key!r}", "appears twice")
            if _has_nonfinite(value):
                raise refuse(path, f"field {key!r}", "NaN/Infinity is not a number; write a finite value")
            seen[key] = value
        return seen

    depth = _json_depth(text)
    if depth > MAX_JSON_DEPTH:
        raise unreadable(path, "whole file", f"JSON nested {depth} deep, above the bound of {MAX_JSON_DEPTH}")
    try:
        obj = json.loads(text, parse_constant=_NonFinite, object_pairs_hook=pairs)
    except json.JSONDecodeError as exc:
        where = _json_field_at(text[: exc.pos])
        cut = "ends mid-way (truncated?)" if _json_scan(text)[1] else "is malformed"
        raise unreadable(
            path, where, f"the JSON {cut} at line {exc.lineno} column {exc.colno}: {exc.msg}"
        ) from None
    except RecursionError:
        raise unreadable(path, "whole file", "JSON nested too deeply") from None
    except ValueError as exc:  # e.g. an integer literal beyond Python's digit limit
        if isinstance(exc, ResultsError):
            raise
        raise unreadable(path, "whole file", str(exc)) from None
    if not isinstance(obj, dict):
        raise refuse(path, "whole file", f"expected a JSON object, got {type(obj).__name__}")
    return obj


# --- CSV ---------------------------------------------------------------------------------------
def _csv_field_at(prefix: str) -> str:
    lines = prefix.split("\n")
    header = next(csv.reader([lines[0]]), []) if len(lines) > 1 else []
    column = lines[-1].count(",")
    name = header[column].strip() if column < len(header) else f"#{column + 1}"
    return f"column {name!r}, line {len(lines)}"


def _number(cell: str) -> float | None:
    """The value of an ASCII decimal number (NUMBER), or None for anything else: text, '1_0',
    digits of other scripts, 'nan', 'inf' (which float() would all accept)."""
    if len(cell) > 64 or not NUMBER.fullmatch(cell):
        return None
    return float(cell)


def _refuse_lenient_number(path, name, line, cell: str) -> None:
    """Refuse a cell Python would read as a number but NUMBER does not: 'nan', 'inf', '1_0',
    full-width or Arabic-Indic digits. Such a cell is neither a number here nor plain text."""
    try:
        value = float(cell)
    except ValueError:
        return
    why = "is not a finite number" if not math.isfinite(value) else "is not an ASCII decimal number"
    raise refuse(path, f"column {excerpt(name)}, line {line}", f"{excerpt(cell)} {why}")


def _name_fault(name: str) -> str | None:
    """Why a column name is refused, or None: empty, longer than MAX_NAME, or holding control
    characters (a NUL byte, a newline) or characters outside printable ASCII and letters."""
    if not name:
        return "has no name"
    if len(name) > MAX_NAME:
        return f"is {len(name)} characters long, above {MAX_NAME}"
    bad = next((c for c in name if not c.isprintable()), None)
    if bad is not None:
        return f"holds the control character {bad!r}"
    return None


def _column(name: str, cells: list) -> pd.Series:
    """A typed column from its cells (None = blank): int, float, bool or text, as pandas would."""
    present = [c for c in cells if c is not None]
    if present and len(present) == len(cells) and all(c in ("True", "False") for c in present):
        return pd.Series([c == "True" for c in cells], name=name, dtype=bool)
    numbers = [_number(c) for c in present]
    if present and all(n is not None for n in numbers):
        if len(present) == len(cells) and all(re.fullmatch(r"[+-]?\d{1,18}", c, re.ASCII) for c in present):
            return pd.Series([int(c) for c in cells], name=name, dtype="int64")
        return pd.Series([np.nan if c is None else float(c) for c in cells], name=name, dtype=float)
    return pd.Series([np.nan if c is None else c for c in cells], name=name)  # text: pandas' own dtype


def read_csv(path: str | Path, numeric: bool = False, root: str | Path | None = None) -> pd.DataFrame:
    """A table from ``path``; with ``numeric`` every cell must be a finite number (observables).

    Refused: repeated or empty column names, rows with more or fewer fields than the header
    (a truncated file), NaN/Inf written out, a table without rows.
    """
    path = Path(path)
    text = _text(path, read_bytes(path, root), _csv_field_at)
    reader = csv.reader(io.StringIO(text, newline=""), strict=True)
    try:
        rows = [(reader.line_num, row) for row in reader if row]
    except csv.Error as exc:
        raise unreadable(path, f"line {reader.line_num}", f"malformed CSV ({exc})") from None
    if not rows:
        raise unreadable(path, "whole file", "the file is empty")
    header = [h.strip() for h in rows[0][1]]
    if len(header) > MAX_COLUMNS:
        raise refuse(path, "line 1", f"{len(header)} columns, above the bound of {MAX_COLUMNS}")
    if len(rows) - 1 > MAX_ROWS:
        raise refuse(path, "whole file", f"{len(rows) - 1} rows, above the bound of {MAX_ROWS}")
    first: dict[str, int] = {}
    for k, name in enumerate(header):
        fault = _name_fault(name)
        if fault:
            raise refuse(path, f"column #{k + 1}", fault)
        if name in first:
            raise refuse(
                path, f"column {excerpt(name)}", f"appears twice (columns {first[name] + 1} and {k + 1})"
            )
        first[name] = k
    if len(rows) == 1:
        raise refuse(path, "whole file", "the table has no rows")
    cells = {name: [] for name in header}
    for line, row in rows[1:]:
        if len(row) != len(header):
            lost = header[len(row) :]
            more = f" and {len(lost) - 3} more" if len(lost) > 3 else ""
            gap = f"; missing {', '.join(map(repr, lost[:3]))}{more}" if lost else ""
            raise refuse(
                path,
                f"line {line}",
                f"{len(row)} fields where the header has {len(header)} (truncated?){gap}",
            )
        for name, raw in zip(header, row):
            cell = raw.strip()
            value = _number(cell) if cell else None
            if value is None and cell:
                _refuse_lenient_number(path, name, line, cell)
            if value is not None and not math.isfinite(value):
                raise refuse(
                    path, f"column {excerpt(name)}, line {line}", f"{excerpt(cell)} is not a finite number"
                )
            if numeric and value is None:
                why = "is empty" if not cell else f"{excerpt(cell)} is not a number"
                raise refuse(
                    path,
                    f"column {excerpt(name)}, line {line}",
                    f"{why}; every observable is a finite number",
                )
            cells[name].append(cell if cell else None)
    return pd.DataFrame({name: _column(name, values) for name, values in cells.items()})


def read_observables(path: str | Path, root: str | Path | None = None) -> pd.DataFrame:
    """observables.csv: finite numbers, a column 't' that increases strictly."""
    path = Path(path)
    table = read_csv(path, numeric=True, root=root)
    if "t" not in table.columns:
        raise refuse(path, None, "missing column 't' (the output times)")
    t = table["t"].to_numpy(float)
    bad = np.flatnonzero(np.diff(t) <= 0)
    if bad.size:
        k = int(bad[0]) + 1
        raise refuse(
            path,
            f"column 't', line {k + 2}",
            f"t = {t[k]:g} does not follow t = {t[k - 1]:g}: time must increase",
        )
    return table


# --- run.json ----------------------------------------------------------------------------------
def _kind(path, meta, key, kind, label):
    value = meta[key]
    if not isinstance(value, kind) or isinstance(value, bool) and kind is not bool:
        raise refuse(path, None, f"field {key!r} must be {label}, got {value!r:.60}")
    return value


def validate_meta(path: str | Path, meta: dict, scene_names=None) -> dict:
    """The checked fields of a run record (see docs/results_format.md), defaults filled in;
    with ``scene_names``, the scene must be one of them."""
    path = Path(path)
    for key, kind, label in (("scene", str, "str"), ("level", int, "int"), ("parameters", dict, "object")):
        if key not in meta:
            raise refuse(path, None, f"missing field {key!r}")
        _kind(path, meta, key, kind, label)
    fmt = meta.get("format", LEGACY)
    if fmt not in (FORMAT, LEGACY):
        raise refuse(path, "field 'format'", f"{excerpt(fmt)}; this suite reads {FORMAT!r} (and {LEGACY!r})")
    if scene_names is not None and meta["scene"] not in scene_names:
        name = meta["scene"]
        raise refuse(path, "field 'scene'", f"{name!r:.60} is not a registered scene (see `lcverify list`)")
    if not 0 <= meta["level"] <= 100:
        raise refuse(path, "field 'level'", f"{excerpt(meta['level'])} is not a level (0..100)")
    units = meta.get("units", UNITS[0])
    if units not in UNITS:
        raise refuse(
            path,
            "field 'units'",
            f"{units!r:.60} is not accepted; write {UNITS[0]!r} (lengths in R, "
            "time in eta_host R / sigma, stresses in sigma / R)",
        )
    cost = _cost(path, meta.get("cost", {}))
    code = _code(path, meta.get("code", {}), fmt)
    versions = _versions(path, meta.get("versions", {}))
    prov = meta.get("provenance", {})
    if not isinstance(prov, dict):
        raise refuse(path, "field 'provenance'", "must be an object")
    names = meta.get("tables", [])
    if not isinstance(names, list) or not all(isinstance(n, str) and n.isidentifier() for n in names):
        raise refuse(path, None, "field 'tables' must list plain table names")
    snapshots = [_snapshot(path, k, s) for k, s in enumerate(meta.get("snapshots", []) or [])]
    files = _manifest(path, meta.get("files", {}))
    checked = {
        "format": fmt,
        "units": units,
        "cost": cost,
        "code": code,
        "versions": versions,
        "provenance": prov,
        "tables": names,
        "files": files,
    }
    return {**meta, **checked, "snapshots": snapshots}


def _code(path, code, fmt: str) -> dict:
    """``code``: format 1, an object of strings; format 2, name, version, url (strings) and
    hardware {cores, memory_gib, cpu}, required (the suite writes them; another code must)."""
    if not isinstance(code, dict):
        raise refuse(path, "field 'code'", "must be an object")
    if fmt == LEGACY:
        if any(not isinstance(code.get(k, ""), str) for k in CODE_FIELDS):
            raise refuse(path, "field 'code'", f"must be an object of strings {list(CODE_FIELDS)}")
        return code
    for key in CODE_REQUIRED:
        if key not in code:
            raise refuse(
                path, f"field 'code.{key}'", f"missing (format {FORMAT} requires {list(CODE_REQUIRED)})"
            )
    for key in ("name", "version"):
        if not isinstance(code[key], str) or not code[key]:
            raise refuse(path, f"field 'code.{key}'", "must be a non-empty string")
    for key in ("url", "commit"):
        if key in code and not isinstance(code[key], str):
            raise refuse(path, f"field 'code.{key}'", "must be a string")
    hw = code["hardware"]
    if not isinstance(hw, dict):
        raise refuse(path, "field 'code.hardware'", "must be an object {cores, memory_gib, cpu}")
    for key in HARDWARE_REQUIRED:
        if key not in hw:
            raise refuse(
                path, f"field 'code.hardware.{key}'", f"missing (required: {list(HARDWARE_REQUIRED)})"
            )
    if isinstance(hw["cores"], bool) or not isinstance(hw["cores"], int) or not 1 <= hw["cores"] <= MAX_INT:
        raise refuse(path, "field 'code.hardware.cores'", f"{excerpt(hw['cores'])} is not a count of cores")
    if not is_finite_number(hw["memory_gib"]) or hw["memory_gib"] <= 0:
        raise refuse(path, "field 'code.hardware.memory_gib'", f"{excerpt(hw['memory_gib'])} is not a size")
    if not isinstance(hw["cpu"], str) or not hw["cpu"]:
        raise refuse(path, "field 'code.hardware.cpu'", "must name the processor")
    return code


def _versions(path, versions) -> dict:
    """``versions``: {"scene": int, "catalogue": {entry: int}, "lcverify": str}, all optional."""
    if not isinstance(versions, dict):
        raise refuse(path, "field 'versions'", "must be an object")
    scene = versions.get("scene", 1)
    if isinstance(scene, bool) or not isinstance(scene, int) or not 1 <= scene <= MAX_INT:
        raise refuse(path, "field 'versions.scene'", f"{excerpt(scene)} is not a version number")
    cat = versions.get("catalogue", {})
    if not isinstance(cat, dict) or any(isinstance(v, bool) or not isinstance(v, int) for v in cat.values()):
        raise refuse(path, "field 'versions.catalogue'", "must be an object {entry: version number}")
    return versions


def hardware_text(hw) -> str:
    """A hardware record (format 2's object, or format 1's string) as one line."""
    if isinstance(hw, dict):
        extra = f", {hw['accelerator']}" if hw.get("accelerator") else ""
        return f"{hw.get('cores')} cores, {hw.get('memory_gib', 0):.0f} GiB, {hw.get('cpu')}{extra}"
    return str(hw)


def is_finite_number(v) -> bool:
    """A JSON number a count or a time may hold: a finite float, or an int within int64 (an
    integer of 400 digits would overflow float conversions downstream)."""
    if isinstance(v, bool):
        return False
    if isinstance(v, int):
        return abs(v) <= MAX_INT
    return isinstance(v, float) and math.isfinite(v)


def _cost(path, cost) -> dict:
    if not isinstance(cost, dict):
        raise refuse(path, None, f"field 'cost' must be an object, got {cost!r:.60}")
    for key in COST_NUMBERS:
        v = cost.get(key, 0)
        if not is_finite_number(v) or v < 0:
            raise refuse(path, f"field 'cost.{key}'", f"{v!r:.60} is not a non-negative number")
    if not isinstance(cost.get("linear_solver", ""), str):
        raise refuse(path, "field 'cost.linear_solver'", "must be a string")
    return cost


def _manifest(path, files) -> dict:
    """run.json's optional ``files``: {relative path: SHA-256 hex digest}."""
    if not isinstance(files, dict):
        raise refuse(path, "field 'files'", "must be an object {relative path: SHA-256 hex digest}")
    for rel, digest in files.items():
        parts = Path(rel).parts
        if Path(rel).is_absolute() or ".." in parts or not parts:
            raise refuse(path, f"field 'files.{excerpt(rel)}'", "must be a relative path inside the folder")
        if not isinstance(digest, str) or not re.fullmatch(r"[0-9a-f]{64}", digest):
            raise refuse(path, f"field 'files.{excerpt(rel)}'", "must be a SHA-256 hex digest")
    return files


def verify_manifest(run_dir: str | Path, meta: dict) -> None:
    """Every file run.json lists under ``files`` has the checksum recorded there, and the
    observables and tables are among them (when ``files`` is given at all): a directory that
    mixes the files of two runs is refused."""
    import hashlib

    run_dir = Path(run_dir)
    files = meta.get("files") or {}
    if not files:
        return
    needed = ["observables.csv", *(f"tables/{name}.csv" for name in meta.get("tables", []))]
    for rel in needed:
        if rel not in files:
            raise refuse(run_dir / "run.json", "field 'files'", f"does not list {rel}, which the run reads")
    for rel, digest in files.items():
        data = read_bytes(run_dir / rel, root=run_dir)
        if hashlib.sha256(data).hexdigest() != digest:
            raise refuse(
                run_dir / rel,
                "whole file",
                "does not match the SHA-256 that run.json records: the folder mixes the files of "
                "two runs (rerun into an empty folder)",
            )


def _snapshot(path, k, entry) -> dict:
    where = f"field 'snapshots[{k}]'"
    if not isinstance(entry, dict) or not isinstance(entry.get("file"), str):
        raise refuse(path, where, 'expected {"t": number, "file": "fields/NAME.vtu"}')
    t = entry.get("t")
    if not is_finite_number(t):
        raise refuse(path, f"{where}.t", f"{t!r:.60} is not a finite time")
    rel = Path(entry["file"])
    if rel.is_absolute() or ".." in rel.parts or rel.suffix.lower() not in SNAPSHOT_SUFFIXES:
        raise refuse(
            path, f"{where}.file", f"{entry['file']!r:.60}: a relative .vtu/.xdmf path inside the folder"
        )
    return {"t": float(t), "file": rel.as_posix()}


def read_snapshot(run_dir: str | Path, entry: dict):
    """A field snapshot (a meshio.Mesh) named in run.json; finite point and cell data only."""
    try:
        import meshio
    except ImportError:
        raise ResultsError("field snapshots need meshio (pip install meshio)") from None
    path = Path(run_dir) / entry["file"]
    check_file(path)
    try:
        mesh = meshio.read(path)
    except Exception as exc:  # meshio raises many kinds for a malformed file
        raise unreadable(path, "whole file", f"not a mesh ({type(exc).__name__}: {exc})") from None
    for name, data in mesh.point_data.items():
        if not np.all(np.isfinite(np.asarray(data, dtype=float))):
            raise refuse(path, f"point data {name!r}", "holds NaN/Inf")
    for name, blocks in mesh.cell_data.items():
        if not all(np.all(np.isfinite(np.asarray(b, dtype=float))) for b in blocks):
            raise refuse(path, f"cell data {name!r}", "holds NaN/Inf")
    return mesh
