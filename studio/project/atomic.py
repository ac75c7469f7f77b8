"""Atomic file replacement: write beside, flush, fsync, rename over the old file.

A process killed while writing leaves its temporary file behind; the next write of the same file
removes those older than STALE_SECONDS (a younger one may be another process's write in progress).
"""
from __future__ import annotations

import contextlib
import os
import secrets
import time
from collections.abc import Iterator
from glob import escape as glob_escape
from pathlib import Path
from typing import IO

STALE_SECONDS = 60.0
"""Age of a temporary file that no write can still be using (a write takes well under a second)."""
_TOKEN_BYTES = 4  # of the random part of a temporary file's name


@contextlib.contextmanager
def atomic_write(path: Path, binary: bool = False) -> Iterator[IO]:
    """Yield a temporary file beside ``path``; on a clean exit it replaces ``path`` atomically.

    If anything raises (while writing, in fsync, in the rename), the old ``path`` is left as it was
    and the temporary file is removed.
    """
    path = Path(path)
    remove_stale_temporaries(path)
    temp = path.with_name(f".{path.name}.{secrets.token_hex(_TOKEN_BYTES)}.tmp")
    text = {} if binary else {"encoding": "utf-8", "newline": "\n"}
    try:
        with open(temp, "xb" if binary else "x", **text) as file:
            yield file
            file.flush()
            os.fsync(file.fileno())
        os.replace(temp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(temp)
        raise
    _sync_folder(path.parent)


def remove_stale_temporaries(path: Path, older_than: float = STALE_SECONDS) -> list[Path]:
    """Remove the temporary files of earlier writes of ``path`` last modified more than
    ``older_than`` seconds ago; returns those removed (a file it cannot remove is left)."""
    removed, now = [], time.time()
    for temp in path.parent.glob(f".{glob_escape(path.name)}.{'[0-9a-f]' * 2 * _TOKEN_BYTES}.tmp"):
        with contextlib.suppress(OSError):
            if now - temp.lstat().st_mtime > older_than:
                temp.unlink()
                removed.append(temp)
    return removed


def _sync_folder(folder: Path) -> None:
    """Make the rename itself durable where the system allows opening a folder (POSIX)."""
    with contextlib.suppress(OSError):
        fd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
