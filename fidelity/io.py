"""Result files, written so that a reader never sees half of one: CSV columns, JSON, and
any file a writer function makes (plots)."""
from __future__ import annotations

import csv
import json
import math
import os
import tempfile
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator

import numpy as np


_UMASK = os.umask(0)
os.umask(_UMASK)


@contextmanager
def atomic(path: Path) -> Iterator[Path]:
    """A temporary path beside `path` to write to; renamed onto `path` when the block ends
    without an error, removed when it does not.

    The temporary name is new and created exclusively (``mkstemp``): two processes writing
    the same file cannot collide, and no link planted under a known name is followed.
    """
    path = Path(path)
    fd, name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=path.suffix or ".part",
                                dir=path.parent)
    os.close(fd)
    tmp = Path(name)
    tmp.chmod(0o666 & ~_UMASK)      # mkstemp makes it private; a result file is not
    try:
        yield tmp
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def writable_folder(folder: Path) -> Path:
    """Make `folder` (and its parents) and prove a file can be created in it.

    Raises
    ------
    OSError
        When it cannot (a file of that name, no permission, a read-only disk, a bad name).
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    fd, name = tempfile.mkstemp(prefix=".probe.", dir=folder)
    os.close(fd)
    os.unlink(name)
    return folder


def write_columns(path: Path, columns: dict, digits: int = 9) -> Path:
    """Equal-length columns as CSV (header: the keys), written atomically."""
    path = Path(path)
    names = list(columns)
    rows = np.column_stack([np.asarray(columns[n], dtype=float) for n in names])
    with atomic(path) as tmp, tmp.open("w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(names)
        for row in rows:
            writer.writerow([f"{v:.{digits}g}" for v in row])
    return path


def write_json(path: Path, data) -> Path:
    """Plain JSON (numpy scalars as numbers, NaN and inf as null), written atomically."""
    path = Path(path)
    text = json.dumps(_clean(data), indent=2) + "\n"
    with atomic(path) as tmp:
        tmp.write_text(text)
    return path


def save_figure(fig, path: Path, dpi: int = 100) -> Path:
    """A matplotlib figure saved atomically (the format from the path's suffix)."""
    path = Path(path)
    with atomic(path) as tmp:
        fig.savefig(tmp, dpi=dpi, format=path.suffix.lstrip(".") or "png")
    return path


def _clean(value):
    if isinstance(value, dict):
        return {str(k): _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    if isinstance(value, np.ndarray):
        return [_clean(v) for v in value.tolist()]
    if hasattr(value, "item") and not isinstance(value, (str, bytes)):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value
