"""The effect of the desk calculator's rounding, derived from the same code, and the desk
run set beside float64.

:func:`rounding_bound` runs a computation twice more in a probing arithmetic whose numbers
(:class:`Ensemble`) are known in many copies, each with one rounding of the desk calculator
(a written quantity, a table look-up) applied at its bound: the first-order effect of
every rounding on every result, from the code that computes them.
:func:`compare_pair` and :func:`compare_strip` set the desk run beside float64 (converged)
with that bound (:class:`Comparison`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from .. import arith
from .desk import FUNCTIONS, DeskCalculator, gauss_elimination
from .forms import ELEMENT_NAMES, default_tolerance
from ..parallax import ELEMENTS

READINGS = ("x", "y", "x*", "y*")

# ----------------------------------------------------------------------------------------
# The effect of the rounding: a first-order bound, from the same code.
# ----------------------------------------------------------------------------------------


class Ensemble:
    """A number known in 1 + N copies: copy 0 exact (float64), copy 1 + j with the j-th
    rounding of the desk calculator applied at its bound (see :func:`rounding_bound`).

    Arithmetic acts on all copies at once; comparisons, ``float`` and ``bool`` look at
    copy 0, so that every copy follows the float64 run's path through the code.
    """

    __slots__ = ("v",)

    def __init__(self, v):
        self.v = v

    @staticmethod
    def _of(other):
        if isinstance(other, Ensemble):
            return other.v
        if isinstance(other, (int, float, np.integer, np.floating)) and not isinstance(
                other, (bool, np.bool_)):
            return float(other)
        return None

    def _binary(self, other, op, reflected=False):
        o = self._of(other)
        if o is None:
            return NotImplemented
        return Ensemble(op(o, self.v) if reflected else op(self.v, o))

    def __add__(self, other):
        return self._binary(other, np.add)

    def __radd__(self, other):
        return self._binary(other, np.add, True)

    def __sub__(self, other):
        return self._binary(other, np.subtract)

    def __rsub__(self, other):
        return self._binary(other, np.subtract, True)

    def __mul__(self, other):
        return self._binary(other, np.multiply)

    def __rmul__(self, other):
        return self._binary(other, np.multiply, True)

    def __truediv__(self, other):
        return self._binary(other, np.divide)

    def __rtruediv__(self, other):
        return self._binary(other, np.divide, True)

    def __pow__(self, other):
        return self._binary(other, np.power)

    def __neg__(self):
        return Ensemble(-self.v)

    def __pos__(self):
        return self

    def __abs__(self):
        return Ensemble(np.abs(self.v))

    def _compare(self, other, op):
        o = self._of(other)
        if o is None:
            return NotImplemented
        return bool(op(self.v[0], o[0] if isinstance(o, np.ndarray) else o))

    def __lt__(self, other):
        return self._compare(other, np.less)

    def __le__(self, other):
        return self._compare(other, np.less_equal)

    def __gt__(self, other):
        return self._compare(other, np.greater)

    def __ge__(self, other):
        return self._compare(other, np.greater_equal)

    def __eq__(self, other):
        return self._compare(other, np.equal)

    def __ne__(self, other):
        return self._compare(other, np.not_equal)

    __hash__ = None

    def __float__(self):
        return float(self.v[0])

    def __int__(self):
        return int(self.v[0])

    def __bool__(self):
        return bool(self.v[0])

    def __format__(self, spec):
        return format(float(self), spec)

    def __repr__(self):
        return f"Ensemble({float(self)!r}, copies={self.v.size})"


def _copies(value, size):
    """An array of copies (value.shape + (size,)) of Ensembles/numbers (None -> NaN)."""
    value = np.asarray(value, dtype=object)
    out = np.empty(value.shape + (size,))
    for index in np.ndindex(value.shape):
        item = value[index]
        out[index] = np.nan if item is None else (item.v if isinstance(item, Ensemble)
                                                  else float(item))
    return out


class _Probe(arith.Float64):
    """The probing arithmetic: values are :class:`Ensemble` objects of ``size`` copies.

    With ``plan`` None (the recording pass, ``size`` 1) every written quantity and table
    look-up is logged with its value and argument; with a ``plan`` (offset, bounds) per call
    the j-th quantity of the run is displaced by its bound in copy 1 + j.
    """

    name = "probe"

    def __init__(self, size=1, plan=None):
        self.size = size
        self.plan = plan
        self.calls = []
        self.count = 0

    def _ensemble(self, value):
        if isinstance(value, Ensemble):
            return value
        if value is None:
            return None
        return Ensemble(np.full(self.size, float(value)))

    def _each(self, fn, *values):
        arrays = np.broadcast_arrays(*(np.asarray(v, dtype=object) for v in values))
        out = np.empty(arrays[0].shape, dtype=object)
        for index in np.ndindex(out.shape):
            out[index] = fn(*(self._ensemble(a[index]) for a in arrays))
        return out

    def _probe(self, what, value, argument=None):
        value = self._each(lambda e: e, value)
        if self.plan is None:
            argument = value if argument is None else np.broadcast_to(
                np.asarray(argument, dtype=object), value.shape)
            self.calls.append((what, _copies(value, 1)[..., 0], _copies(argument, 1)[..., 0]))
            return value
        offset, delta = self.plan[self.count]
        self.count += 1
        if delta.size != value.size:
            raise RuntimeError("the probing run took another path than the recording run")
        out = np.empty(value.shape, dtype=object)
        for k, index in enumerate(np.ndindex(value.shape)):
            item = value[index]
            if item is None:
                out[index] = None
                continue
            v = item.v.copy()
            v[1 + offset + k] += delta[k]
            out[index] = Ensemble(v)
        return out

    def asarray(self, value, name=None):
        return self._each(lambda e: e, value)

    def written(self, value, kind, name=None):
        return self._probe(("written", kind), value)

    def _function(self, name, fn, angle):
        value = self._each(lambda e: Ensemble(fn(e.v)), angle)
        return self._probe((name,), value, angle)

    def cos(self, angle):
        return self._function("cos", np.cos, angle)

    def sin(self, angle):
        return self._function("sin", np.sin, angle)

    def tan(self, angle):
        return self._function("tan", np.tan, angle)

    def sec(self, angle):
        return self._function("sec", lambda v: 1.0 / np.cos(v), angle)

    def arctan2(self, y, x):
        value = self._each(lambda a, b: Ensemble(np.arctan2(a.v, b.v)), y, x)
        return self._probe(("arctan2",), value)

    def arcsin(self, value):
        return self._probe(("arcsin",), self._each(lambda e: Ensemble(np.arcsin(e.v)), value))

    def sqrt(self, value):
        return self._probe(("sqrt",), self._each(lambda e: Ensemble(np.sqrt(e.v)), value))

    def solve(self, matrix, rhs):
        """Gauss's elimination as on the desk calculator's form (its reduced equations are
        written quantities, probed like the others)."""
        return gauss_elimination(self._each(lambda e: e, matrix), self._each(lambda e: e, rhs))


def _error_bounds(desk: DeskCalculator, calls):
    """The error bound of every probe quantity, from its recorded float value."""
    bounds = []
    relative = desk.relative_precision * 2        # a written quantity is a few operations
    for what, value, argument in calls:
        value = np.nan_to_num(np.asarray(value, dtype=float))
        argument = np.nan_to_num(np.asarray(argument, dtype=float))
        if what[0] == "written":
            kind = what[1]
            if kind == "function" and desk.places["function"] >= desk.table_places:
                half = 0.0      # a table value is written as it is read (its bound: look-up)
            else:
                half = desk.half_unit(kind)
            if kind != "angle":     # numbers longer than the machine's digits: coarser
                magnitude = np.abs(value)
                exponent = np.floor(np.log10(np.where(magnitude > 0, magnitude, 1.0)))
                half = np.maximum(half, 0.5 * 10.0 ** (exponent + 1 - desk.digits))
            bound = half + relative * np.abs(value)
        elif what[0] in FUNCTIONS:
            look = np.vectorize(lambda a: desk.lookup_bound(what[0], a), otypes=[float])
            bound = look(argument) + relative * np.abs(value)
        elif what[0] in ("arctan2", "arcsin"):
            fn = "tan" if what[0] == "arctan2" else "sin"
            bound = np.vectorize(lambda a: desk.inverse_bound(fn, a), otypes=[float])(value)
        else:                                      # sqrt
            bound = relative * np.abs(value)
        bounds.append(np.broadcast_to(bound, value.shape).reshape(-1).astype(float))
    return bounds


@dataclass
class RoundingBound:
    """The first-order effect of the desk calculator's rounding on the results.

    ``worst`` the worst case (every rounding at its bound, with the sign that adds up),
    ``rms`` the standard deviation if each rounding is uniform within its bound (as
    independent roundings are), ``truncation`` the difference of the float64 run along the
    same path (copy 0) from the converged float64 result, ``exact`` that float64 run, and
    ``quantities`` the number of written quantities and table look-ups. Dicts
    {name: float array}.
    """

    worst: dict
    rms: dict
    truncation: dict
    exact: dict
    quantities: int

    def total(self, name):
        """worst + truncation: the bound of |desk - float64 converged| for ``name``."""
        return np.asarray(self.worst[name]) + np.asarray(self.truncation[name])


def rounding_bound(compute, desk: DeskCalculator, reference=None) -> RoundingBound:
    """First-order bound of the effect of the desk calculator's rounding, from the same code.

    ``compute()`` runs the computation in the current arithmetic, taking its readings
    through :func:`jerie.arith.asarray` as the desk run does, and returns a dict
    {name: array} of results. It is run twice in float64 (the probing arithmetic, values
    :class:`Ensemble`): once to list every written quantity and every table look-up, once
    with 1 + N copies of every number, copy 1 + j with quantity j displaced by its error
    bound e_j:

    * a written quantity: half a unit of its last decimal (plus the machine's relative
      rounding of the operations that formed it, 2 x 5e-10 of its value);
    * a table value: one unit of the table's last place (half from the table, half from
      writing the interpolated value) plus the interpolation truncation h**2/8 max|f''|;
    * an angle by inverse interpolation: the table's half unit over the slope.

    Copy 1 + j less copy 0 is the first-order effect d_j of that rounding on each result;
    ``worst = sum_j |d_j|``, ``rms = sqrt(sum_j d_j**2 / 3)`` (uniform roundings).
    ``reference`` (a dict of converged float64 results) gives the truncation term
    |copy 0 - reference|: copy 0 follows the float64 path with the run's own stopping
    rule. The bound of |desk - reference| is ``worst + truncation``.
    """
    recorder = _Probe()
    token = arith.activate(recorder)
    try:
        compute()
    finally:
        arith.deactivate(token)
    bounds = _error_bounds(desk, recorder.calls)
    n = int(sum(b.size for b in bounds))
    plan, offset = [], 0
    for b in bounds:
        plan.append((offset, b))
        offset += b.size
    prober = _Probe(n + 1, plan)
    token = arith.activate(prober)
    try:
        out = compute()
    finally:
        arith.deactivate(token)
    if prober.count != len(plan):
        raise RuntimeError("the probing run took another path than the recording run")
    worst, rms, truncation, exact = {}, {}, {}, {}
    for name, value in out.items():
        copies = _copies(value, n + 1)
        d = copies[..., 1:] - copies[..., :1]
        exact[name] = copies[..., 0]
        worst[name] = np.abs(d).sum(axis=-1)
        rms[name] = np.sqrt((d**2).sum(axis=-1) / 3)
        if reference is not None and name in reference:
            truncation[name] = np.abs(exact[name] - np.asarray(reference[name], dtype=float))
        else:
            truncation[name] = np.zeros_like(worst[name])
    return RoundingBound(worst, rms, truncation, exact, n)


# ----------------------------------------------------------------------------------------
# The desk run beside float64.
# ----------------------------------------------------------------------------------------


def _strip_results(strip):
    return {"centres": np.asarray(strip.centres, dtype=object),
            "angles": np.stack([np.asarray(strip.omega, dtype=object),
                                np.asarray(strip.phi, dtype=object),
                                np.asarray(strip.kappa, dtype=object)], axis=-1),
            "points": np.asarray(strip.coordinates, dtype=object)}


def _pair_results(result):
    return {"elements": np.stack([np.asarray(e, dtype=object) for e in result.elements]),
            "x1": np.asarray(result.reduction.x1, dtype=object),
            "y1": np.asarray(result.reduction.y1, dtype=object),
            "parallaxes": np.asarray(result.parallaxes, dtype=object)}


def _floats(results):
    out = {}
    for name, value in results.items():
        value = np.asarray(value, dtype=object)
        out[name] = np.array([np.nan if v is None else float(v) for v in value.reshape(-1)]
                             ).reshape(value.shape)
    return out


@dataclass
class Comparison:
    """The desk run beside the float64 run, and the derived bound of their difference.

    ``table`` a row per result (desk, float64, difference, bound, rms), ``bound`` the
    :class:`RoundingBound`, ``desk`` and ``float64`` the results as float
    arrays {name: array}, ``within`` whether every difference is within its bound.
    """

    table: pd.DataFrame
    bound: object
    desk: dict
    float64: dict

    @property
    def within(self):
        return bool((self.table["|difference|"] <= self.table["bound"]).all())


def _comparison_table(rows, desk, float64, bound):
    records = []
    for name, labels in rows.items():
        d, f = desk[name].reshape(-1), float64[name].reshape(-1)
        b, r = bound.total(name).reshape(-1), bound.rms[name].reshape(-1)
        for label, dv, fv, bv, rv in zip(labels, d, f, b, r):
            if np.isnan(fv):
                continue
            records.append({"quantity": label, "desk": dv, "float64": fv,
                            "|difference|": abs(dv - fv), "bound": bv, "rms": rv})
    return pd.DataFrame(records)


def as_read(desk, values):
    """Numbers as the desk calculator reads them (to its coordinate decimals), as floats:
    the float64 run and the probing run start from the same data as the desk run."""
    read = desk.asarray(np.asarray(values, dtype=float))
    return np.asarray(read, dtype=object).astype(float)


def compare_strip(observations, f, control, desk=None, method="mountain", tolerance=None,
                  levelling="first-order", desk_result=None) -> Comparison:
    """The strip in desk arithmetic beside float64 (converged to 1e-10 mm), with the
    first-order bound of the effect of the rounding (:func:`rounding_bound`, the probing
    run with the desk's stopping rule)."""
    from ..strip import form_strip

    desk = DeskCalculator() if desk is None else desk
    tolerance = default_tolerance(desk) if tolerance is None else tolerance
    observations = observations.copy()
    control = control.copy()
    for frame, columns in ((observations, ("x", "y")), (control, ("X", "Y", "Z"))):
        for column in columns:
            frame[column] = as_read(desk, frame[column].to_numpy(dtype=float))
    if desk_result is None:
        with desk:
            desk_result = form_strip(observations, arith.asarray(float(f), "f"), control,
                                     method=method, tolerance=desk.to_decimal(tolerance),
                                     levelling=levelling)
    exact = form_strip(observations, float(f), control, method=method, tolerance=1e-10,
                       levelling=levelling)
    reference = _floats(_strip_results(exact))

    def compute():
        strip = form_strip(observations, arith.asarray(float(f), "f"), control, method=method,
                           tolerance=float(tolerance), levelling=levelling)
        return _strip_results(strip)

    bound = rounding_bound(compute, desk, reference=reference)
    desk_values = _floats(_strip_results(desk_result))
    photos = exact.photo_names
    rows = {"centres": [f"{p} {c}" for p in photos for c in ("X0", "Y0", "Z0")],
            "angles": [f"{p} {a}" for p in photos for a in ("omega", "phi", "kappa")],
            "points": [f"{p} {c}" for p in exact.point_names for c in ("X", "Y", "Z")]}
    return Comparison(_comparison_table(rows, desk_values, reference, bound), bound,
                      desk_values, reference)


def compare_pair(x, y, x_star, y_star, f, roles, desk=None, method="mountain",
                 tolerance=None, points=None, desk_result=None) -> Comparison:
    """One pair in desk arithmetic beside float64 (converged to 1e-10 mm), with the
    first-order bound of the effect of the rounding. The probing run makes exactly as many
    approximations as the desk run did."""
    from ..pair import orient_pair

    desk = DeskCalculator() if desk is None else desk
    tolerance = default_tolerance(desk) if tolerance is None else tolerance
    xs = [as_read(desk, a) for a in (x, y, x_star, y_star)]
    f = float(as_read(desk, f))
    roles = np.asarray(roles, dtype=int)

    def readings():          # the readings and f in the current arithmetic
        return [arith.asarray(a, n) for a, n in zip(xs, READINGS)] + [arith.asarray(f, "f")]

    if desk_result is None:
        with desk:
            desk_result = orient_pair(*readings(), method=method, roles=roles,
                                      tolerance=desk.to_decimal(tolerance))
    exact = orient_pair(*xs, float(f), method=method, roles=roles, tolerance=1e-10,
                        max_iterations=200)
    reference = _floats(_pair_results(exact))
    iterations = int(desk_result.iterations)

    def compute():
        result = orient_pair(*readings(), method=method, roles=roles, tolerance=-1.0,
                             max_iterations=iterations)
        return _pair_results(result)

    bound = rounding_bound(compute, desk, reference=reference)
    desk_values = _floats(_pair_results(desk_result))
    n = len(xs[0])
    points = [str(i + 1) for i in range(n)] if points is None else [str(p) for p in points]
    rows = {"elements": [ELEMENT_NAMES[e] for e in ELEMENTS],
            "x1": [f"x(1) {p}" for p in points], "y1": [f"y(1) {p}" for p in points],
            "parallaxes": [f"p {p}" for p in points]}
    return Comparison(_comparison_table(rows, desk_values, reference, bound), bound,
                      desk_values, reference)
