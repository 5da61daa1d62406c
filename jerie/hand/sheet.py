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

In float64 (:class:`Formulas`) the formulas are the paper's with spreadsheet functions (COS,
TAN, ATAN2 ...). The desk spreadsheet (:class:`DeskFormulas`, ``jerie sheet --desk
--xlsx``) is the desk calculator's computation: every written quantity is
``ROUND(formula, digits)`` with the decimals of its form, every operation that the
machine's ten digits could not hold is rounded to them, and sin, cos, tan, sec are looked
up in the sheet ``Tables`` (the desk calculator's five-place tables) by ``INDEX``/``MATCH``
with its linear interpolation, so that LibreOffice recomputes the desk computation digit
for digit.

Layout: one sheet per form (``Readings`` holds the readings and constants as values), row 1
the form's title; the constants of the form (quantity, value) from row 3; the rows of the
points below them. The sheet ``Result`` has the header ``model, omega, phi, kappa, by/bx,
bz/bx`` and a row per model in strip order, the final elements (radians, ratios) as
formulas referring to their cells.

:func:`recalculate` has LibreOffice (headless, a fresh profile) compute the workbook and
reads every sheet back from CSV, for the tests that compare every computed cell with the
Python float64 values and with the desk calculator's figures.
"""

from __future__ import annotations

import csv
import decimal
import math
import numbers
import operator
import shutil
import subprocess
import tempfile
from dataclasses import dataclass, field
from decimal import Decimal
from pathlib import Path

import numpy as np

from .. import arith
from ..parallax import ELEMENTS
from .desk import gauss_elimination
from .forms import ANGLE_NAMES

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

    __slots__ = ("value", "op", "args", "cell", "digits")

    def __init__(self, value, op, args=(), digits=None):
        self.value = float(value)
        self.op = op
        self.args = args
        self.cell = None
        self.digits = digits        # ROUND(..., digits) around the formula (the desk's)

    @staticmethod
    def _number(other):
        """``other`` (a node or a number) as a number of this kind of node, for comparing."""
        return _value(other)

    # arithmetic, with the folding of exact zeros and ones that the code's literals make
    def _binary(self, other, op, reflected=False):
        if not (isinstance(other, Node) or _is_number(other)):
            return NotImplemented
        a, b = (other, self) if reflected else (self, other)
        return type(self).combine(op, a, b)

    @classmethod
    def combine(cls, op, a, b):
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
        return self.value < self._number(other)

    def __le__(self, other):
        return self.value <= self._number(other)

    def __gt__(self, other):
        return self.value > self._number(other)

    def __ge__(self, other):
        return self.value >= self._number(other)

    def __eq__(self, other):
        return isinstance(other, (Node, numbers.Number)) and self.value == self._number(other)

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


_FOLDED = object()


def fold(op, a, b, zero=0.0):
    """The literal folding of a op b: 0 + x = x, x - 0 = x, 0 - x = -x, x * 0 = ``zero``,
    1 * x = x, x / 1 = x; :data:`_FOLDED` where nothing folds."""
    if op == "+":
        if _is_number(a) and a == 0:
            return b
        if _is_number(b) and b == 0:
            return a
    elif op == "-":
        if _is_number(b) and b == 0:
            return a
        if _is_number(a) and a == 0:
            return -b
    elif op == "*":
        if (_is_number(a) and a == 0) or (_is_number(b) and b == 0):
            return zero
        if _is_number(a) and a == 1:
            return b
        if _is_number(b) and b == 1:
            return a
    elif op == "/":
        if _is_number(b) and b == 1:
            return a
    return _FOLDED


_OPERATORS = {"+": operator.add, "-": operator.sub, "*": operator.mul, "/": operator.truediv,
              "^": operator.pow}


def combine(op, a, b):
    """a op b as a Node; exact literal zeros and ones fold away (0 + x = x, x * 0 = 0)."""
    folded = fold(op, a, b)
    if folded is not _FOLDED:
        return folded
    return Node(_OPERATORS[op](_value(a), _value(b)), op, (a, b))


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


# --- the desk spreadsheet: the desk calculator's arithmetic as formulas -------------------

TABLES = "Tables"
"""The sheet of the printed tables in the desk workbook."""

TABLE_COLUMNS = {"argument": "A", "sin": "B", "cos": "C", "tan": "D", "sec": "E"}


def _decimal(x):
    """A number of the desk spreadsheet as a Decimal (its value; literals exactly)."""
    if isinstance(x, DeskNode):
        return x.value
    if isinstance(x, Decimal):
        return x
    if isinstance(x, (int, np.integer)) and not isinstance(x, (bool, np.bool_)):
        return Decimal(int(x))
    return Decimal(repr(float(x)))


def _machine(value):
    """The digits kept when the machine rounded an operation (its ten significant digits),
    or None when the operation was exact: from the flags of the current Decimal context."""
    context = decimal.getcontext()
    if context.flags[decimal.Inexact] and value.is_finite() and not value.is_zero():
        return context.prec - 1 - value.adjusted()
    return None


def _exactly(function, *operands):
    """function(*operands) in the current Decimal context, and the digits it was rounded
    to (None: exact)."""
    context = decimal.getcontext()
    context.clear_flags()
    value = function(*operands)
    return value, _machine(value)


class DeskNode(Node):
    """A number of the desk spreadsheet: its ``value`` as the desk calculator has it (a
    Decimal) and how it was computed. An operation that the machine's ten digits could not
    hold exactly carries ``digits``: its formula is ``ROUND(..., digits)``, the machine's
    rounding to ten significant digits, so the spreadsheet rounds where the desk calculator
    did. ``op`` as for :class:`Node`, and ``"MATCH"`` / ``"INDEX"`` (a look-up in the sheet
    :data:`TABLES`), ``"SIGNED"`` (the sign of an angle given to a tabulated value)."""

    __slots__ = ()

    @staticmethod
    def _number(other):
        return _decimal(other)

    def __init__(self, value, op, args=(), digits=None):
        self.value = value
        self.op = op
        self.args = args
        self.cell = None
        self.digits = digits

    @classmethod
    def combine(cls, op, a, b):
        folded = fold(op, a, b, zero=0)
        if folded is not _FOLDED:
            return folded
        value, digits = _exactly(_OPERATORS[op], _decimal(a), _decimal(b))
        return DeskNode(value, op, (a, b), digits)

    def __neg__(self):
        value, digits = _exactly(operator.neg, self.value)
        return DeskNode(value, "neg", (self,), digits)

    def __abs__(self):
        value, digits = _exactly(operator.abs, self.value)
        return DeskNode(value, "ABS", (self,), digits)

    def __float__(self):
        return float(self.value)

    def __format__(self, spec):
        return format(float(self.value), spec)

    __hash__ = object.__hash__

    def __repr__(self):
        return f"DeskNode({self.value!r}, {self.op})"


def _rounded(x, quantum, rounding, op="written"):
    """x rounded to ``quantum`` (a written quantity, a tabulated value): ROUND(x, digits)."""
    value = _decimal(x).quantize(quantum, rounding=rounding)
    if value.is_zero():
        value = value.copy_abs()
    return DeskNode(value, op, (x,), -quantum.as_tuple().exponent)


class DeskFormulas(arith.Arithmetic):
    """The desk spreadsheet's arithmetic: the desk calculator ``desk``
    (:class:`jerie.hand.desk.DeskCalculator`) whose numbers are :class:`DeskNode` objects.

    Every value is the desk calculator's own (the same Decimal operations in the same
    context), and every formula says how the computer got it: a written quantity is
    ``ROUND(formula, digits)`` with the decimals of its form, an operation the machine
    rounded is ``ROUND(..., digits)`` to its ten significant digits, and sin, cos, tan, sec
    are looked up in the sheet :data:`TABLES` (the five-place tables the desk calculator
    uses) with the same linear interpolation: ``MATCH`` finds the entry below the argument,
    ``INDEX`` reads it and the next, the difference times the fraction of the interval,
    ``ROUND(..., 5)``. arctan2 and arcsin interpolate inversely in the same tables.
    LibreOffice recomputes the desk computation digit for digit (tests/test_sheet_desk.py).

    The look-ups take angles within a quarter circle (those of aerial photographs; the
    sign of sin and tan follows the angle's); the quadrant of arctan2 and the digits of
    each machine rounding are those of this computation (a reading changed in the
    spreadsheet keeps them).
    """

    name = "desk formulas"

    def __init__(self, desk=None):
        from .desk import DeskCalculator

        self.desk = DeskCalculator() if desk is None else desk

    # -- what the arithmetic owns: the desk calculator's ---------------------------------
    def __enter__(self):
        self.desk.__enter__()
        return super().__enter__()

    def __exit__(self, *exc):
        super().__exit__(*exc)
        self.desk.__exit__(*exc)
        return False

    @property
    def default_tolerance(self):
        return self.desk.default_tolerance

    def number(self, value):
        return self.desk.number(value)

    def form_digits(self, kind):
        return self.desk.form_digits(kind)

    def form_text(self, value, kind, extra=3) -> str:
        return self.desk.form_text(_decimal(value) if isinstance(value, DeskNode) else value,
                                   kind, extra)

    # -- the operations ------------------------------------------------------------------
    @staticmethod
    def _each(fn, *values):
        arrays = np.broadcast_arrays(*(np.asarray(v, dtype=object) for v in values))
        out = np.empty(arrays[0].shape, dtype=object)
        for index in np.ndindex(out.shape):
            out[index] = fn(*(a[index] for a in arrays))
        return out

    def asarray(self, value, name=None):
        if isinstance(value, np.ndarray) and value.dtype == object and any(
                isinstance(v, DeskNode) for v in value.reshape(-1)):
            return value
        read = self.desk.asarray(value, name)
        return self._each(lambda v: DeskNode(v, "input"), read)

    def _written_one(self, v, kind):
        desk = self.desk
        if v is None:
            return None
        if not isinstance(v, DeskNode):          # a constant of the code
            v = DeskNode(desk.to_decimal(v), "input")
        if kind == "angle":
            if desk.angle_unit == "radian":
                return _rounded(v, desk._quantum_for(v.value, "angle"), desk.rounding)
            in_unit = DeskNode.combine("*", v, desk.rho)
            written = _rounded(in_unit, desk._quantum_for(_decimal(in_unit), "angle"),
                               desk.rounding)
            return DeskNode.combine("/", written, desk.rho)
        return _rounded(v, desk._quantum_for(_decimal(v), kind), desk.rounding)

    def written(self, value, kind, name=None):
        if kind not in self.desk.places:
            raise ValueError(f"unknown kind of quantity {kind!r}")
        return self._each(lambda v: self._written_one(v, kind), value)

    def _range(self, column, rows):
        letter = TABLE_COLUMNS[column]
        return f"{TABLES}!${letter}$2:${letter}${rows + 1}"

    def _lookup(self, function, angle):
        """sin, cos, tan or sec of ``angle`` (radians) from the table, as
        :meth:`jerie.hand.desk.DeskCalculator.lookup` does it, in formulas."""
        from ..errors import GeometryError

        desk = self.desk
        if not isinstance(angle, DeskNode):
            return desk.lookup(function, _decimal(angle))
        t = abs(DeskNode.combine("*", angle, desk.rho))
        _, reduced, _ = desk._reduce(function, t.value)
        if reduced != t.value:
            raise GeometryError(f"{function} of {angle.value} rad: the desk spreadsheet looks "
                                f"up angles within a quarter circle")
        table = desk.table(function)
        h = desk.interval
        i = int(t.value // h)
        if i >= len(table) - 1 or table[i + 1] is None:
            raise GeometryError(f"{function} of {angle.value} rad lies beyond the printed "
                                f"table")
        rows = len(table)
        position = DeskNode(Decimal(i + 1), "MATCH", (t, self._range("argument", rows), None))
        start = DeskNode(i * h, "INDEX", (self._range("argument", rows), position, 0))
        lo = DeskNode(table[i], "INDEX", (self._range(function, rows), position, 0))
        hi = DeskNode(table[i + 1], "INDEX", (self._range(function, rows), position, 1))
        theta = (t - start) / h
        value = _rounded(lo + theta * (hi - lo), Decimal(1).scaleb(-desk.table_places),
                         desk.rounding, op="ROUND")
        if function in ("sin", "tan") and angle.value < 0:
            return DeskNode(-value.value, "SIGNED", (angle, value))
        if function in ("sin", "tan"):
            return DeskNode(value.value, "SIGNED", (angle, value))
        return value

    def _inverse(self, function, value):
        """The angle (written unit) whose ``function`` (sin or tan) is ``value`` (>= 0), by
        inverse interpolation (:meth:`jerie.hand.desk.DeskCalculator.inverse`), in
        formulas."""
        desk = self.desk
        table = desk.table(function)
        top = len(table) - 1 if table[-1] is not None else len(table) - 2
        entries = table[:top + 1]
        v = value.value
        import bisect

        i = bisect.bisect_right(entries, v) - 1
        i = min(max(i, 0), top - 1)
        rows = top + 1
        position = DeskNode(Decimal(i + 1), "MATCH", (value, self._range(function, rows), top))
        lo = DeskNode(entries[i], "INDEX", (self._range(function, rows), position, 0))
        hi = DeskNode(entries[i + 1], "INDEX", (self._range(function, rows), position, 1))
        theta = Decimal("0.5") if entries[i + 1] == entries[i] else (value - lo) / (hi - lo)
        return ((position - 1) + theta) * desk.interval

    def _signed(self, of, t):
        """t with the sign of ``of`` (SIGN(of)*t)."""
        return DeskNode(-t.value if of.value < 0 else t.value, "SIGNED", (of, t))

    def _arctan2_one(self, y, x):
        from .desk import _PI, _QUARTER

        desk = self.desk
        if not isinstance(y, DeskNode) and not isinstance(x, DeskNode):
            return desk._arctan2_one(_decimal(y), _decimal(x))
        y = y if isinstance(y, DeskNode) else DeskNode(_decimal(y), "input")
        half = _PI * desk.rho if desk.angle_unit == "radian" else 2 * _QUARTER[desk.angle_unit]
        if _decimal(x) == 0:
            t = DeskNode(_decimal(half) / 2, "input") if y.value != 0 else DeskNode(
                Decimal(0), "input")
        else:
            t = self._inverse("tan", abs(y / x))
        if _decimal(x) < 0:
            t = DeskNode.combine("-", half, t)
        return DeskNode.combine("/", self._signed(y, t), desk.rho)

    def _arcsin_one(self, v):
        if not isinstance(v, DeskNode):
            return self.desk._arcsin_one(_decimal(v))
        if abs(v.value) > 1:
            from ..errors import GeometryError

            raise GeometryError(f"arcsin of {v.value}: not a sine")
        t = self._inverse("sin", abs(v))
        return DeskNode.combine("/", self._signed(v, t), self.desk.rho)

    def cos(self, angle):
        return self._each(lambda a: self._lookup("cos", a), angle)

    def sin(self, angle):
        return self._each(lambda a: self._lookup("sin", a), angle)

    def tan(self, angle):
        return self._each(lambda a: self._lookup("tan", a), angle)

    def sec(self, angle):
        return self._each(lambda a: self._lookup("sec", a), angle)

    def arctan2(self, y, x):
        return self._each(self._arctan2_one, y, x)

    def arcsin(self, value):
        return self._each(self._arcsin_one, value)

    def sqrt(self, value):
        def one(v):
            value, digits = _exactly(Decimal.sqrt, _decimal(v))
            return DeskNode(value, "SQRT", (v,), digits)
        return self._each(one, value)

    def solve(self, matrix, rhs):
        """Gauss's elimination (:func:`jerie.hand.desk.gauss_elimination`), as on the desk
        calculator's form."""
        return gauss_elimination(matrix, rhs)

    def tables(self):
        """The cells of the sheet :data:`TABLES`: the printed tables of the desk calculator
        (argument in the written unit, sin, cos, tan, sec), (row, column, value, kind)."""
        from .desk import WRITTEN_UNIT

        desk = self.desk
        columns = ("sin", "cos", "tan", "sec")
        tables = {f: desk.table(f) for f in columns}
        cells = [(1, 1, f"argument ({WRITTEN_UNIT[desk.angle_unit]})", None)]
        cells += [(1, 2 + j, f, None) for j, f in enumerate(columns)]
        for i in range(len(tables["sin"])):
            cells.append((2 + i, 1, i * desk.interval, "table"))
            for j, f in enumerate(columns):
                if tables[f][i] is not None:
                    cells.append((2 + i, 2 + j, tables[f][i], "table"))
        return cells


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
    if x.op == "input":
        return _number(x.value), _ATOM
    text, prec = _render_operation(x, sheet)
    if x.digits is not None:                 # the desk's rounding: written, or the machine's
        return f"ROUND({text},{x.digits})", _ATOM
    return text, prec


def _render_operation(x, sheet):
    op, args = x.op, x.args
    if op in ("written", "ROUND"):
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
    if op == "MATCH":            # the row of the largest entry not above the argument
        value, where, top = args
        text = f"MATCH({render(value, sheet)[0]},{where},1)"
        return (f"MIN({text},{top})" if top is not None else text), _ATOM
    if op == "INDEX":
        where, position, offset = args
        row, rp = render(position, sheet)
        return f"INDEX({where},{row}{f'+{offset}' if offset else ''})", _ATOM
    if op == "SIGNED":           # a tabulated value with the sign of the angle
        of, value = args
        inner, ip = render(value, sheet)
        if ip <= _PREC["*"] or ip == _PREC["neg"]:
            inner = f"({inner})"
        return f"SIGN({render(of, sheet)[0]})*{inner}", _PREC["*"]
    inner = ",".join(render(a, sheet)[0] for a in args)
    return f"{op}({inner})", _ATOM


# --- the workbook -------------------------------------------------------------------------

NUMBER_FORMATS = {"coordinate": "0.000000", "parallax": "0.000000", "input": "0.000",
                  "ratio": "0.000000000", "function": "0.00000000", "factor": "0.000000000",
                  "quotient": "0.0000000000", "length": "0.000000", "angle": "0.000000000",
                  "element": "0.000000000", "table": "0.00000"}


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
                    kind = "angle" if name in ANGLE_NAMES else "ratio"
                cells.append((row, j, value, kind))
    return cells


def _scalar(value):
    if isinstance(value, np.ndarray) and value.ndim == 0:
        return value[()]
    return value


RESULT_HEADER = ("model", "omega", "phi", "kappa", "by/bx", "bz/bx")
"""The header of the sheet ``Result``: a row per model, the elements in radians and ratios."""


def result_models(result):
    """[(model number, Elements)] of a computation's result: the one pair, or every model
    of a strip in strip order."""
    models = getattr(result, "models", None)
    if models is None:
        return [(1, result.elements)]
    return [(m, model.pair.elements) for m, model in enumerate(models, start=1)]


def build_workbook(computation, models=None, extra_sheets=()) -> Workbook:
    """The workbook of a computation made in the :class:`Formulas` or :class:`DeskFormulas`
    arithmetic.

    Every form becomes a sheet; every Node in it gets its cell (the first place it appears;
    later places refer to it). The sheet ``Result``: the header :data:`RESULT_HEADER`, then
    a row per model of ``models`` ([(model, Elements)], default :func:`result_models`),
    each element a formula (the cell of the final element); ``extra_sheets`` (name,
    [(row, column, value, kind)]) are added after it.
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
    if models is None:
        models = result_models(computation.result)
    ws = book.create_sheet("Result")
    sheets["Result"] = ws
    for j, label in enumerate(RESULT_HEADER, start=1):
        plain.append(("Result", f"{column_letter(j)}1", label, None))
    for row, (model, elements) in enumerate(models, start=2):
        plain.append(("Result", f"A{row}", model, None))
        for j, (name, node) in enumerate(zip(ELEMENTS, elements), start=2):
            node = _scalar(node)
            coordinate = f"{column_letter(j)}{row}"
            kind = "angle" if name in ("omega", "phi", "kappa") else "ratio"
            if isinstance(node, Node):
                if node.cell is None:
                    node.cell = ("Result", coordinate)
                placed.append(("Result", coordinate, node, kind))
            else:
                plain.append(("Result", coordinate, node, kind))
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


def _arithmetic(desk):
    """The formula arithmetic: float64 (``desk`` None) or the desk calculator ``desk``."""
    return Formulas() if desk is None else DeskFormulas(desk)


def _tables(arithmetic, desk):
    """The sheet of the printed tables, for the desk spreadsheet."""
    return [] if desk is None else [(TABLES, arithmetic.tables())]


def pair_workbook(x, y, x_star, y_star, f, roles, points=None, method="mountain",
                  tolerance=None, max_iterations=50, desk=None):
    """The live spreadsheet of one dependent pair: float64 formulas, or with ``desk`` (a
    :class:`jerie.hand.desk.DeskCalculator`) the desk calculator's (:class:`DeskFormulas`,
    and the sheet :data:`TABLES`). ``tolerance`` default: the arithmetic's. Returns
    (Workbook, Computation)."""
    from .forms import pair_forms

    arithmetic = _arithmetic(desk)
    computation = pair_forms(x, y, x_star, y_star, f, roles, points=points, method=method,
                             arithmetic=arithmetic, tolerance=tolerance,
                             max_iterations=max_iterations)
    return build_workbook(computation, extra_sheets=_tables(arithmetic, desk)), computation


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


def strip_workbook(observations, f, control, method="mountain", tolerance=None,
                   levelling="first-order", max_iterations=50, desk=None):
    """The live spreadsheet of a strip, float64 formulas or with ``desk`` the desk
    calculator's: every form a sheet; ``Result`` the elements of every model's relative
    orientation, and a sheet ``Photos`` with the projection centres and elements of every
    photograph (formulas); for the desk, the sheet :data:`TABLES`. Returns
    (Workbook, Computation)."""
    from .forms import strip_forms

    arithmetic = _arithmetic(desk)
    computation = strip_forms(observations, f, control, method=method, arithmetic=arithmetic,
                              tolerance=tolerance, levelling=levelling,
                              max_iterations=max_iterations)
    strip = computation.result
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
    workbook = build_workbook(computation,
                              extra_sheets=[("Photos", cells)] + _tables(arithmetic, desk))
    return workbook, computation
