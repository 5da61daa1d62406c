"""The arithmetic a computation runs in: float64 (numpy) or the desk calculator.

Every formula of the paper is written once, in the modules of this package, against the
small vocabulary of this module: the functions ``cos``, ``sin``, ``tan``, ``sec``,
``arctan2``, ``arcsin``, ``sqrt``, ``solve`` (linear equations) and
``written(value, kind, name)``, which marks a quantity that a human computer would write
down on the computing form, ``name`` being its column header in the paper's notation
("x(5)", "1 + x(5)/f·tan φ", "ω₁"); readings enter through ``asarray(value, name)``. In
float64 ``written`` returns its argument at once and the functions are numpy's. Inside
``with DeskCalculator(...):`` (see :mod:`jerie.hand.desk`) the values are
:class:`decimal.Decimal` (numpy object arrays), ``written`` rounds a value to the decimals
carried on the form for its kind of quantity, and the functions are looked up in printed
five-place tables. One implementation, two arithmetics.

The kinds of quantity (the desk calculator carries a number of decimals for each):

``"coordinate"``  picture coordinates and their reductions x(1)..x(5), y(1)..y(5), mm
``"parallax"``    y-parallaxes p, mm
``"angle"``       omega, phi, kappa, radians
``"ratio"``       by/bx, bz/bx and the abbreviation k = d/f, K = 1 + k**2
``"function"``    values of trigonometric functions (from the table)
``"factor"``      dimensionless intermediate factors such as 1 + x(5)/f tan(phi)
``"quotient"``    intermediate sums and quotients of the approximations: P/b, u, v, omega_1 ...
``"length"``      model and strip coordinates, base components, metres

The steps of the procedure are marked on the functions that carry them out, with the
decorator :func:`step`: ``@step("reduction", count="(8) kappa")`` above ``reduce_kappa``.
The computing forms (:mod:`jerie.hand.forms`) group the written quantities by these marks, and
the operation counts (:mod:`jerie.hand.counts`) put each operation down to its step by them. A
mark is a note in a registry; the function itself is returned unchanged, so float64 pays
nothing for it.
"""

from __future__ import annotations

import contextvars
from dataclasses import dataclass

import numpy as np

KINDS = ("coordinate", "parallax", "angle", "ratio", "function", "factor", "quotient", "length")


class Float64:
    """The float64 arithmetic: numpy functions, nothing rounded."""

    name = "float64"

    def written(self, value, kind, name=None):
        return value

    def asarray(self, value, name=None):
        return np.asarray(value, dtype=float)

    # Results as arrays even for a single model: numpy combines a 0-d array with an array
    # of points about twice as fast as it combines a numpy scalar with one.
    @staticmethod
    def cos(angle):
        return np.asarray(np.cos(angle))

    @staticmethod
    def sin(angle):
        return np.asarray(np.sin(angle))

    @staticmethod
    def tan(angle):
        return np.asarray(np.tan(angle))

    @staticmethod
    def sec(angle):
        return np.asarray(1.0 / np.cos(angle))

    @staticmethod
    def arctan2(y, x):
        return np.asarray(np.arctan2(y, x))

    @staticmethod
    def arcsin(value):
        return np.asarray(np.arcsin(value))

    @staticmethod
    def sqrt(value):
        return np.asarray(np.sqrt(value))

    @staticmethod
    def solve(matrix, rhs):
        """Solve linear equations (batched: matrix (..., n, n), rhs (..., n))."""
        return np.linalg.solve(matrix, np.asarray(rhs)[..., None])[..., 0]


FLOAT64 = Float64()
_current = contextvars.ContextVar("jerie_arithmetic", default=FLOAT64)


def current():
    """The arithmetic in force (float64 unless a desk calculator is active)."""
    return _current.get()


def activate(arithmetic):
    """Make ``arithmetic`` current; returns the token for :func:`deactivate`."""
    return _current.set(arithmetic)


def deactivate(token):
    _current.reset(token)


def is_float64():
    return _current.get() is FLOAT64


def written(value, kind, name=None):
    """A quantity as it is written on the computing form (rounded for its ``kind``).

    ``name`` is its column header on the form, in the paper's notation. In float64 the
    value is returned at once.
    """
    arithmetic = _current.get()
    return value if arithmetic is FLOAT64 else arithmetic.written(value, kind, name)


def asarray(value, name=None):
    """Input data in the current arithmetic (float64 array, or Decimal readings); ``name``
    its column header on the form of the readings ("x", "y*", "f")."""
    return _current.get().asarray(value, name)


def cos(angle):
    return _current.get().cos(angle)


def sin(angle):
    return _current.get().sin(angle)


def tan(angle):
    return _current.get().tan(angle)


def sec(angle):
    return _current.get().sec(angle)


def arctan2(y, x):
    return _current.get().arctan2(y, x)


def arcsin(value):
    return _current.get().arcsin(value)


def sqrt(value):
    return _current.get().sqrt(value)


def solve(matrix, rhs):
    """Linear equations (normal equations of an adjustment): numpy in float64; on the desk
    calculator Gauss's elimination, as the computer carried it out on a form."""
    return _current.get().solve(matrix, rhs)


# --- the steps of the procedure ----------------------------------------------------------

@dataclass(frozen=True)
class Step:
    """The mark of a function (see :func:`step`): its ``form``, its ``count`` step, its
    ``scope``, and the ``function`` (qualified name, for messages)."""

    form: str | None
    count: str | None
    scope: str | None
    function: str


SCOPES = ("relative orientation", "model", "approximate bx")
_STEPS = {}


def step(form=None, *, count=None, scope=None):
    """Mark a function as a step of the procedure (a decorator).

    ``form`` the computing form that the quantities written inside the function belong to,
    and those written by the unmarked helpers it calls (``"reduction"``, ``"approximation"``,
    ``"model"``, ``"transfer"`` ...: :data:`jerie.hand.forms.TITLES`); ``count`` the step under
    which :mod:`jerie.hand.counts` puts its operations (default ``form``); ``scope`` (one of
    :data:`SCOPES`): a call of the function is one relative orientation (the forms number
    its approximations), one model of a strip, or the approximate bx of section 12.
    The innermost marked function that says a thing decides it. The function is returned
    unchanged.
    """
    if scope is not None and scope not in SCOPES:
        raise ValueError(f"unknown scope {scope!r}: one of {', '.join(SCOPES)}")

    def mark(function):
        _STEPS[function.__code__] = Step(form, count or form, scope, function.__qualname__)
        return function
    return mark


def step_of(function) -> Step:
    """The mark of a function (KeyError if it has none)."""
    return _STEPS[function.__code__]


def enclosing_steps(frame):
    """The marked functions a frame runs in, innermost first: a list of (Step, frame).

    For the recording arithmetics only (the forms, the counts); float64 never calls it.
    """
    out = []
    while frame is not None:
        mark = _STEPS.get(frame.f_code)
        if mark is not None:
            out.append((mark, frame))
        frame = frame.f_back
    return out
