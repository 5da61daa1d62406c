"""Reading the measurement files: CSV tables with a header line, millimetres.

Accepted as they come: a byte-order mark, Windows (and old Macintosh) line endings, blank
lines, ``#`` comment lines, spaces around the values, empty trailing fields, column names in
any case, and what spreadsheets add: a first line ``sep=,`` and empty rows (``,,,,,``).
``-`` reads standard input. Every problem is reported as a :class:`~jerie.errors.InputError`
whose message names the file and, where one applies, the line: ``FILE:LINE: what is
wrong``. Unknown columns are not an error: they give a :class:`~jerie.errors.JerieWarning`
and are ignored.

The reading is bounded: a file must show a line end and no NUL byte in its first megabyte
(:data:`HEAD_BYTES`; ``/dev/zero`` is refused at once) and be at most :data:`MAX_BYTES`
long. The checks are vectorized over the lines; each fault is reported at the first line
that has one, as a line-by-line reading would.

The three file formats (header line, then a line per reading):

``jerie pair`` and ``jerie sheet`` (:func:`read_pair`)
    ``point,x_left,y_left,x_right,y_right[,gruber]``: per point the corrected picture
    coordinates of the left (already oriented) picture and the measured coordinates of the
    right (new) one, mm; ``gruber`` 1-6 (optional) the roles of the six points of section 4.
``jerie strip`` PHOTOS.csv (:func:`read_photos`)
    ``photo,point,x,y``: a line per point and photograph, picture coordinates in mm.
``jerie strip`` CONTROL.csv (:func:`read_control`)
    ``point,X,Y,Z``: ground coordinates of control points, metres, Z the height.
"""

from __future__ import annotations

import csv
import difflib
import math
import os
import re
import sys
import warnings
from dataclasses import dataclass, field
import operator
from operator import itemgetter

import numpy as np
import pandas as pd

from .errors import InputError, JerieWarning
from .settings import NEEDED
from .wording import plural

FORMAT_MM = 230.0
"""The side of the aerial photograph (mm): picture coordinates lie within +-FORMAT_MM/2 of
the principal point, and values beyond a whole format are not millimetres."""


@dataclass
class Table:
    """A parsed CSV table: the data and, per row, its line number in the file.

    Attributes
    ----------
    path : str
        The file name as given (used in messages).
    frame : pandas.DataFrame
        The known columns: numeric ones as floats, the others as stripped strings.
    lines : numpy.ndarray
        The line number in the file (from 1) of every row of ``frame``.
    header_line : int
        The line number of the header.
    texts : dict
        The non-numeric columns as lists of their stripped strings (what ``frame`` holds),
        for checks that go faster on Python strings than on pandas' string columns.
    """

    path: str
    frame: pd.DataFrame
    lines: np.ndarray
    header_line: int = 1
    texts: dict = field(default_factory=dict)

    def where(self, row=None):
        """``FILE:LINE`` of a row (by position), or ``FILE`` when ``row`` is None."""
        return self.path if row is None else f"{self.path}:{self.lines[row]}"


HEAD_BYTES = 1 << 20
"""The first part of a file (1 MiB) in which a text file must show a line end and no NUL
byte: a binary file, ``/dev/zero`` or an endless line is refused after reading only this."""

MAX_BYTES = 100 << 20
"""The largest file read (100 MiB, some two million lines of a pair file, far beyond any
block of photographs): the memory a reading takes is bounded."""

STDIN = "-"
"""The file name that means standard input (a file called ``-`` is ``./-``)."""

STDIN_NAME = "<stdin>"
"""The name of standard input in messages."""


def _read_bytes(path):
    """The bytes of a file (or of standard input for ``-``), and its name for messages.

    Reads at most :data:`MAX_BYTES`; refuses after the first :data:`HEAD_BYTES` a file
    with NUL bytes (not UTF-16) or without a line end.
    """
    name = str(path)
    if name == "":
        raise InputError("the file name is empty ('') (give a CSV file, or - for standard "
                         "input)")
    if name == STDIN:
        if sys.stdin is None:
            raise InputError(f"{STDIN_NAME}: there is no standard input to read")
        name, stream, close = STDIN_NAME, sys.stdin.buffer, False
    else:
        if os.path.isdir(path):
            raise InputError(f"{name}: is a folder, not a CSV file")
        try:
            stream, close = open(path, "rb"), True
        except OSError as error:
            raise InputError(f"{name}: cannot read the file ({error.strerror or error})") \
                from None
    try:
        head = stream.read(HEAD_BYTES)
        utf16 = head[:2] in (b"\xff\xfe", b"\xfe\xff")
        if not utf16 and b"\x00" in head:
            raise InputError(f"{name}: the file is not a CSV text file (it holds NUL bytes)")
        if len(head) == HEAD_BYTES and b"\n" not in head and b"\r" not in head:
            raise InputError(f"{name}: the file is not a CSV text file (no line end in its "
                             f"first {HEAD_BYTES >> 20} MB)")
        rest = stream.read(MAX_BYTES + 1 - len(head))
    except OSError as error:
        raise InputError(f"{name}: cannot read the file ({error.strerror or error})") from None
    finally:
        if close:
            stream.close()
    if len(head) + len(rest) > MAX_BYTES:
        raise InputError(f"{name}: the file is larger than {MAX_BYTES >> 20} MB; jerie reads "
                         f"measurement files up to that size")
    return name, head + rest


_SEPARATOR_LINE = re.compile(r'^\s*"?sep=(.?)"?\s*$', re.IGNORECASE)


def _text_lines(name, raw):
    """The lines of a file's bytes, as (line numbers, texts), blank, comment and empty
    lines out.

    UTF-8 (with or without a byte-order mark), or UTF-16 with its byte-order mark (what
    some spreadsheets save as "Unicode text"). Empty lines are those of nothing but commas
    and spaces (a spreadsheet's empty rows); a first line ``sep=,`` (Excel's separator
    line) is skipped.
    """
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
    every = text.split("\n")
    numbers = [i + 1 for i, line in enumerate(every)
               if line[:1].isalnum() or (line.replace(",", "").strip()
                                         and not line.lstrip().startswith("#"))]
    lines = [every[i - 1] for i in numbers]
    if lines:
        separator = _SEPARATOR_LINE.match(lines[0])
        if separator and separator.group(1) == ",":
            del numbers[0], lines[0]
        elif separator:
            kind = {";": "semicolons", "\t": "tabs"}.get(separator.group(1),
                                                        repr(separator.group(1)))
            raise InputError(f"{name}:{numbers[0]}: the columns are separated by {kind} "
                             f"(the line {lines[0].strip(' ')!r}); jerie reads "
                             f"comma-separated files (decimal point, not comma)")
    return numbers, lines


def _fields(name, line_no, line):
    """One CSV line split into stripped fields (quotes as in RFC 4180)."""
    try:
        rows = list(csv.reader([line], skipinitialspace=True, strict=True))
    except csv.Error as error:
        raise InputError(f"{name}:{line_no}: cannot read this CSV line ({error})") from None
    return [field.strip() for field in rows[0]] if rows else []


def _commas_per_line(lines):
    """The number of commas on each line, counted with numpy over the bytes of all lines."""
    text = np.frombuffer("\n".join(lines).encode("utf-8"), dtype=np.uint8)
    commas = np.concatenate([[0], np.cumsum(text == ord(","))])
    ends = np.concatenate([np.flatnonzero(text == ord("\n")), [text.size]])
    return np.diff(commas[np.concatenate([[0], ends])])


def _split(name, numbers, lines, width):
    """The fields of the lines: a function ``column(j, rows)`` giving field j of the first
    ``rows`` lines (unstripped), the number of fields of every line (empty fields beyond
    ``width`` not counted), and the first line that the CSV rules cannot read as (row,
    InputError), or None.

    Lines without a quote are split at the commas: when every line has ``width`` fields
    (the common case) all at once, in one split of the whole text; lines with a quote (rare)
    go through the csv module, line by line, as :func:`_fields`.
    """
    quoted = any('"' in line for line in lines)
    if not quoted:
        counts = _commas_per_line(lines) + 1
        if np.all(counts == width):
            fields = ",".join(lines).split(",")
            return (lambda j, rows: fields[j:rows * width:width]), counts, None
    rows, broken = [], None
    for row, line in enumerate(lines):
        if quoted and '"' in line:
            try:
                rows.append(_fields(name, numbers[row], line))
            except InputError as error:
                broken = (row, error)
                break
        else:
            rows.append(line.split(","))
    counts = np.fromiter(map(len, rows), dtype=int, count=len(rows))
    for row in np.flatnonzero(counts > width):          # empty trailing fields
        if not any(field.strip() for field in rows[row][width:]):
            rows[row] = rows[row][:width]
            counts[row] = width
    return (lambda j, upto: list(map(itemgetter(j), rows[:upto]))), counts, broken


def _parse_floats(texts):
    """The floats of ``texts`` (Python's ``float``) and the row of the first one that is
    not a finite number (or None); the values from that row on are NaN."""
    n = len(texts)
    try:
        values = np.fromiter(map(float, texts), dtype=float, count=n)
    except ValueError:
        values = np.full(n, np.nan)
        for row, text in enumerate(texts):
            try:
                values[row] = float(text)
            except ValueError:
                break
    bad = np.flatnonzero(~np.isfinite(values))
    return values, (int(bad[0]) if bad.size else None)


def _raise(error):
    raise error


def _first(*faults):
    """Raise the first of several faults (row or None, rank on the line, a function that
    raises it): by row, then by rank."""
    found = [f for f in faults if f[0] is not None]
    if found:
        min(found, key=lambda f: (f[0], f[1]))[2]()


def read_table(path, required, optional=(), numeric=()):
    """Read a CSV file with the ``required`` columns (and ``optional`` ones).

    Column names are matched regardless of case. The checks are vectorized over the lines;
    a fault is reported at the first line that has one (on a line: the CSV rules, then the
    number of fields, then the numeric columns in the order of ``required``, ``optional``).

    Parameters
    ----------
    path : str or path-like
        The file (``-``: standard input); its name as given appears in the messages.
    required : sequence of str
        Columns that must be in the header (any order).
    optional : sequence of str
        Columns that may be there.
    numeric : sequence of str
        Columns (of the two above) that must hold finite numbers on every line.

    Returns
    -------
    Table
        Numeric columns as floats, the others as stripped strings.

    Raises
    ------
    InputError
        The name is empty or a directory; the file cannot be read, is not UTF-8 text, holds
        NUL bytes or no line end in its first megabyte, is larger than :data:`MAX_BYTES`,
        is empty or has a header only; a required column is missing or a column is named
        twice; a line has more fields than the header; a numeric value is not a number,
        NaN or infinite.

    Warns
    -----
    JerieWarning
        Unknown columns: they are ignored.
    """
    asked = [c.lower() for c in (*required, *optional)]
    if len(set(asked)) < len(asked):
        raise ValueError(f"columns asked for twice (names are compared regardless of case): "
                         f"{', '.join((*required, *optional))}")
    name, raw = _read_bytes(path)
    numbers, lines = _text_lines(name, raw)
    if not lines:
        raise InputError(f"{name}: the file is empty (expected a header line: "
                         f"{','.join(required)})")
    header_line, header = numbers[0], _fields(name, numbers[0], lines[0])
    while header and header[-1] == "":                  # empty trailing fields
        header.pop()
    known = _check_header(name, header_line, header, required, optional)
    numbers, lines = numbers[1:], lines[1:]
    if not lines:
        raise InputError(f"{name}: the file has a header but no data lines")
    width = len(header)
    column, counts, broken = _split(name, numbers, lines, width)
    faults = []                                         # (row, rank on the line, raise it)
    wrong = np.flatnonzero(counts != width)
    if wrong.size:
        row = int(wrong[0])
        message = (f"{name}:{numbers[row]}: {counts[row]} field(s), but the header (line "
                   f"{header_line}) has {width}: {','.join(header)}")
        faults.append((row, 1, lambda: _raise(InputError(message))))
    if broken is not None:
        faults.append((broken[0], 0, lambda: _raise(broken[1])))
    good = min((f[0] for f in faults), default=len(lines))    # the lines before any fault
    columns = [c for c in (*required, *optional) if c in known]
    data = {}
    for rank, c in enumerate(columns, start=2):
        texts = list(map(str.strip, column(known[c], good)))
        if c in numeric:
            data[c], bad = _parse_floats(texts)
            if bad is not None:
                faults.append((bad, rank, lambda t=texts[bad], r=bad, c=c:
                               _number(t, f"{name}:{numbers[r]}", c)))
        else:
            data[c] = texts
    _first(*faults)
    frame = pd.DataFrame(data, columns=columns, index=pd.RangeIndex(len(lines)))
    texts = {c: data[c] for c in columns if c not in numeric}
    return Table(name, frame, np.array(numbers), header_line, texts)


def _check_header(name, line, header, required, optional):
    """Missing, doubled and unknown columns of a header (unknown ones: a warning); names
    are compared regardless of case. Returns the column of each known name present."""
    lowered = [h.lower() for h in header]
    canonical = {c.lower(): c for c in (*required, *optional)}
    missing = [c for c in required if c.lower() not in lowered]
    if missing:
        if len(header) == 1 and (";" in header[0] or "\t" in header[0]):
            separator = "semicolons" if ";" in header[0] else "tabs"
            raise InputError(f"{name}:{line}: the columns are separated by {separator}; "
                             f"jerie reads comma-separated files (decimal point, not comma) "
                             f"with the header {','.join(required)}")
        asked = {c.lower() for c in required}
        hint = _closest(missing[0], [h for h in header if h.lower() not in asked])
        s = "s" if len(missing) > 1 else ""
        raise InputError(f"{name}:{line}: missing column{s} "
                         + ", ".join(repr(c) for c in missing)
                         + (f" (is {hint!r} a misspelling?)" if hint else "")
                         + f"; the header must have {','.join(required)}")
    named = [canonical.get(h.lower(), h) for h in header if h]    # known names in any case
    duplicated = sorted({h for h in named if named.count(h) > 1})
    if duplicated:
        raise InputError(f"{name}:{line}: column {duplicated[0]!r} appears twice in the header")
    unknown = [h if h else f"(unnamed column {i + 1})" for i, h in enumerate(header)
               if h.lower() not in canonical]
    if unknown:
        warnings.warn(f"{name}:{line}: ignoring unknown column{'s' if len(unknown) > 1 else ''}"
                      f" {', '.join(unknown)} (the known ones are "
                      f"{','.join((*required, *optional))})", JerieWarning, stacklevel=3)
    return {canonical[h]: i for i, h in enumerate(lowered) if h in canonical}


def _number(text, where, column):
    """A finite float from a field, or the InputError that names the line and column."""
    try:
        value = float(text)
    except ValueError:
        what = "empty" if text == "" else f"not a number: {text!r}"
        hint = " (use a decimal point, not a comma)" if "," in text else ""
        raise InputError(f"{where}: column {column!r} is {what}{hint}") from None
    if not math.isfinite(value):
        raise InputError(f"{where}: column {column!r} is {text} (a finite number is needed)")
    return value


def _closest(word, candidates):
    """A header entry that looks like a misspelling of ``word`` (or None)."""
    lowered = {c.lower(): c for c in candidates}
    if word.lower() in lowered:
        return lowered[word.lower()]
    match = difflib.get_close_matches(word, candidates, n=1, cutoff=0.6)
    return match[0] if match else None


PAIR_COLUMNS = ("point", "x_left", "y_left", "x_right", "y_right")
PAIR_COORDINATES = PAIR_COLUMNS[1:]


def check_millimetres(table, columns, format_mm=FORMAT_MM):
    """Picture coordinates must be millimetres on a ``format_mm`` photograph.

    A value beyond a whole format (``format_mm``) from the principal point cannot be a
    picture coordinate in mm: if all values divided by 1000 fit the format it says they
    look like micrometres, else that the value lies outside the format. If every value is
    below ``format_mm``/1000 in size, they look like metres.

    Raises
    ------
    InputError
        ``FILE:LINE: x_right = 101447 lies outside a 230 mm format; the values look like
        micrometres ...``, or ``FILE: all picture coordinates are ... metres ...``.
    """
    values = table.frame[list(columns)].to_numpy(dtype=float)
    magnitude = np.abs(values)
    largest = magnitude.max()
    if largest > format_mm:
        row, col = np.unravel_index(np.argmax(magnitude), values.shape)
        looks = ("the values look like micrometres" if 1000 <= largest <= 1000 * format_mm
                 else "is it a picture coordinate from the principal point?")
        raise InputError(f"{table.where(row)}: {columns[col]} = {values[row, col]:g} lies "
                         f"outside a {format_mm:g} mm format; {looks} (picture coordinates "
                         f"must be millimetres)")
    if largest == 0:
        raise InputError(f"{table.path}: all picture coordinates are zero")
    if largest < format_mm / 1000:
        raise InputError(f"{table.path}: all picture coordinates are below "
                         f"{format_mm / 1000:g} in size; they look like metres (picture "
                         f"coordinates must be millimetres)")


def check_focal(f):
    """A principal distance in millimetres, positive and plausible for an aerial camera.

    Raises
    ------
    InputError
        ``--focal F: the principal distance must be a positive number of mm`` (zero,
        negative, NaN, infinite), or ``... an absurd principal distance ...`` outside 20 to
        2000 mm (in metres or micrometres by mistake).
    """
    try:
        f = float(f)
    except (TypeError, ValueError):
        raise InputError(f"--focal {f!r}: the principal distance must be a number of mm") \
            from None
    if not (math.isfinite(f) and f > 0):
        raise InputError(f"--focal {f:g}: the principal distance must be a positive number of mm")
    if not 20.0 <= f <= 2000.0:
        unit = "; it looks like metres" if f < 1 else ("; it looks like micrometres"
                                                       if f > 20000 else "")
        raise InputError(f"--focal {f:g}: an absurd principal distance for an aerial camera"
                         f"{unit} (expected millimetres, 20 to 2000)")


@dataclass
class PairInput:
    """A dependent pair as read from a file: points and coordinates, roles if given.

    Attributes
    ----------
    path : str
        The file name as given.
    points : list of str
        The point names, in file order.
    x, y : numpy.ndarray
        Corrected picture coordinates of the left (preceding) picture, mm.
    x_star, y_star : numpy.ndarray
        Measured picture coordinates of the right (new) picture, mm.
    roles : numpy.ndarray or None
        Rows of the points 1..6 of section 4 (from the ``gruber`` column), or None when the
        column is absent, empty, or (for the general method) incomplete.
    lines : numpy.ndarray
        The line number in the file of every point.
    gruber : dict
        The roles given in the file, role (1-6) to row.
    """

    path: str
    points: list
    x: np.ndarray
    y: np.ndarray
    x_star: np.ndarray
    y_star: np.ndarray
    roles: np.ndarray | None
    lines: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    gruber: dict = field(default_factory=dict)


def read_pair(path, method=None) -> PairInput:
    """Read a ``jerie pair`` file: ``point,x_left,y_left,x_right,y_right[,gruber]``.

    The left picture is the one already oriented (its corrected coordinates x, y), the
    right picture the new one (its measured x*, y*), both in mm; ``gruber`` (1-6,
    optional) gives the roles of the six points of section 4.

    Parameters
    ----------
    path : str or path-like
    method : {None, "general", "flat", "mountain"}
        With a method, the file must have as many points as it needs (five for general,
        six for flat and mountain), and for the general method an incomplete ``gruber``
        column is ignored. None (or flat, mountain): a ``gruber`` column in use must give
        all six roles.

    Returns
    -------
    PairInput

    Raises
    ------
    InputError
        Everything :func:`read_table` raises; a point without a name or given twice; a
        point measured on one picture only; coordinates that are not millimetres
        (:func:`check_millimetres`); too few points for the method; a ``gruber`` value
        other than 1-6, a role given twice, or missing.
    """
    table = read_table(path, PAIR_COLUMNS, optional=("gruber",))
    frame = table.frame
    _check_names(table, "point", "point", "point {name!r} appears twice (first on line "
                                          "{first})")
    _check_coordinates(table)
    check_millimetres(table, PAIR_COORDINATES)
    points = list(table.texts["point"])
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


def _first_row(mask):
    """The first row where ``mask`` holds, or None."""
    rows = np.flatnonzero(mask)
    return int(rows[0]) if rows.size else None


def _check_names(table, columns, what, twice=None):
    """The names in ``columns`` (one, or several naming a line together) are not empty
    (``the {what} has no name``) and, unless ``twice`` is None, not repeated (``twice``,
    formatted with the ``name``, the ``key`` of all columns and the line of its ``first``
    appearance), both at the first line at fault."""
    columns = [columns] if isinstance(columns, str) else list(columns)
    frame = table.frame
    empty = np.zeros(len(frame), dtype=bool)
    for column in columns:
        empty |= (frame[column] == "").to_numpy()
    repeated = (np.zeros_like(empty) if twice is None
                else frame.duplicated(columns, keep="first").to_numpy() & ~empty)
    row = _first_row(empty | repeated)
    if row is None:
        return
    if empty[row]:
        raise InputError(f"{table.where(row)}: the {what} has no name")
    key = frame[columns].iloc[row]
    first = _first_row((frame[columns] == key).all(axis=1).to_numpy())
    name = key.iloc[0] if len(columns) == 1 else tuple(key)
    raise InputError(f"{table.where(row)}: " + twice.format(name=name, key=tuple(key),
                                                              first=table.lines[first]))


def _check_coordinates(table):
    """The four coordinates of every point of a pair as floats (in place), or the first
    line at fault: no coordinates, one picture only (both of its coordinates empty), a
    value that is not a finite number."""
    frame, texts = table.frame, table.texts
    blank = {c: np.fromiter(map(operator.not_, texts[c]), dtype=bool, count=len(frame))
             for c in PAIR_COORDINATES}
    empty = {side: blank[f"x_{side}"] & blank[f"y_{side}"] for side in ("left", "right")}

    def nowhere(row):
        raise InputError(f"{table.where(row)}: point {frame['point'].iat[row]!r} has no "
                         f"coordinates")

    def one_picture(row, side, other):
        raise InputError(f"{table.where(row)}: point {frame['point'].iat[row]!r} is measured "
                         f"on the {other} picture only (x_{side}, y_{side} are empty); every "
                         f"point of a pair must be measured on both pictures")

    def faults(row, rank, report):
        return row, rank, lambda: report(row)

    found = [faults(_first_row(empty["left"] & empty["right"]), 0, nowhere),
             faults(_first_row(empty["left"]), 1, lambda r: one_picture(r, "left", "right")),
             faults(_first_row(empty["right"]), 2, lambda r: one_picture(r, "right", "left"))]
    values = {}
    for rank, c in enumerate(PAIR_COORDINATES, start=3):
        values[c], bad = _parse_floats(texts[c])
        found.append(faults(bad, rank, lambda r, c=c: _number(texts[c][r], table.where(r), c)))
    _first(*found)
    for c in PAIR_COORDINATES:
        frame[c] = values[c]
        del texts[c]


def _read_roles(table):
    """The ``gruber`` column: role (1-6) to row; a role twice or a bad value is an error
    (at the first line at fault)."""
    texts = table.texts["gruber"]
    given = np.array([t != "" for t in texts], dtype=bool)
    numbers = np.full(len(texts), np.nan)
    for row in np.flatnonzero(given):
        try:
            numbers[row] = float(texts[row])
        except ValueError:
            pass
    valid = given & np.isin(numbers, np.arange(1.0, 7.0))
    roles = pd.Series(np.where(valid, numbers, np.nan))
    repeated = roles.duplicated(keep="first").to_numpy() & valid
    row = _first_row((given & ~valid) | repeated)
    if row is not None:
        if not valid[row]:
            raise InputError(f"{table.where(row)}: gruber must be 1 to 6 (or empty), "
                             f"not {texts[row]!r}")
        first = _first_row(numbers == numbers[row])
        raise InputError(f"{table.where(row)}: gruber role {int(numbers[row])} is given twice "
                         f"(first on line {table.lines[first]})")
    return {int(numbers[row]): int(row) for row in np.flatnonzero(valid)}


PHOTOS_COLUMNS = ("photo", "point", "x", "y")
CONTROL_COLUMNS = ("point", "X", "Y", "Z")


def read_photos(path) -> Table:
    """Read a ``jerie strip`` PHOTOS file: ``photo,point,x,y``, picture coordinates in mm.

    Every point measured on every photograph, a line each; the strip order is the order in
    which photographs first appear in the file.

    Returns
    -------
    Table
        Columns photo, point (strings), x, y (floats).

    Raises
    ------
    InputError
        Everything :func:`read_table` raises; a photograph or point without a name; a
        point measured twice on one photograph; coordinates that are not millimetres.
    """
    table = read_table(path, PHOTOS_COLUMNS, numeric=("x", "y"))
    _check_names(table, "photo", "photograph")
    _check_names(table, ("photo", "point"), "point",
                 "point {key[1]!r} is measured twice on photograph {key[0]!r} (first on line "
                 "{first})")
    check_millimetres(table, ("x", "y"))
    return table


def read_control(path) -> Table:
    """Read a ``jerie strip`` CONTROL file: ``point,X,Y,Z``, ground coordinates in metres.

    X, Y horizontal (any orthogonal system, e.g. easting and northing), Z the height
    (upward).

    Returns
    -------
    Table
        Columns point (string), X, Y, Z (floats).

    Raises
    ------
    InputError
        Everything :func:`read_table` raises; a control point without a name or given twice.
    """
    table = read_table(path, CONTROL_COLUMNS, numeric=("X", "Y", "Z"))
    _check_names(table, "point", "control point",
                 "control point {name!r} is given twice (first on line {first})")
    return table
