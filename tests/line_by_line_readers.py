"""The line-by-line readers that :mod:`jerie.io` replaced, kept as the oracle of the
fuzz tests: on every input where their rules still apply (headers in the exact case, no
``sep=,`` line, no rows of commas only, a real file), the vectorized readers must give the
same table or the same message, line number included. A straightforward loop per line and
per field: slow (some 16,000 lines a second) but plain to read.
"""

from __future__ import annotations

import csv
import math
import warnings
from pathlib import Path

import numpy as np
import pandas as pd

from jerie.wording import plural
from jerie.errors import InputError, JerieWarning
from jerie.io import (NEEDED, PAIR_COLUMNS, PAIR_COORDINATES, PairInput, Table, _closest,
                      _number, check_millimetres)

CONTROL_COLUMNS = ("point", "X", "Y", "Z")
PHOTOS_COLUMNS = ("photo", "point", "x", "y")


def _text_lines(name, raw):
    """The lines of a file's bytes, as (line number, text), blank and comment lines out."""
    encoding = "utf-16" if raw[:2] in (b"\xff\xfe", b"\xfe\xff") else "utf-8-sig"
    if encoding == "utf-8-sig" and b"\x00" in raw:
        raise InputError(f"{name}: the file is not a CSV text file (it holds NUL bytes)")
    try:
        text = raw.decode(encoding)
    except UnicodeDecodeError as error:
        line = raw[:error.start].count(b"\n") + 1
        label = "UTF-16" if encoding == "utf-16" else "UTF-8"
        raise InputError(f"{name}:{line}: the file is not {label} text (save it as UTF-8 "
                         f"CSV)") from None
    if "\x00" in text:
        raise InputError(f"{name}: the file is not a CSV text file (it holds NUL characters)")
    text = text.replace("\r\n", "\n").replace("\r", "\n")
    return [(i + 1, line) for i, line in enumerate(text.split("\n"))
            if line.strip() and not line.lstrip().startswith("#")]


def _fields(name, line_no, line):
    """One CSV line split into stripped fields (quotes as in RFC 4180)."""
    try:
        rows = list(csv.reader([line], skipinitialspace=True, strict=True))
    except csv.Error as error:
        raise InputError(f"{name}:{line_no}: cannot read this CSV line ({error})") from None
    return [field.strip() for field in rows[0]] if rows else []


def read_table(path, required, optional=(), numeric=()):
    """Read a CSV file with the ``required`` columns (and ``optional`` ones)."""
    name = str(path)
    try:
        raw = Path(path).read_bytes()
    except OSError as error:
        raise InputError(f"{name}: cannot read the file ({error.strerror or error})") from None
    numbered = _text_lines(name, raw)
    if not numbered:
        raise InputError(f"{name}: the file is empty (expected a header line: "
                         f"{','.join(required)})")
    header_line, header = numbered[0][0], _fields(name, *numbered[0])
    while header and header[-1] == "":                  # empty trailing fields
        header.pop()
    _check_header(name, header_line, header, required, optional)
    body = numbered[1:]
    if not body:
        raise InputError(f"{name}: the file has a header but no data lines")
    columns = [c for c in (*required, *optional) if c in header]
    index = {c: header.index(c) for c in columns}
    data = {c: [] for c in columns}
    for line_no, line in body:
        row = _fields(name, line_no, line)
        if len(row) > len(header) and not any(row[len(header):]):
            row = row[:len(header)]                     # empty trailing fields
        if len(row) != len(header):
            raise InputError(f"{name}:{line_no}: {len(row)} field(s), but the header (line "
                             f"{header_line}) has {len(header)}: {','.join(header)}")
        for c in columns:
            value = row[index[c]]
            data[c].append(_number(value, f"{name}:{line_no}", c) if c in numeric else value)
    frame = pd.DataFrame(data, columns=columns, index=pd.RangeIndex(len(body)))
    return Table(name, frame, np.array([n for n, _ in body]), header_line)


def _check_header(name, line, header, required, optional):
    """Missing, doubled and unknown columns of a header (unknown ones: a warning)."""
    missing = [c for c in required if c not in header]
    if missing:
        if len(header) == 1 and (";" in header[0] or "\t" in header[0]):
            separator = "semicolons" if ";" in header[0] else "tabs"
            raise InputError(f"{name}:{line}: the columns are separated by {separator}; "
                             f"jerie reads comma-separated files (decimal point, not comma) "
                             f"with the header {','.join(required)}")
        hint = _closest(missing[0], [h for h in header if h not in required])
        s = "s" if len(missing) > 1 else ""
        raise InputError(f"{name}:{line}: missing column{s} "
                         + ", ".join(repr(c) for c in missing)
                         + (f" (is {hint!r} a misspelling?)" if hint else "")
                         + f"; the header must have {','.join(required)}")
    named = [h for h in header if h]
    duplicated = sorted({h for h in named if named.count(h) > 1})
    if duplicated:
        raise InputError(f"{name}:{line}: column {duplicated[0]!r} appears twice in the header")
    unknown = [h if h else f"(unnamed column {i + 1})" for i, h in enumerate(header)
               if h not in required and h not in optional]
    if unknown:
        warnings.warn(f"{name}:{line}: ignoring unknown column{'s' if len(unknown) > 1 else ''}"
                      f" {', '.join(unknown)} (the known ones are "
                      f"{','.join((*required, *optional))})", JerieWarning, stacklevel=3)


def read_pair(path, method=None) -> PairInput:
    """Read a ``jerie pair`` file: ``point,x_left,y_left,x_right,y_right[,gruber]``."""
    table = read_table(path, PAIR_COLUMNS, optional=("gruber",))
    frame = table.frame
    points = frame["point"].tolist()
    seen = {}
    for row, point in enumerate(points):
        if point == "":
            raise InputError(f"{table.where(row)}: the point has no name")
        if point in seen:
            raise InputError(f"{table.where(row)}: point {point!r} appears twice "
                             f"(first on line {table.lines[seen[point]]})")
        seen[point] = row
    coordinates = {c: [] for c in PAIR_COORDINATES}
    for row, point in enumerate(points):
        _one_picture_only(table, row, point)
        for c in PAIR_COORDINATES:
            coordinates[c].append(_number(frame[c].iat[row], table.where(row), c))
    for c in PAIR_COORDINATES:
        frame[c] = np.array(coordinates[c], dtype=float)
    check_millimetres(table, PAIR_COORDINATES)
    if method is not None and method in NEEDED and len(points) < NEEDED[method]:
        needs = ("at least five" if method == "general"
                 else "the six points of section 4")
        raise InputError(f"{table.path}: {plural(len(points), 'point')}; the {method} method needs "
                         f"{needs}")
    gruber = _read_roles(table) if "gruber" in frame else {}
    roles = None
    if gruber:
        absent = [r for r in range(1, 7) if r not in gruber]
        if not absent:
            roles = np.array([gruber[r] for r in range(1, 7)])
        elif method != "general":
            raise InputError(f"{table.path}: gruber role {absent[0]} is missing (the flat and "
                             f"mountain methods need points 1 to 6 of section 4, each once)")
    return PairInput(table.path, points, *(frame[c].to_numpy(dtype=float)
                                           for c in PAIR_COORDINATES),
                     roles, table.lines, gruber)


def _one_picture_only(table, row, point):
    """A point with both coordinates of one picture empty is measured on the other only."""
    frame = table.frame
    empty = {side: frame[f"x_{side}"].iat[row] == "" and frame[f"y_{side}"].iat[row] == ""
             for side in ("left", "right")}
    if empty["left"] and empty["right"]:
        raise InputError(f"{table.where(row)}: point {point!r} has no coordinates")
    for side, other in (("left", "right"), ("right", "left")):
        if empty[side]:
            raise InputError(f"{table.where(row)}: point {point!r} is measured on the {other} "
                             f"picture only (x_{side}, y_{side} are empty); every point of a "
                             f"pair must be measured on both pictures")


def _read_roles(table):
    """The ``gruber`` column: role (1-6) to row; a role twice or a bad value is an error."""
    roles = {}
    for row, value in enumerate(table.frame["gruber"]):
        if value == "":
            continue
        try:
            number = float(value)
        except ValueError:
            number = math.nan
        if not (number.is_integer() and 1 <= number <= 6):
            raise InputError(f"{table.where(row)}: gruber must be 1 to 6 (or empty), "
                             f"not {value!r}")
        role = int(number)
        if role in roles:
            raise InputError(f"{table.where(row)}: gruber role {role} is given twice "
                             f"(first on line {table.lines[roles[role]]})")
        roles[role] = row
    return roles


def _names(table, column, what):
    """The non-empty names of a column (an error names the line of an empty one)."""
    names = table.frame[column].tolist()
    for row, name in enumerate(names):
        if name == "":
            raise InputError(f"{table.where(row)}: the {what} has no name")
    return names


def read_photos(path) -> Table:
    """Read a ``jerie strip`` PHOTOS file: ``photo,point,x,y``, picture coordinates in mm."""
    table = read_table(path, PHOTOS_COLUMNS, numeric=("x", "y"))
    photos = _names(table, "photo", "photograph")
    points = _names(table, "point", "point")
    seen = {}
    for row, key in enumerate(zip(photos, points)):
        if key in seen:
            raise InputError(f"{table.where(row)}: point {key[1]!r} is measured twice on "
                             f"photograph {key[0]!r} (first on line {table.lines[seen[key]]})")
        seen[key] = row
    check_millimetres(table, ("x", "y"))
    return table


def read_control(path) -> Table:
    """Read a ``jerie strip`` CONTROL file: ``point,X,Y,Z``, ground coordinates in metres."""
    table = read_table(path, CONTROL_COLUMNS, numeric=("X", "Y", "Z"))
    seen = {}
    for row, point in enumerate(_names(table, "point", "control point")):
        if point in seen:
            raise InputError(f"{table.where(row)}: control point {point!r} is given twice "
                             f"(first on line {table.lines[seen[point]]})")
        seen[point] = row
    return table
