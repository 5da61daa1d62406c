"""The live spreadsheet: the computing forms as a workbook whose every computed cell is a
formula.

The formulas are not written by hand. The computation runs once more through the same code
(:func:`jerie.hand.forms.pair_forms`, :func:`jerie.hand.forms.strip_forms`) in a third arithmetic,
:class:`Formulas`, whose numbers are :class:`Node` objects: each carries its float64 value
and the expression it was computed by. A quantity written on a form becomes a cell; any
later quantity computed from it refers to that cell. So the workbook holds, for every
computed cell, the formula of the paper as the code evaluates it, in the same order of
operations (explicit parentheses), referring to the cells it depends on: a student who
changes a reading in LibreOffice or Excel sees every form follow.

Layout: one sheet per form (``Readings`` holds the readings and constants as values), row 1
the form's title; the constants of the form (quantity, value) from row 3; the rows of the
points below them. The sheet ``Result`` has in A1:A5 the labels ``omega``, ``phi``,
``kappa``, ``by/bx``, ``bz/bx`` and in B1:B5 the formulas of the final elements.

:func:`recalculate` has LibreOffice (headless, a fresh profile) compute the workbook and
reads every sheet back from CSV, for the test that compares every computed cell with the
Python float64 values.
"""

from __future__ import annotations

import csv
import math
import numbers
import shutil
import subprocess
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .. import arith
from .desk import gauss_elimination

# --- the formula arithmetic ---------------------------------------------------------------

_PREC = {"+": 1, "-": 1, "*": 2, "/": 2, "neg": 3, "^": 4}
_ATOM = 5


def _is_number(x):
    return isinstance(x, numbers.Number) and not isinstance(x, (bool, np.bool_, Node))


def _value(x):
    return x.value if isinstance(x, Node) else float(x)


class Node:
    """A number of the spreadsheet: its float64 ``value`` and how it was computed.

    ``op`` is ``"input"`` (a reading: a value cell), ``"written"`` (a quantity written on a
    form: a cell whose formula is its argument), an operator (+ - * / ^ neg) or a function
    (COS, SIN, TAN, SEC, ATAN2, ASIN, SQRT, ABS). ``cell`` (sheet, coordinate) once the
    quantity has its place in the workbook. Comparisons and ``float`` use the value, so a
    computation takes the float64 run's path.
    """

    __slots__ = ("value", "op", "args", "cell")

    def __init__(self, value, op, args=()):
        self.value = float(value)
        self.op = op
        self.args = args
        self.cell = None

    # arithmetic, with the folding of exact zeros and ones that the code's literals make
    def _binary(self, other, op, reflected=False):
        if not (isinstance(other, Node) or _is_number(other)):
            return NotImplemented
        a, b = (other, self) if reflected else (self, other)
        return combine(op, a, b)

    def __add__(self, other):
        return self._binary(other, "+")

    def __radd__(self, other):
        return self._binary(other, "+", True)

    def __sub__(self, other):
        return self._binary(other, "-")

    def __rsub__(self, other):
        return self._binary(other, "-", True)

    def __mul__(self, other):
        return self._binary(other, "*")

    def __rmul__(self, other):
        return self._binary(other, "*", True)

    def __truediv__(self, other):
        return self._binary(other, "/")

    def __rtruediv__(self, other):
        return self._binary(other, "/", True)

    def __pow__(self, other):
        return self._binary(other, "^")

    def __neg__(self):
        return Node(-self.value, "neg", (self,))

    def __pos__(self):
        return self

    def __abs__(self):
        return Node(abs(self.value), "ABS", (self,))

    def __lt__(self, other):
        return self.value < _value(other)

    def __le__(self, other):
        return self.value <= _value(other)

    def __gt__(self, other):
        return self.value > _value(other)

    def __ge__(self, other):
        return self.value >= _value(other)

    def __eq__(self, other):
        return isinstance(other, (Node, numbers.Number)) and self.value == _value(other)

    def __ne__(self, other):
        return not self.__eq__(other)

    __hash__ = object.__hash__

    def __float__(self):
        return self.value

    def __int__(self):
        return int(self.value)

    def __bool__(self):
        return self.value != 0

    def __format__(self, spec):
        return format(self.value, spec)

    def __repr__(self):
        return f"Node({self.value!r}, {self.op})"


def combine(op, a, b):
    """a op b as a Node; exact literal zeros and ones fold away (0 + x = x, x * 0 = 0)."""
    if op == "+":
        if _is_number(a) and a == 0:
            return b
        if _is_number(b) and b == 0:
            return a
        value = _value(a) + _value(b)
    elif op == "-":
        if _is_number(b) and b == 0:
            return a
        if _is_number(a) and a == 0:
            return -b
        value = _value(a) - _value(b)
    elif op == "*":
        if (_is_number(a) and a == 0) or (_is_number(b) and b == 0):
            return 0.0
        if _is_number(a) and a == 1:
            return b
        if _is_number(b) and b == 1:
            return a
        value = _value(a) * _value(b)
    elif op == "/":
        if _is_number(b) and b == 1:
            return a
        value = _value(a) / _value(b)
    else:
        value = _value(a) ** _value(b)
    return Node(value, op, (a, b))


FUNCTIONS = {"cos": ("COS", math.cos), "sin": ("SIN", math.sin), "tan": ("TAN", math.tan),
             "sec": ("SEC", lambda a: 1.0 / math.cos(a)), "arcsin": ("ASIN", math.asin),
             "sqrt": ("SQRT", math.sqrt)}


class Formulas(arith.Arithmetic):
    """The spreadsheet arithmetic: numbers are :class:`Node` objects (see the module
    docstring). Readings become input cells, written quantities formula cells."""

    name = "formulas"

    def _each(self, fn, *values):
        arrays = np.broadcast_arrays(*(np.asarray(v, dtype=object) for v in values))
        out = np.empty(arrays[0].shape, dtype=object)
        for index in np.ndindex(out.shape):
            out[index] = fn(*(a[index] for a in arrays))
        return out

    def asarray(self, value, name=None):
        return self._each(lambda v: v if isinstance(v, Node) else Node(float(v), "input"), value)

    def written(self, value, kind, name=None):
        def one(v):
            if v is None:
                return None
            return Node(_value(v), "written", (v,))
        return self._each(one, value)

    def _function(self, name, value):
        excel, fn = FUNCTIONS[name]
        return self._each(lambda v: Node(fn(_value(v)), excel, (v,)), value)

    def cos(self, angle):
        return self._function("cos", angle)

    def sin(self, angle):
        return self._function("sin", angle)

    def tan(self, angle):
        return self._function("tan", angle)

    def sec(self, angle):
        return self._function("sec", angle)

    def arcsin(self, value):
        return self._function("arcsin", value)

    def sqrt(self, value):
        return self._function("sqrt", value)

    def arctan2(self, y, x):
        return self._each(lambda b, a: Node(math.atan2(_value(b), _value(a)), "ATAN2", (a, b)),
                          y, x)

    def solve(self, matrix, rhs):
        """Gauss's elimination (:func:`jerie.hand.desk.gauss_elimination`): every reduced
        coefficient a cell."""
        return gauss_elimination(matrix, rhs)


# --- rendering ----------------------------------------------------------------------------

def column_letter(index):
    """1 -> A, 27 -> AA."""
    letters = ""
    while index:
        index, rest = divmod(index - 1, 26)
        letters = chr(65 + rest) + letters
    return letters


def reference(cell, sheet):
    """A cell reference, with its sheet where it lies on another sheet."""
    where, coordinate = cell
    return coordinate if where == sheet else f"'{where}'!{coordinate}"


def _number(x):
    x = float(x)
    text = repr(x) if x != int(x) or abs(x) >= 1e15 else str(int(x))
    return text.replace("e", "E")


def render(x, sheet, top=False):
    """(text, precedence) of a number or Node as a spreadsheet expression on ``sheet``."""
    if not isinstance(x, Node):
        if x is None:
            return "0", _ATOM
        text = _number(x)
        return (text, _PREC["neg"]) if float(x) < 0 else (text, _ATOM)
    if x.cell is not None and not top:
        return reference(x.cell, sheet), _ATOM
    op, args = x.op, x.args
    if op == "input":
        return _number(x.value), _ATOM
    if op == "written":
        return render(args[0], sheet)
    if op in ("+", "-", "*", "/"):
        prec = _PREC[op]
        left, lp = render(args[0], sheet)
        right, rp = render(args[1], sheet)
        if lp < prec or lp == _PREC["neg"]:
            left = f"({left})"
        if rp <= prec or rp == _PREC["neg"]:
            right = f"({right})"
        return f"{left}{op}{right}", prec
    if op == "^":
        base, bp = render(args[0], sheet)
        exponent, ep = render(args[1], sheet)
        if bp < _ATOM:
            base = f"({base})"
        if ep < _ATOM:
            exponent = f"({exponent})"
        return f"{base}^{exponent}", _PREC["^"]
    if op == "neg":
        inner, ip = render(args[0], sheet)
        return f"-({inner})" if ip < _ATOM else f"-{inner}", _PREC["neg"]
    if op == "SEC":
        inner, _ = render(args[0], sheet)
        return f"1/COS({inner})", _PREC["/"]
    if op == "ATAN2":            # the spreadsheet's ATAN2(x, y) is atan2(y, x)
        a, _ = render(args[0], sheet)
        b, _ = render(args[1], sheet)
        return f"ATAN2({a},{b})", _ATOM
    inner = ",".join(render(a, sheet)[0] for a in args)
    return f"{op}({inner})", _ATOM


# --- the workbook -------------------------------------------------------------------------

NUMBER_FORMATS = {"coordinate": "0.000000", "parallax": "0.000000", "input": "0.000",
                  "ratio": "0.000000000", "function": "0.00000000", "factor": "0.000000000",
                  "quotient": "0.0000000000", "length": "0.000000", "angle": "0.000000000",
                  "element": "0.000000000"}


@dataclass
class Workbook:
    """A workbook ready to save: ``book`` (openpyxl), ``computed`` the formula cells with
    their float64 values {(sheet, coordinate): value}, ``values`` the value cells."""

    book: object
    computed: dict = field(default_factory=dict)
    values: dict = field(default_factory=dict)

    def save(self, path):
        self.book.save(path)
        return Path(path)


SHEET_NAME_LENGTH = 31


def _sheet_name(form):
    name = form.name if form.model <= 1 or form.name.startswith("M") else f"M{form.model} {form.name}"
    return name[:SHEET_NAME_LENGTH]


def _cells_of_form(form):
    """[(row, column, value, kind)] of a form laid out from row 3 (row 1 the title)."""
    cells = []
    row = 3
    if form.head is not None:
        cells.append((row, 1, "quantity", None))
        cells.append((row, 2, "value", None))
        for quantity, value in zip(form.head["quantity"], form.head["value"]):
            row += 1
            cells.append((row, 1, str(quantity), None))
            cells.append((row, 2, value, form.kinds.get(quantity)))
        row += 2
    if form.body is not None:
        body = form.body
        cells.append((row, 1, body.index.name or "", None))
        for j, column in enumerate(body.columns, start=2):
            cells.append((row, j, str(column), None))
        for name, values in zip(body.index, body.itertuples(index=False)):
            row += 1
            cells.append((row, 1, str(name), None))
            for j, value in enumerate(values, start=2):
                kind = form.kinds.get(body.columns[j - 2])
                if form.group == "elements":
                    kind = "angle" if name in ("ω", "φ", "κ") else "ratio"
                cells.append((row, j, value, kind))
    return cells


def _scalar(value):
    if isinstance(value, np.ndarray) and value.ndim == 0:
        return value[()]
    return value


def build_workbook(computation, result_nodes=None, extra_sheets=()) -> Workbook:
    """The workbook of a computation made in the :class:`Formulas` arithmetic.

    Every form becomes a sheet; every Node in it gets its cell (the first place it appears;
    later places refer to it). ``result_nodes`` (default the final elements of a pair)
    are the five quantities of the sheet ``Result`` (A1:A5 labels, B1:B5 formulas);
    ``extra_sheets`` (name, [(row, column, value)]) are added after it.
    """
    from openpyxl import Workbook as Book

    book = Book()
    book.remove(book.active)
    placed = []                       # (sheet name, coordinate, node, kind)
    plain = []                        # (sheet, coordinate, value) numbers and texts
    sheets = {}
    for form in computation.forms:
        name = _sheet_name(form)
        ws = book.create_sheet(name)
        sheets[name] = ws
        ws.cell(row=1, column=1, value=form.title)
        for row, column, value, kind in _cells_of_form(form):
            value = _scalar(value)
            coordinate = f"{column_letter(column)}{row}"
            if isinstance(value, Node):
                if value.cell is None:
                    value.cell = (name, coordinate)
                placed.append((name, coordinate, value, kind))
            elif value is None:
                continue
            else:
                plain.append((name, coordinate, value, kind))
    if result_nodes is None:
        result_nodes = [("omega", computation.result.elements.omega),
                        ("phi", computation.result.elements.phi),
                        ("kappa", computation.result.elements.kappa),
                        ("by/bx", computation.result.elements.by_bx),
                        ("bz/bx", computation.result.elements.bz_bx)]
    ws = book.create_sheet("Result")
    sheets["Result"] = ws
    for i, (label, node) in enumerate(result_nodes, start=1):
        plain.append(("Result", f"A{i}", label, None))
        node = _scalar(node)
        if isinstance(node, Node):
            if node.cell is None:
                node.cell = ("Result", f"B{i}")
            placed.append(("Result", f"B{i}", node, "element"))
        else:
            plain.append(("Result", f"B{i}", node, "element"))
    for sheet_name, cells in extra_sheets:
        ws = book.create_sheet(sheet_name)
        sheets[sheet_name] = ws
        for row, column, value, kind in cells:
            value = _scalar(value)
            coordinate = f"{column_letter(column)}{row}"
            if isinstance(value, Node):
                if value.cell is None:
                    value.cell = (sheet_name, coordinate)
                placed.append((sheet_name, coordinate, value, kind))
            elif value is not None:
                plain.append((sheet_name, coordinate, value, kind))
    out = Workbook(book)
    for sheet_name, coordinate, value, kind in plain:
        cell = sheets[sheet_name][coordinate]
        cell.value = float(value) if _is_number(value) else value
        if _is_number(value):
            out.values[(sheet_name, coordinate)] = float(value)
            if kind in NUMBER_FORMATS:
                cell.number_format = NUMBER_FORMATS[kind]
    for sheet_name, coordinate, node, kind in placed:
        cell = sheets[sheet_name][coordinate]
        if node.cell == (sheet_name, coordinate) and node.op == "input":
            cell.value = node.value
            out.values[(sheet_name, coordinate)] = node.value
        else:
            if node.cell == (sheet_name, coordinate):
                cell.value = "=" + render(node, sheet_name, top=True)[0]
            else:
                cell.value = "=" + reference(node.cell, sheet_name)
            out.computed[(sheet_name, coordinate)] = node.value
        if kind in NUMBER_FORMATS:
            cell.number_format = NUMBER_FORMATS[kind]
    for ws in book.worksheets:
        ws.column_dimensions["A"].width = 28
    return out


def pair_workbook(x, y, x_star, y_star, f, roles, points=None, method="mountain",
                  tolerance=1e-4, max_iterations=50):
    """The live spreadsheet of one dependent pair (float64 formulas). Returns
    (Workbook, Computation)."""
    from .forms import pair_forms

    computation = pair_forms(x, y, x_star, y_star, f, roles, points=points, method=method,
                             arithmetic=Formulas(), tolerance=tolerance,
                             max_iterations=max_iterations)
    return build_workbook(computation), computation


# --- LibreOffice --------------------------------------------------------------------------

class LibreOfficeMissing(RuntimeError):
    """soffice is not installed (Debian package libreoffice-calc)."""


def soffice():
    """The path of LibreOffice's ``soffice`` (raises :class:`LibreOfficeMissing`)."""
    path = shutil.which("soffice") or shutil.which("libreoffice")
    if path is None:
        raise LibreOfficeMissing("LibreOffice is not installed: soffice was not found on PATH "
                                 "(Debian: apt-get install libreoffice-calc)")
    return path


def recalculate(*paths, timeout=240):
    """Have LibreOffice (headless, a fresh profile) compute the workbooks ``paths`` and
    return every sheet of each as read back from CSV: {path: {sheet: rows of strings}}
    (with one path: {sheet: rows}).

    One soffice run converts all files and all their sheets (the CSV filter option ``-1``:
    one file per sheet); cell values are written as computed, not as formatted ("save cell
    contents as shown" off), with 15 significant digits.
    """
    paths = [Path(p) for p in paths]
    program = soffice()
    with tempfile.TemporaryDirectory(prefix="jerie-lo-") as tmp:
        tmp = Path(tmp)
        profile = (tmp / "profile").as_uri()
        out = tmp / "csv"
        command = [program, f"-env:UserInstallation={profile}", "--headless", "--norestore",
                   "--convert-to",
                   "csv:Text - txt - csv (StarCalc):44,34,76,1,,0,false,true,false,false,false,-1",
                   "--outdir", str(out), *map(str, paths)]
        done = subprocess.run(command, capture_output=True, text=True, timeout=timeout)
        files = sorted(out.glob("*.csv")) if out.exists() else []
        if done.returncode != 0 or not files:
            raise RuntimeError(f"LibreOffice did not convert {', '.join(map(str, paths))}: "
                               f"exit {done.returncode}, "
                               f"{done.stderr.strip() or done.stdout.strip()}")
        result = {}
        for path in paths:
            sheets = {}
            for file in files:
                if file.stem.startswith(path.stem + "-"):
                    with open(file, newline="", encoding="utf-8") as handle:
                        sheets[file.stem[len(path.stem) + 1:]] = list(csv.reader(handle))
            result[path] = sheets
    return result[paths[0]] if len(paths) == 1 else result


def cell_of(sheets, sheet, coordinate):
    """The text of a cell (``"B12"``) in the CSV rows of :func:`recalculate`."""
    letters = "".join(c for c in coordinate if c.isalpha())
    row = int(coordinate[len(letters):])
    column = 0
    for c in letters:
        column = column * 26 + ord(c) - 64
    rows = sheets[sheet]
    if row > len(rows) or column > len(rows[row - 1]):
        return ""
    return rows[row - 1][column - 1]


def strip_workbook(observations, f, control, method="mountain", tolerance=1e-4,
                   levelling="first-order", max_iterations=50):
    """The live spreadsheet of a strip (float64 formulas): every form a sheet; ``Result``
    A1:B5 the elements of the last model's relative orientation, and a sheet ``Photos``
    with the projection centres and elements of every photograph (formulas). Returns
    (Workbook, Computation)."""
    from .forms import strip_forms

    computation = strip_forms(observations, f, control, method=method, arithmetic=Formulas(),
                              tolerance=tolerance, levelling=levelling,
                              max_iterations=max_iterations)
    strip = computation.result
    last = strip.models[-1].pair.elements
    result = [("omega", last.omega), ("phi", last.phi), ("kappa", last.kappa),
              ("by/bx", last.by_bx), ("bz/bx", last.bz_bx)]
    cells = [(1, 1, "Projection centres and elements of the photographs in the strip "
                    "system (metres, radians)", None)]
    for j, label in enumerate(("photo", "X0", "Y0", "Z0", "omega", "phi", "kappa"), start=1):
        cells.append((3, j, label, None))
    centres = np.asarray(strip.centres, dtype=object)
    for i, name in enumerate(strip.photo_names):
        row = 4 + i
        cells.append((row, 1, str(name), None))
        for j in range(3):
            cells.append((row, 2 + j, centres[i, j], "length"))
        for j, angles in enumerate((strip.omega, strip.phi, strip.kappa)):
            cells.append((row, 5 + j, np.asarray(angles, dtype=object)[i], "angle"))
    workbook = build_workbook(computation, result_nodes=result,
                              extra_sheets=[("Photos", cells)])
    return workbook, computation
