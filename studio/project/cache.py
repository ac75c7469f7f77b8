"""Derived arrays kept as ``<project>/cache/<name>.npz``, rebuilt when missing or stale.

An entry stores the key it was built for: a hash of the input files' bytes and of the settings that
shape the result (`cache_key`). `load_or_build` returns the stored arrays while the key matches and
otherwise calls ``build`` and stores its result (atomically, so a crash never leaves half a file).
"""
from __future__ import annotations

import hashlib
import json
import re
import zipfile
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from .atomic import atomic_write

_KEY = "__cache_key__"
_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]*")


def file_digest(path: str | Path) -> str:
    """sha256 of a file's bytes, hex."""
    digest = hashlib.sha256()
    with open(path, "rb") as file:
        for block in iter(lambda: file.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def cache_key(files: Iterable[str | Path], settings: Mapping[str, Any]) -> str:
    """One hex key for the bytes of ``files`` (in order) and the JSON-able ``settings``."""
    digest = hashlib.sha256()
    for path in files:
        digest.update(file_digest(path).encode() + b"\n")
    digest.update(json.dumps(settings, sort_keys=True, separators=(",", ":")).encode())
    return digest.hexdigest()


def load_or_build(cache_dir: str | Path, name: str, key: str,
                  build: Callable[[], Mapping[str, np.ndarray]]) -> dict[str, np.ndarray]:
    """The arrays cached under ``name`` for ``key``, or ``build()``'s, which are then stored."""
    if not _NAME.fullmatch(name):
        raise ValueError(f"cache name {name!r}: use letters, digits, '_', '.', '-'")
    file = Path(cache_dir) / f"{name}.npz"
    arrays = _read(file, key)
    if arrays is None:
        arrays = {k: np.asarray(v) for k, v in build().items()}
        if _KEY in arrays:
            raise ValueError(f"{_KEY} is reserved in cache entries")
        file.parent.mkdir(parents=True, exist_ok=True)
        with atomic_write(file, binary=True) as out:
            np.savez(out, **arrays, **{_KEY: np.array(key)})
    return arrays


def _read(file: Path, key: str) -> dict[str, np.ndarray] | None:
    """The stored arrays, or None when the entry is missing, stale or unreadable."""
    try:
        with np.load(file, allow_pickle=False) as stored:
            if _KEY not in stored.files or str(stored[_KEY]) != key:
                return None
            return {k: stored[k] for k in stored.files if k != _KEY}
    except (OSError, ValueError, EOFError, zipfile.BadZipFile):
        return None
