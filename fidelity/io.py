"""Result files, written so that a reader never sees half of one: CSV columns and JSON."""
from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np


def write_columns(path: Path, columns: dict, digits: int = 9) -> Path:
    """Equal-length columns as CSV (header: the keys), via a temporary file and a rename."""
    path = Path(path)
    names = list(columns)
    rows = np.column_stack([np.asarray(columns[n], dtype=float) for n in names])
    tmp = path.with_name(path.name + ".part")
    with tmp.open("w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(names)
        for row in rows:
            writer.writerow([f"{v:.{digits}g}" for v in row])
    tmp.replace(path)
    return path


def write_json(path: Path, data) -> Path:
    """Plain JSON (numpy scalars as numbers, NaN and inf as null), via a temporary file."""
    path = Path(path)
    tmp = path.with_name(path.name + ".part")
    tmp.write_text(json.dumps(_clean(data), indent=2) + "\n")
    tmp.replace(path)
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
