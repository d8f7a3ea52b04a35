"""Tyre property files: ADAMS ``.tir`` (PROPERTY_FILE_FORMAT = 'FIALA') and the same keys as YAML.

A ``.tir`` file is INI-like: ``[SECTION]`` headers, ``KEY = value`` lines, comments after ``!``
or ``$``, quoted strings, and a ``(COMMENTS)`` block of free text. Values are given in the units
of its ``[UNITS]`` section; everything returned here is SI.

One key is a project extension that ADAMS does not have: ``COMBINED_SLIP`` in ``[MODEL]``
(``combined_slip`` in YAML), ``'ELLIPSE'`` (default: the resultant of Fx and Fy limited to
U Fz) or ``'NONE'`` (the ADAMS Fiala); see `tyres.fiala`. Its value is read case-insensitively.
"""
from __future__ import annotations

import math
import re
from pathlib import Path

import yaml

from tyres import yaml12

from tyres.fiala import FILE_KEYS, FialaParameters, TyreParameterError

# Scale of each unit name to SI, per dimension.
_LENGTH = {"meter": 1.0, "metre": 1.0, "m": 1.0, "mm": 1e-3, "millimeter": 1e-3,
           "millimetre": 1e-3, "cm": 1e-2, "centimeter": 1e-2, "km": 1e3, "kilometer": 1e3,
           "inch": 0.0254, "in": 0.0254, "foot": 0.3048, "ft": 0.3048}
_FORCE = {"newton": 1.0, "n": 1.0, "kilonewton": 1e3, "kn": 1e3,
          "pound_force": 4.4482216152605, "lbf": 4.4482216152605,
          "kilogram_force": 9.80665, "kgf": 9.80665, "dyne": 1e-5}
_ANGLE = {"radian": 1.0, "radians": 1.0, "rad": 1.0,
          "degree": math.pi / 180.0, "degrees": math.pi / 180.0, "deg": math.pi / 180.0}
_MASS = {"kg": 1.0, "kilogram": 1.0, "gram": 1e-3, "g": 1e-3, "tonne": 1e3,
         "pound_mass": 0.45359237, "lbm": 0.45359237, "slug": 14.593903}
_TIME = {"second": 1.0, "sec": 1.0, "s": 1.0, "millisecond": 1e-3, "ms": 1e-3,
         "minute": 60.0, "min": 60.0, "hour": 3600.0}
_UNIT_TABLES = {"LENGTH": _LENGTH, "FORCE": _FORCE, "ANGLE": _ANGLE, "MASS": _MASS, "TIME": _TIME}

# Dimension of each parameter as powers of (LENGTH, FORCE, ANGLE, TIME).
_DIMENSIONS = {
    "UNLOADED_RADIUS": (1, 0, 0, 0),
    "WIDTH": (1, 0, 0, 0),
    "VERTICAL_STIFFNESS": (-1, 1, 0, 0),
    "VERTICAL_DAMPING": (-1, 1, 0, 1),
    "ROLLING_RESISTANCE": (1, 0, 0, 0),
    "CSLIP": (0, 1, 0, 0),
    "CALPHA": (0, 1, -1, 0),
    "CGAMMA": (0, 1, -1, 0),
    "UMIN": (0, 0, 0, 0),
    "UMAX": (0, 0, 0, 0),
    "RELAX_LENGTH_X": (1, 0, 0, 0),
    "RELAX_LENGTH_Y": (1, 0, 0, 0),
    "FNOMIN": (0, 1, 0, 0),
    "CALPHA_LOAD_EXPONENT": (0, 0, 0, 0),
}
_REQUIRED = ("UNLOADED_RADIUS", "WIDTH", "VERTICAL_STIFFNESS", "VERTICAL_DAMPING",
             "ROLLING_RESISTANCE", "CSLIP", "CALPHA", "UMIN", "UMAX")
_DEFAULTS = {"RELAX_LENGTH_X": 0.0, "RELAX_LENGTH_Y": 0.0, "CGAMMA": 0.0,
             "FNOMIN": 4000.0, "CALPHA_LOAD_EXPONENT": 0.0}
# Sections whose KEY = value lines carry parameters of the tyre.
_PARAMETER_SECTIONS = {"DIMENSION", "PARAMETER", "VERTICAL", "MODEL"}
_KEY_TO_FIELD = {key: name for name, key in FILE_KEYS.items()}
# Keys whose value is a word, not a number (project extensions; upper-cased when read).
_WORD_KEYS = ("COMBINED_SLIP",)


class TyreFileError(ValueError):
    """A tyre property file could not be read; the message names the file, the key and the expectation."""


def load_tyre(path: str | Path) -> FialaParameters:
    """Read a Fiala tyre from a ``.tir`` or ``.yaml``/``.yml`` property file.

    Parameters
    ----------
    path : str or pathlib.Path
        The property file.

    Returns
    -------
    FialaParameters
        The tyre, SI units.

    Raises
    ------
    TyreFileError
        The file is missing, malformed, of another format, or a value is missing or non-physical.
    """
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise TyreFileError(f"{path}: cannot read tyre property file ({exc.strerror})") from None
    if path.suffix.lower() in (".yaml", ".yml"):
        values = _parse_yaml(path, text)
    else:
        values = _parse_tir(path, text)
    for key, default in _DEFAULTS.items():
        values.setdefault(key, default)
    for key in _REQUIRED:
        if key not in values:
            raise TyreFileError(f"{path}: {key}: missing; expected a number")
    try:
        return FialaParameters(**{_KEY_TO_FIELD[k]: v for k, v in values.items()})
    except TyreParameterError as exc:
        raise TyreFileError(f"{path}: {exc}") from None


def _parse_tir(path: Path, text: str) -> dict[str, float | str]:
    raw: dict[str, tuple[str, str, int]] = {}   # KEY -> (section, value text, line number)
    section = None
    in_comment_block = False
    for number, line in enumerate(text.splitlines(), start=1):
        stripped = _strip_comment(line).strip()
        if not stripped:
            continue
        header = re.fullmatch(r"\[\s*([A-Za-z0-9_]+)\s*\]", stripped)
        if header:
            section = header.group(1).upper()
            in_comment_block = False
            continue
        if re.fullmatch(r"\(\s*[A-Za-z0-9_ ]+\s*\)", stripped):
            in_comment_block = True
            continue
        if in_comment_block or section in (None, "MDI_HEADER"):
            continue
        if "=" not in stripped:
            raise TyreFileError(f"{path}:{number}: [{section}]: expected KEY = value, got {stripped!r}")
        key, value = (part.strip() for part in stripped.split("=", 1))
        raw[key.upper()] = (section, value, number)

    units = {}
    for dim, table in _UNIT_TABLES.items():
        if dim in raw and raw[dim][0] == "UNITS":
            name = _unquote(raw[dim][1]).lower()
            if name not in table:
                raise TyreFileError(f"{path}:{raw[dim][2]}: [UNITS] {dim}: expected one of "
                                    f"{', '.join(sorted(table))}, got {name!r}")
            units[dim] = table[name]
        else:
            units[dim] = 1.0

    fmt = raw.get("PROPERTY_FILE_FORMAT")
    if fmt is None:
        raise TyreFileError(f"{path}: [MODEL] PROPERTY_FILE_FORMAT: missing; expected 'FIALA'")
    if _unquote(fmt[1]).upper() != "FIALA":
        raise TyreFileError(f"{path}:{fmt[2]}: [MODEL] PROPERTY_FILE_FORMAT: expected 'FIALA', "
                            f"got {_unquote(fmt[1])!r}")

    values = {}
    for key, (sec, value, number) in raw.items():
        if key in _WORD_KEYS and sec in _PARAMETER_SECTIONS:
            values[key] = _unquote(value).upper()     # checked by FialaParameters
            continue
        if key not in _DIMENSIONS or sec not in _PARAMETER_SECTIONS:
            continue
        try:
            number_value = float(_unquote(value))
        except ValueError:
            raise TyreFileError(f"{path}:{number}: [{sec}] {key}: expected a number, "
                                f"got {value!r}") from None
        length, force, angle, time = _DIMENSIONS[key]
        scale = (units["LENGTH"] ** length * units["FORCE"] ** force
                 * units["ANGLE"] ** angle * units["TIME"] ** time)
        values[key] = number_value * scale
    # Older files give one relaxation length for both directions.
    if "RELAXATION_LENGTH" in raw:
        sec, value, number = raw["RELAXATION_LENGTH"]
        try:
            length = float(_unquote(value)) * units["LENGTH"]
        except ValueError:
            raise TyreFileError(f"{path}:{number}: [{sec}] RELAXATION_LENGTH: expected a number, "
                                f"got {value!r}") from None
        values.setdefault("RELAX_LENGTH_X", length)
        values.setdefault("RELAX_LENGTH_Y", length)
    return values


def _parse_yaml(path: Path, text: str) -> dict[str, float | str]:
    try:
        data = yaml12.load(text)
    except yaml.YAMLError as exc:
        raise TyreFileError(f"{path}: not valid YAML ({str(exc).splitlines()[0]})") from None
    if not isinstance(data, dict):
        raise TyreFileError(f"{path}: expected a mapping of tyre parameters")
    fmt = str(data.get("property_file_format", "")).upper()
    if fmt != "FIALA":
        raise TyreFileError(f"{path}: property_file_format: expected 'FIALA', got {fmt or 'nothing'!r}")
    values = {}
    allowed = {k.lower(): k for k in (*_DIMENSIONS, *_WORD_KEYS)}
    for key, value in data.items():
        if key in ("property_file_format", "units", "description", "source"):
            continue
        if key not in allowed:
            raise TyreFileError(f"{path}: {key}: unknown key; expected one of "
                                f"{', '.join(sorted(allowed))}")
        if allowed[key] in _WORD_KEYS:
            # A word (checked by FialaParameters); YAML's bools (off, no) pass through as such.
            values[allowed[key]] = value.upper() if isinstance(value, str) else value
            continue
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise TyreFileError(f"{path}: {key}: expected a number (SI units), got {value!r}")
        values[allowed[key]] = float(value)
    return values


def _strip_comment(line: str) -> str:
    """Drop what follows ``!`` or ``$`` outside quotes."""
    quote = None
    for i, ch in enumerate(line):
        if quote:
            if ch == quote:
                quote = None
        elif ch in "'\"":
            quote = ch
        elif ch in "!$":
            return line[:i]
    return line


def _unquote(value: str) -> str:
    value = value.strip()
    if len(value) >= 2 and value[0] == value[-1] and value[0] in "'\"":
        return value[1:-1].strip()
    return value
