"""Reading a PNML source: the bytes come back whole, without reserving the size limit up front."""

from __future__ import annotations

import io
import tracemalloc

import pytest

from petri_imitation.pnml.errors import PNMLError
from petri_imitation.pnml.security import read_source

TEXT = '<?xml version="1.0"?>\n<pnml xmlns="http://www.pnml.org/version-2009/grammar/pnml"/>\n'


def _peak(function) -> int:
    tracemalloc.start()
    try:
        function()
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


@pytest.mark.parametrize("kind", ["path", "bytes", "text"])
def test_a_small_source_is_read_whole_and_cheaply(tmp_path, kind):
    path = tmp_path / "n.pnml"
    path.write_text(TEXT)
    make = {"path": lambda: str(path), "bytes": lambda: io.BytesIO(TEXT.encode()), "text": lambda: io.StringIO(TEXT)}
    data, _ = read_source(make[kind](), max_bytes=200 << 20)
    assert b"<pnml" in data
    assert _peak(lambda: read_source(make[kind](), max_bytes=200 << 20)) < 1 << 20  # not 200 MB


def test_a_stream_past_the_limit_is_refused():
    with pytest.raises(PNMLError, match="bytes"):
        read_source(io.BytesIO(b"x" * 5000), max_bytes=3000)


def test_an_open_file_is_read_a_chunk_at_a_time(tmp_path):
    """An open binary file's read(n) reserves n bytes up front (in-memory streams do not): it is asked a chunk."""
    path = tmp_path / "n.pnml"
    path.write_text(TEXT)

    def read_open_file() -> None:
        with open(path, "rb") as handle:
            data, _ = read_source(handle, max_bytes=200 << 20)
        assert b"<pnml" in data

    assert _peak(read_open_file) < 4 << 20  # a megabyte's chunk, not the 200 MB limit


def test_a_file_that_grew_since_its_size_was_taken_is_read_whole_in_chunks(tmp_path, monkeypatch):
    path = tmp_path / "n.pnml"
    path.write_text(TEXT)
    monkeypatch.setattr("petri_imitation.pnml.security.os.path.getsize", lambda _: 10)  # the size seen before it grew
    data, _ = read_source(str(path), max_bytes=200 << 20)
    assert data == TEXT.encode()
    assert _peak(lambda: read_source(str(path), max_bytes=200 << 20)) < 4 << 20  # a chunk, not the 200 MB limit
    with pytest.raises(PNMLError, match="size limit of 20 bytes"):
        read_source(str(path), max_bytes=20)
