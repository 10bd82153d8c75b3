"""Atomic file output: whole or absent, ordinary permissions, folders made."""

from __future__ import annotations

import json
import os
import stat
from pathlib import Path

import pytest

from petri_imitation.files import write_bytes_atomic, write_json_atomic, write_text_atomic


def test_written_files_get_the_umask_permissions_not_mkstemps(tmp_path: Path) -> None:
    old = os.umask(0o022)
    try:
        path = write_text_atomic(tmp_path / "deep" / "report.md", "# hello\n")
    finally:
        os.umask(old)
    assert path.read_text() == "# hello\n"
    assert stat.S_IMODE(path.stat().st_mode) == 0o644


def test_json_round_trip_and_no_temporary_left(tmp_path: Path) -> None:
    write_json_atomic(tmp_path / "a.json", {"x": [1, 2]})
    assert json.loads((tmp_path / "a.json").read_text()) == {"x": [1, 2]}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.json"]


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path: Path) -> None:
    target = tmp_path / "net.pnml"
    write_bytes_atomic(target, b"old")

    with pytest.raises(TypeError):
        write_bytes_atomic(target, "not bytes")  # type: ignore[arg-type]
    assert target.read_bytes() == b"old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["net.pnml"]


def test_a_write_that_cannot_start_names_the_folder_not_a_temporary(tmp_path: Path) -> None:
    blocker = tmp_path / "a_file"
    blocker.write_text("x")
    with pytest.raises(NotADirectoryError, match=r"not a folder \(a file has its name\): '.*a_file'"):
        write_text_atomic(blocker / "out.json", "{}")
