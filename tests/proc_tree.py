"""Process trees from /proc (Linux), for the tests that kill a parent and look for its children.

A PID is identified with its start time (field 22 of /proc/PID/stat), so a PID the kernel hands to
a new process after the old one ended never counts as a survivor. Zombies count as ended.
"""

from __future__ import annotations

import time
from pathlib import Path

Ident = tuple[int, int]
"""(pid, start time in clock ticks since boot)."""


def _stat(pid: int) -> list[str] | None:
    """Fields of /proc/PID/stat after the command name (state first), or None if gone."""
    try:
        text = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    return text[text.rindex(")") + 2 :].split()


def descendants(pid: int) -> list[Ident]:
    """Every living descendant of ``pid`` (children, their children, ...)."""
    children: dict[int, list[Ident]] = {}
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        fields = _stat(int(entry.name))
        if fields is not None and fields[0] != "Z":
            children.setdefault(int(fields[1]), []).append((int(entry.name), int(fields[19])))
    out: list[Ident] = []
    todo = [pid]
    while todo:
        for child in children.get(todo.pop(), []):
            out.append(child)
            todo.append(child[0])
    return out


def alive(ident: Ident) -> bool:
    """True while that process (same PID, same start time) runs and is not a zombie."""
    fields = _stat(ident[0])
    return fields is not None and fields[0] != "Z" and int(fields[19]) == ident[1]


def cmdline(pid: int) -> str:
    """The process's command line (for failure messages)."""
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
    except OSError:
        return "?"


def survivors(idents: list[Ident], wait_s: float) -> list[str]:
    """Wait up to ``wait_s`` (s) for every process of ``idents`` to end; those still running, as
    "PID command line" lines."""
    deadline = time.monotonic() + wait_s
    while (left := [i for i in idents if alive(i)]) and time.monotonic() < deadline:
        time.sleep(0.1)
    return [f"{pid} {cmdline(pid)}" for pid, _ in left]


def kill_all(idents: list[Ident]) -> None:
    """SIGKILL whichever of ``idents`` still run (cleanup after a failed test)."""
    import os
    import signal

    for ident in idents:
        if alive(ident):
            try:
                os.kill(ident[0], signal.SIGKILL)
            except ProcessLookupError:
                pass
