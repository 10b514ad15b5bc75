"""The recorder's file sink: chunks go straight to the OS (no user-space buffer), so after a
``kill -9`` every chunk the writer finished is in the file; created exclusively (an existing file
is never truncated)."""

from __future__ import annotations

import io
import os
from pathlib import Path


class UnbufferedFile:
    """File sink without a user-space buffer: each chunk written reaches the OS at once."""

    def __init__(self, path: Path) -> None:
        self._raw = io.FileIO(path, "xb")  # exclusive: never truncate an existing file

    def write(self, data: bytes) -> int:
        view = memoryview(data)
        while view:
            written = self._raw.write(view)
            view = view[written:]
        return len(data)

    def tell(self) -> int:
        return self._raw.tell()

    def flush(self) -> None:
        """Nothing is buffered here."""

    def fsync(self) -> None:
        """Ask the OS to put the file on the disk (survives a power loss, not only a crash)."""
        os.fsync(self._raw.fileno())

    def close(self) -> None:
        self._raw.close()
