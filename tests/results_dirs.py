"""Copies of results directories for tests that edit them."""

import json
import shutil
from pathlib import Path


def hand_written_copy(src, dst) -> Path:
    """A copy of the results directory ``src`` without the checksums of run.json's ``files``,
    as another code writes one by hand: its files can then be edited to test the parser on
    them (with the checksums, any edit is refused first, as the file of another run)."""
    dst = Path(shutil.copytree(src, dst))
    meta = json.loads((dst / "run.json").read_text())
    meta.pop("files", None)
    (dst / "run.json").write_text(json.dumps(meta, indent=2))
    return dst
