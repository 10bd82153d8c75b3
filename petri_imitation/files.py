"""Atomic file output shared by every layer: a file is whole or absent, never half written."""

from __future__ import annotations

import errno
import json
import math
import os
import tempfile
from pathlib import Path
from typing import Any

__all__ = ["write_bytes_atomic", "write_text_atomic", "write_json_atomic", "save_figure_atomic", "json_text",
           "undefined_as_null"]


def write_bytes_atomic(path: str | os.PathLike[str], data: bytes) -> Path:
    """Write ``data`` to ``path`` through a temporary file in the same folder and ``os.replace``.

    The folder is created when missing; the file gets the usual permissions (``0o666``
    less the process's umask), not ``mkstemp``'s private ``0o600``. Returns the path written.
    """
    target = Path(path)
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
    except FileExistsError:  # a file (or a dangling link) has the folder's name
        raise NotADirectoryError(errno.ENOTDIR, "not a folder (a file has its name)", str(target.parent)) from None
    except OSError as exc:
        raise type(exc)(exc.errno, exc.strerror, str(target.parent)) from None
    try:
        fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=".tmp")
    except OSError as exc:  # name the file asked for, not the temporary one
        raise type(exc)(exc.errno, exc.strerror, str(target)) from None
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, target)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return target


def _umask() -> int:
    """The process's umask: from ``/proc/self/status`` where there is one, else by setting and restoring it."""
    try:
        with open("/proc/self/status", encoding="ascii") as status:
            for line in status:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError):
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def write_text_atomic(path: str | os.PathLike[str], text: str) -> Path:
    """Write ``text`` as UTF-8 to ``path`` atomically."""
    return write_bytes_atomic(path, text.encode("utf-8"))


def undefined_as_null(data: Any) -> Any:
    """``data`` with every float that is not finite (an undefined figure: NaN, inf) replaced by None."""
    if isinstance(data, float):
        return data if math.isfinite(data) else None
    if isinstance(data, dict):
        return {k: undefined_as_null(v) for k, v in data.items()}
    if isinstance(data, (list, tuple)):
        return [undefined_as_null(v) for v in data]
    return data


def json_text(data: Any, **dumps_kwargs: Any) -> str:
    """``data`` as strict JSON text: an undefined figure (NaN, inf, which JSON has no word for) is ``null``."""
    try:
        return json.dumps(data, allow_nan=False, **dumps_kwargs)
    except ValueError:  # a non-finite float somewhere (maybe made by ``default``): the rare case pays a round trip
        plain = json.loads(json.dumps(data, default=dumps_kwargs.get("default")))
        rest = {k: v for k, v in dumps_kwargs.items() if k != "default"}
        return json.dumps(undefined_as_null(plain), allow_nan=False, **rest)


def write_json_atomic(path: str | os.PathLike[str], data: Any) -> Path:
    """Write ``data`` as indented JSON (UTF-8, trailing newline) to ``path`` atomically; NaN and inf as null."""
    return write_text_atomic(path, json_text(data, indent=2) + "\n")


def save_figure_atomic(figure: Any, path: str | os.PathLike[str], **savefig_kwargs: Any) -> Path:
    """Save a matplotlib ``figure`` to ``path`` atomically; the format follows the suffix."""
    import io

    target = Path(path)
    buffer = io.BytesIO()
    fmt = target.suffix.lstrip(".") or "png"
    figure.savefig(buffer, format=fmt, **savefig_kwargs)
    return write_bytes_atomic(target, buffer.getvalue())
