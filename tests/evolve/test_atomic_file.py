"""ppdw_evolve.atomic_file: a replaced file is the old one or the new one, never a part."""

from __future__ import annotations

import os

import pytest
from ppdw_evolve.atomic_file import write_text_atomic


def test_replaces_the_file_and_leaves_no_temp_file(tmp_path):
    path = tmp_path / "metadata.yaml"
    path.write_text("old\n")
    assert write_text_atomic(path, "new é\n") == path
    assert path.read_text(encoding="utf-8") == "new é\n"
    assert sorted(os.listdir(tmp_path)) == ["metadata.yaml"]


def test_a_failed_write_keeps_the_old_file(tmp_path, monkeypatch):
    path = tmp_path / "marker.json"
    path.write_text("old\n")

    def broken_fsync(fd):
        raise OSError("disk full")

    monkeypatch.setattr(os, "fsync", broken_fsync)
    with pytest.raises(OSError, match="disk full"):
        write_text_atomic(path, "new\n")
    assert path.read_text() == "old\n"
