"""Atomic file writes, the one implementation every dhrta module uses.

A file that records progress (goal status, plans, reports, results) is written
to a temporary file in the same directory, flushed and fsync'ed, then renamed
over the target: a reader (or a restart after a crash) sees the old file or the
new one, never a torn one.  A failed write leaves no temporary file behind.
Scratch files that are read back at once and never resumed from (a planner's
input problem, a candidate plan) skip the fsync (``sync=False``): still atomic
for readers, without a disk flush each (milliseconds per file).
"""
from __future__ import annotations

import json
import os
import tempfile
from typing import Any, Union


def atomic_write(path: str, data: Union[str, bytes], binary: bool = False, mode: int = 0o644,
                 sync: bool = True) -> None:
    """Write ``data`` (text, or bytes when ``binary`` or ``data`` is bytes) to ``path``
    atomically; durable on disk too unless ``sync`` is False."""
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", suffix=".tmp", dir=d)
    as_bytes = binary or isinstance(data, (bytes, bytearray))
    try:
        with (os.fdopen(fd, "wb") if as_bytes else os.fdopen(fd, "w", encoding="utf-8", newline="\n")) as fh:
            fh.write(data)
            if sync:
                fh.flush()
                os.fsync(fh.fileno())
        os.chmod(tmp, mode)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def atomic_write_json(path: str, obj: Any, indent: int = 1) -> None:
    """Write ``obj`` as JSON (sorted keys, trailing newline) to ``path`` atomically."""
    atomic_write(path, json.dumps(obj, indent=indent, sort_keys=True) + "\n")
