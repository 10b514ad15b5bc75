"""Files that survive a crash whole: write a temp file, fsync it, rename it over the target, then
fsync the folder (so the rename itself survives a power loss)."""

from __future__ import annotations

import contextlib
import os
from pathlib import Path


def fsync_dir(folder: Path) -> None:
    """fsync a directory, so a rename into it survives a power loss (best effort)."""
    with contextlib.suppress(OSError):
        fd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


def write_text_atomic(path: Path, text: str) -> Path:
    """Replace ``path`` by a file holding ``text`` (UTF-8): readers see the old file or the new one,
    never a part; the temp file ``.<name>.tmp`` sits beside it. Returns ``path``."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp")
    with open(tmp, "w", encoding="utf-8") as fh:
        fh.write(text)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)
    fsync_dir(path.parent)
    return path
