"""Section 12: the relative orientation of a dependent pair by successive approximation.

Start from zero elements; reduce the ORIGINAL measurements x*, y* of the new picture with
the elements found so far, (8), (9), (10), (12), (13); form the remaining y-parallaxes
p = y(1) - y against the corrected y of the preceding picture; get increments of the
elements from p by (15), (18) or the least-squares solution of (14); add them; repeat until
no y-parallax changes by more than the tolerance between two approximations.

Choices where the paper is silent, and why (the tests prove them on noise-free pairs):

* Increments are added to the elements found so far. The reduction always starts from the
  original measurements, so an error in an increment is not carried along: it shows up in
  the next remaining parallaxes and is corrected there. Whatever the combination rule, the
  fixed point is where the remaining parallaxes are zero (exact data), because (15), (18)
  and the least-squares solution give zero increments for zero parallaxes.
* In the later approximations (14) is evaluated at the reduced x(1), y(1) with
  b = x - x(1), as section 7 says for b ("for the subsequent approximations b = x - x(1)
  applies instead of b = x - x*"). These are the coordinates at which the remaining
  parallaxes are formed, so (14) is there the first-order series about the current
  elements, to within terms of the order (element) x (increment).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from . import arith
from .approximate import (RCOND, bases_and_d, flat_terrain_from_bases, least_squares,
                          mountain_terrain)
from .arith import step
from .blunders import ResidualTest, is_false_fixed_point, snoop
from .errors import GeometryError, InputError
from .parallax import ELEMENTS, Elements
from .precision import (READING_SIGMA, Precision, condition, estimation_matrix,
                        geometry_limit, pair_precision, parallax_jacobian, rigorous,
                        sigma0_test, too_imprecise)
from .reduction import Reduction, reduce
from .settings import METHODS, Settings
from .wording import plural

SIX_POINT_RULES = {"flat": flat_terrain_from_bases, "mountain": mountain_terrain}
"""The approximations of sections 6 and 7 from the six points of section 4: (15), (18)."""
DIVERGED_MM = 1000.0
"""A remaining y-parallax above this (mm) means the approximation has run away."""
BAND = 0.01
"""Points within a band narrower than this share of their extent count as on one line."""
BLOCK = 4096
"""The most models of a batch oriented at once (float64): a larger batch is oriented a
block at a time, so that the arrays of a block stay in the processor's cache and in memory
that the allocator reuses (``benchmarks/pair.py`` measures a whole batch against its
blocks). Not when every approximation is kept (``keep_steps``) or f differs between the
models: those run whole."""
ZERO_MM = 1e-3
"""A base b_i or the distance d below this (mm, the reading unit of a stereocomparator) is
zero: (15) and (18) divide by them."""


@dataclass
class Step:
    """One approximation: the elements it started from, the reduction with them, the
    remaining y-parallaxes, and the increments computed from them (with intermediates)."""

    elements: Elements
    reduction: Reduction
    parallaxes: object
    increments: Elements | None = None
    intermediates: dict = field(default_factory=dict)


@dataclass
class PairResult:
    """The outcome of :func:`orient_pair`.

    ``elements`` final elements (arrays over the batch of models), ``parallaxes`` the
    final y-parallaxes y(1) - y of every point (mm), ``reduction`` the final reduction of
    every point (x(1), y(1) and intermediates), ``converged`` and ``iterations`` per model
    (iterations = number of increments added), ``within_tolerance`` per model (every
    remaining y-parallax within ``max_parallax``; True when none was given), ``accepted``
    (both), ``history`` as a DataFrame (a row per approximation, and per model for a
    batch), ``steps`` every approximation in full when asked for (``keep_steps=True``).

    In float64, ``inputs`` keeps the readings (x, y, x*, y*, f) and ``roles`` the six
    points, so that the precision can be computed when asked for: :attr:`precision`
    (sigma0, standard errors, correlations, residuals: :mod:`jerie.precision`),
    :attr:`rigorous` (the rigorous solution from the final elements), :meth:`assess` (the
    tests of the result: :mod:`jerie.blunders`), each batched like the elements.
    """

    elements: Elements
    parallaxes: object
    reduction: Reduction
    converged: np.ndarray
    iterations: np.ndarray
    method: object
    tolerance: float
    within_tolerance: np.ndarray
    _elements_history: list
    _max_parallax_history: list
    steps: list = field(default_factory=list)
    inputs: tuple | None = None
    roles: object = None

    @cached_property
    def jacobian(self):
        """The exact derivatives of the remaining y-parallaxes with respect to the final
        elements (:func:`jerie.precision.parallax_jacobian`), batch + (points, 5)."""
        return parallax_jacobian(*self._readings(), self.elements)

    @cached_property
    def precision(self) -> Precision:
        """sigma0, the standard errors and correlations of the elements, the residuals
        and their redundancy numbers (:mod:`jerie.precision`)."""
        x, _, _, _, f = self._readings()
        method = self.method if not callable(self.method) else "six-point rule"
        B = estimation_matrix(method, x, self.reduction, f, self.roles)
        return pair_precision(self.jacobian, B, self.parallaxes)

    @cached_property
    def rigorous(self):
        """(Elements, remaining y-parallaxes) of the rigorous least-squares solution of the
        same readings started from the final elements (:func:`jerie.precision.rigorous`)."""
        return rigorous(*self._readings(), self.elements, jacobian=self.jacobian)

    def _readings(self):
        if self.inputs is None:
            raise ValueError("the precision is computed for a float64 orientation")
        return self.inputs

    def assess(self, settings=None) -> "Assessment":
        """Test the result as ``settings`` say (:class:`jerie.settings.Settings`): the
        residuals for a blunder (data snooping), the end of the approximation for a false
        fixed point, the remaining y-parallaxes against ``max_parallax``, and the
        geometry. Returns an :class:`Assessment` (per model of a batch)."""
        settings = Settings() if settings is None else settings
        precision = self.precision
        test = snoop(precision.test_residuals, precision.redundancy_numbers,
                     precision.redundancy, sigma=settings.sigma, sigma0=precision.sigma0,
                     alpha=settings.alpha, floor=settings.sigma_floor)
        rigorous_elements, rigorous_parallaxes = self.rigorous
        false = (is_false_fixed_point(self.parallaxes, rigorous_parallaxes, self.tolerance)
                 & np.asarray(self.converged))
        largest = np.abs(np.asarray(self.parallaxes, dtype=float)).max(axis=-1)
        above = (np.zeros(largest.shape, dtype=bool) if settings.max_parallax is None
                 else ~(largest <= settings.max_parallax))
        x, _, x_star, _, _ = self._readings()
        swapped = np.all(np.asarray(x, dtype=float) - np.asarray(x_star, dtype=float) < 0,
                         axis=-1)
        sigma = READING_SIGMA if settings.sigma is None else settings.sigma
        imprecise, worst, errors = too_imprecise(precision, sigma, self.inputs[4])
        return Assessment(precision, test, false, rigorous_elements, rigorous_parallaxes,
                          above, condition(self.jacobian), swapped, imprecise, worst,
                          errors, sigma, settings.sigma is not None,
                          geometry_limit(sigma, self.inputs[4]),
                          sigma0_test(precision, settings.sigma, settings.alpha))

    @property
    def accepted(self):
        """Converged, with every remaining y-parallax within ``max_parallax`` (per model)."""
        return self.converged & self.within_tolerance

    @property
    def diverged(self):
        """Not converged because the approximation ran away: its last remaining
        y-parallaxes above :data:`DIVERGED_MM`, or not numbers (per model)."""
        last = np.asarray(self._max_parallax_history[-1], dtype=float)
        return ~np.asarray(self.converged) & ~(last <= DIVERGED_MM)

    @property
    def status(self):
        """What became of the approximation (per model, as scipy's ``OptimizeResult``
        says it): ``"converged"``, ``"above the limit"`` (converged, a remaining y-parallax
        above ``max_parallax``), ``"diverged"`` or ``"not converged"`` (``max_iterations``
        reached). A str for one model, an array of them for a batch."""
        status = np.where(self.diverged, "diverged", "not converged").astype(object)
        status[np.asarray(self.converged)] = "converged"
        status[np.asarray(self.converged) & ~np.asarray(self.within_tolerance)] = \
            "above the limit"
        return status[()] if status.ndim == 0 else status

    @property
    def history_columns(self) -> dict:
        """The columns of :attr:`history` as numpy arrays (without pandas, which is slow to
        import for one pair)."""
        elements = np.stack([np.asarray(e.stack(), dtype=float) for e in self._elements_history])
        largest = np.stack([np.asarray(m, dtype=float) for m in self._max_parallax_history])
        n_iter = elements.shape[0]
        elements = elements.reshape(n_iter, -1, 5)
        largest = largest.reshape(n_iter, -1)
        n_models = elements.shape[1]
        columns = {"model": np.repeat(np.arange(n_models), n_iter)} if n_models > 1 else {}
        columns["iteration"] = np.tile(np.arange(n_iter), n_models)
        rows = elements.transpose(1, 0, 2).reshape(-1, 5)
        columns.update({name: rows[:, k] for k, name in enumerate(ELEMENTS)})
        columns["max_abs_p"] = largest.T.reshape(-1)
        if n_models > 1:
            last = np.repeat(np.asarray(self.iterations).reshape(-1), n_iter)
            keep = columns["iteration"] <= last
            columns = {name: column[keep] for name, column in columns.items()}
        return columns

    @property
    def history(self):
        """A row per approximation (a pandas DataFrame): the elements it used and the
        largest |p| they leave.

        For a batch, a column ``model`` (flat index) and each model's rows up to its own
        last approximation.
        """
        import pandas as pd

        return pd.DataFrame(self.history_columns)


@dataclass
class Assessment:
    """The tests of a pair's result (:meth:`PairResult.assess`), per model of a batch.

    ``precision`` (:class:`jerie.precision.Precision`), ``test`` the data snooping of the
    residuals (:class:`jerie.blunders.ResidualTest`), ``false_fixed_point`` where the
    approximation settled on wrong elements (with the ``rigorous_elements`` and
    ``rigorous_parallaxes`` that show it), ``above_limit`` a remaining y-parallax above
    ``max_parallax``, ``condition`` the reciprocal condition number of the derivatives
    (below :data:`RCOND`: the points do not fix the elements), ``swapped`` every base
    x - x* negative (the pictures probably swapped); ``imprecise`` the standard error of
    an element (``worst``, its ELEMENTS index) for the precision ``sigma`` of a y-parallax
    (the given one, ``sigma_given``, else :data:`jerie.precision.READING_SIGMA`) above
    ``limit``
    (:func:`jerie.precision.geometry_limit`), ``errors`` those standard errors;
    ``sigma0_test`` the test of sigma0 against the given sigma (or None).
    """

    precision: Precision
    test: ResidualTest
    false_fixed_point: np.ndarray
    rigorous_elements: Elements
    rigorous_parallaxes: np.ndarray
    above_limit: np.ndarray
    condition: np.ndarray
    swapped: np.ndarray
    imprecise: np.ndarray
    worst: np.ndarray
    errors: np.ndarray
    sigma: float
    sigma_given: bool
    limit: np.ndarray
    sigma0_test: object = None

    rcond = RCOND
    """The reciprocal condition number below which the points do not fix the elements."""

    @property
    def weak_geometry(self):
        """The points do not fix the five elements (per model)."""
        return ~(np.asarray(self.condition) >= self.rcond)

    @property
    def failed(self):
        """Per model: a weak or imprecise geometry, a false fixed point, a rejected residual
        test, or a remaining y-parallax above the limit."""
        return (self.weak_geometry | np.asarray(self.imprecise)
                | np.asarray(self.false_fixed_point) | np.asarray(self.test.rejected)
                | np.asarray(self.above_limit))

    def reason(self, index=()):
        """What failed for the model ``index`` of a batch: "weak geometry", "false fixed
        point", "imprecise geometry", "blunder", "above the limit", or None (the first that
        applies: the standard errors at a false fixed point are those of wrong elements)."""
        for name, flags in (("weak geometry", self.weak_geometry),
                            ("false fixed point", self.false_fixed_point),
                            ("imprecise geometry", self.imprecise),
                            ("blunder", self.test.rejected),
                            ("above the limit", self.above_limit)):
            if bool(np.asarray(flags)[index]):
                return name
        return None


def _gruber(array, roles):
    """The six points of section 4 out of all points (last axis), in the paper's numbering."""
    return array[..., roles]


@step("approximation")
def increments(method, x, reduction, p, f, roles, first=False):
    """Increments of the elements from the remaining parallaxes ``p`` by ``method``.

    ``flat`` (15) and ``mountain`` (18) use the six points ``roles``, as does a callable
    six-point rule ``rule(p6, b_i, d, f) -> (Elements, intermediates)`` (e.g.
    :func:`jerie.approximate.six_point_least_squares`); ``general`` solves (14) by least
    squares over all points (its geometry checked in the ``first`` approximation).
    Returns (Elements, intermediates).
    """
    if method == "general":
        if first:
            check_spread(x, reduction.y1 - p, reduction.x1, reduction.y1)
        try:
            return least_squares(reduction.x1, reduction.y1, x - reduction.x1, p, f,
                                 check=first), {}
        except (GeometryError, np.linalg.LinAlgError):  # say which degenerate geometry
            raise GeometryError(degenerate_geometry(x, reduction.y1 - p, reduction.x1,
                                                    reduction.y1)) from None
    b_i, d = bases_and_d(_gruber(x, roles), _gruber(reduction.x1, roles),
                         _gruber(reduction.y1, roles))
    if first:
        check_six_points(b_i, d)
    rule = method if callable(method) else SIX_POINT_RULES[method]
    elements, intermediates = rule(_gruber(p, roles), b_i, d, f)
    return elements, {"b_i": b_i, "d": d, **intermediates}


@step("reduction", count="parallaxes (14)")
def remaining_parallaxes(y1, y):
    """(14) the remaining y-parallaxes p = y(1) - y (y* - y in the first approximation)."""
    return arith.written(y1 - y, "parallax", "p = y(1) - y")


@step("elements", count="elements + increments")
def add_increments(elements, delta, active):
    """The elements of the next approximation: the elements so far plus the increments,
    for the models of the batch still ``active`` (the others keep theirs)."""
    if active.all():
        return Elements(*(np.asarray(e + de) for e, de in zip(elements, delta)))
    return Elements(*(np.where(active, e + de, e) for e, de in zip(elements, delta)))


def _models_inner(array):
    """``array`` with the models of a batch next to each other in memory: a view with the
    points along the last axis of an array with them along the first. numpy then runs an
    operation of the reduction along whole rows of models instead of six points at a time."""
    return np.moveaxis(np.ascontiguousarray(np.moveaxis(array, -1, 0)), 0, -1)


def check_six_points(b_i, d):
    """Raise :class:`GeometryError` if (15) or (18) would divide by zero.

    ``b_i`` are the bases x - x* of the six points of section 4 (paper's numbering along
    the last axis), ``d`` the mean |y| of points 3-6. A base below :data:`ZERO_MM` means
    a point with the same abscissa on both pictures (at infinite distance, or wrongly
    identified); d below it means points 3-6 on the x axis instead of at y = +d, -d.
    The error of a zero base has an attribute ``role`` (1-6): the point of section 4.
    """
    b_i = np.abs(np.asarray(b_i, dtype=float))
    d = np.abs(np.asarray(d, dtype=float))
    if b_i.min() >= ZERO_MM and d.min() >= ZERO_MM:        # the usual case, quickly
        return
    zero = ~(b_i >= ZERO_MM)                                # NaN too
    if np.any(zero):
        role = int(np.argmax(zero.reshape(-1, 6).any(axis=0))) + 1
        error = GeometryError(f"point {role} of section 4 has a zero base x - x* (the same "
                              f"abscissa on both pictures: a point at infinite distance, or "
                              f"not the same point); (15) and (18) divide by the bases")
        error.role = role
        raise error
    if not d.min() >= ZERO_MM:
        raise GeometryError("d, the mean |y| of points 3 to 6 of section 4, is zero: they "
                            "must lie off the x axis, at y = +d and -d ((15) and (18) divide "
                            "by d)")


def line_band(u, v):
    """The width of the narrowest band about a straight line that holds the points (u, v)
    (mm), and their extent (twice the largest distance from their centre); per model of
    a batch, or per picture (points along the last axis).

    The line is the principal axis of the points, at the angle theta of
    tan 2 theta = 2 Suv / (Suu - Svv), S the sums of the products of the coordinates
    from the centre; the band is measured across it."""
    n = np.shape(u)[-1]
    du = u - u.sum(axis=-1, keepdims=True) / n
    dv = v - v.sum(axis=-1, keepdims=True) / n
    uu, vv = du * du, dv * dv
    theta = np.arctan2(2 * (du * dv).sum(axis=-1), uu.sum(axis=-1) - vv.sum(axis=-1)) / 2
    across = dv * np.cos(theta)[..., None] - du * np.sin(theta)[..., None]
    return 2 * np.abs(across).max(axis=-1), 2 * np.sqrt((uu + vv).max(axis=-1))


def check_spread(x, y, x_star, y_star):
    """Raise :class:`GeometryError` (:func:`degenerate_geometry`) if the points lie on one
    straight line, or within a band narrower than :data:`BAND` of their extent, in either
    picture: the general method's (14) cannot fix the five elements from them, and the
    approximation would run away (over relief the normal equations are not singular
    enough to say so)."""
    if max(np.ndim(x), np.ndim(x_star)) > 1:    # a batch: a picture at a time, its models
        x, y, x_star, y_star = np.broadcast_arrays(x, y, x_star, y_star)   # along rows
        bands = (line_band(x, y), line_band(x_star, y_star))
    else:
        try:                            # one model: both pictures at once (quicker for one)
            u, v = np.array((x, x_star), dtype=float), np.array((y, y_star), dtype=float)
        except ValueError:              # shapes differ: broadcast them first
            x, y, x_star, y_star = np.broadcast_arrays(x, y, x_star, y_star)
            u, v = np.array((x, x_star), dtype=float), np.array((y, y_star), dtype=float)
        bands = (line_band(u, v),)
    if not all(np.all((width >= ZERO_MM) & (width >= BAND * extent)) for width, extent in bands):
        raise GeometryError(degenerate_geometry(x, y, x_star, y_star))


def degenerate_geometry(x, y, x_star, y_star):
    """What makes (14) singular at these points: the message of the GeometryError.

    Fewer than five points; zero bases x - x* everywhere (the same picture twice); all
    points on one straight line (in either picture); otherwise the general statement.
    """
    x, y, x_star, y_star = (np.asarray(a, dtype=float) for a in (x, y, x_star, y_star))
    if x.ndim > 1:
        return ("the points of a model of the batch do not determine the five elements "
                "(degenerate geometry: fewer than five points, all on one line, or zero "
                "bases x - x*)")
    n = x.shape[-1]
    if n < 5:
        return (f"{plural(n, 'point')} do not determine the five elements; at least five "
                f"are needed")
    if np.all(np.abs(x - x_star) < ZERO_MM):
        return ("every point has the same x on both pictures (zero bases x - x*): the two "
                "pictures are not a stereo pair")
    for name, (u, v) in (("left", (x, y)), ("right", (x_star, y_star))):
        width, extent = line_band(u, v)
        if width < ZERO_MM:
            return (f"all {n} points lie on one straight line in the {name} picture; the "
                    f"five elements need points spread over the overlap")
        if width < BAND * extent:
            return (f"all {n} points lie within a band {width:.3f} mm wide about one "
                    f"straight line in the {name} picture; the five elements need points "
                    f"spread over the overlap")
    return ("the points do not determine the five elements (the normal equations of (14) "
            "are singular): spread at least five points over the overlap, not on one line")


@step(count="convergence test", scope="relative orientation")
def orient_pair(x, y, x_star, y_star, f, roles=None, settings=None) -> PairResult:
    """Section 12: orient the new picture of a dependent pair by successive approximation.

    Parameters
    ----------
    x, y : corrected picture coordinates of the points in the preceding picture (mm),
        points along the last axis, models of a batch along leading axes.
    x_star, y_star : measured picture coordinates of the same points in the new picture.
    f : principal distance (mm).
    roles : for flat and mountain, the indices (along the last axis) of the points 1..6 of
        section 4, in the paper's numbering.
    settings : a :class:`jerie.settings.Settings` (default ``Settings()``), of which the
        orientation uses ``method`` (``"flat"`` (15), ``"mountain"`` (18), ``"general"``
        (least squares of (14)), or a six-point rule ``rule(p6, b_i, d, f) -> (Elements,
        intermediates)``), ``tolerance`` (stop when no y-parallax changes by more than this
        between two approximations, mm), ``max_iterations`` (the most increments to add
        before giving up: ``converged`` False), ``keep_steps`` (keep every approximation in
        full, for the computing forms) and ``max_parallax``: the required tolerance of the
        remaining y-parallaxes (mm), section 12 repeating the approximation "until the
        remaining ordinate differences (y-parallaxes) are within the required tolerances".
        A model whose approximation settles with a larger remaining parallax is not
        accepted (``within_tolerance`` False): a blunder, or a false fixed point of the
        approximation (with six points the iteration can settle on wrong elements;
        tests/test_properties.py has one). None: not checked. The statistical tests of the
        residuals are :meth:`PairResult.assess`.

    Raises
    ------
    InputError
        An unknown method, no roles for flat or mountain, the general method in an
        arithmetic that cannot run it, a principal distance that is not positive.
    GeometryError
        The points do not determine the elements (:func:`degenerate_geometry` for the
        general method, :func:`check_six_points` for flat and mountain).

    Examples
    --------
    A noise-free synthetic pair gives back its elements:

    >>> from jerie.synthetic import synthetic_pair
    >>> pair = synthetic_pair(seed=1, relief=0.2, extra_points=4)
    >>> result = orient_pair(pair.x, pair.y, pair.x_star, pair.y_star, pair.f)
    >>> bool(result.converged), int(result.iterations)
    (True, 6)
    >>> print(f"{float(result.elements.phi):.6f} {float(pair.elements.phi):.6f}")
    0.045046 0.045046

    The flat terrain method (15) from the six points of section 4:

    >>> flat = orient_pair(pair.x, pair.y, pair.x_star, pair.y_star, pair.f,
    ...                    roles=pair.roles, settings=Settings(method="flat"))
    >>> print(f"{float(flat.elements.phi):.6f}")
    0.045047
    """
    settings = Settings() if settings is None else settings
    method = settings.method
    arithmetic = arith.current()
    if not (callable(method) or method in METHODS):
        raise InputError(f"unknown method {method!r}: choose one of {', '.join(METHODS)}")
    if method != "general":
        if roles is None:
            raise InputError(f"the {method} method needs the six points of section 4 (roles)")
        roles = np.asarray(roles, dtype=int)
    elif not arithmetic.general_method:
        raise InputError(f"the general method is a modern least-squares solution, which the "
                         f"{arithmetic.name} arithmetic cannot run; it runs the flat and "
                         f"mountain methods")
    if not (f > 0 if isinstance(f, float) else np.all(np.asarray(f, dtype=float) > 0)):
        raise InputError(f"f = {f}: the principal distance must be a positive number of mm")
    floats = arithmetic.float_numbers
    if floats:       # 0-d arrays: numpy combines them with arrays faster than Python floats
        x, y, x_star, y_star, f = (np.asarray(a, dtype=float) for a in (x, y, x_star, y_star, f))
    if (floats and math.prod(np.shape(x_star)[:-1]) > BLOCK and not settings.keep_steps
            and not np.ndim(f)):
        return _in_blocks(x, y, x_star, y_star, f, roles, settings)
    return _approximations(x, y, x_star, y_star, f, roles, settings, floats)


def _approximations(x, y, x_star, y_star, f, roles, settings, floats):
    """The successive approximation of :func:`orient_pair`, its arguments checked."""
    method, tolerance = settings.method, settings.tolerance
    batch = np.shape(x_star)[:-1]
    if floats and batch:    # the points before the models in memory (views with them last)
        x, y, x_star, y_star = (_models_inner(a) for a in (x, y, x_star, y_star))
    zero = np.asarray(x_star[..., 0] * 0)
    elements = Elements.zeros(zero)
    active = np.ones(batch, dtype=bool)
    converged = np.zeros(batch, dtype=bool)
    iterations = np.zeros(batch, dtype=int)
    elements_history, largest_history, steps = [], [], []
    previous = None
    for iteration in range(settings.max_iterations + 1):
        if iteration == 0:      # the first approximation: p = y* - y, b = x - x* (14)
            reduction = Reduction(x_star, y_star, x_star, y_star, x_star, y_star, x_star, y_star)
        else:                   # later ones: reduce the ORIGINAL measurements (8)-(13)
            reduction = reduce(x_star, y_star, x, *(e[..., None] if batch else e
                                                     for e in elements), f)
        p = remaining_parallaxes(reduction.y1, y)
        largest = np.abs(p).max(axis=-1)
        elements_history.append(elements)
        largest_history.append(largest)
        if previous is not None:
            change = np.abs(p - previous).max(axis=-1)
            converged = converged | (active & (change <= tolerance))
        active = active & ~converged & (largest <= DIVERGED_MM)   # NaN: runaway too
        if settings.keep_steps:
            steps.append(Step(elements, reduction, p))
        if not active.any() or iteration == settings.max_iterations:
            break
        delta, intermediates = increments(method, x, reduction, p, f, roles, iteration == 0)
        if settings.keep_steps:
            steps[-1].increments, steps[-1].intermediates = delta, intermediates
        elements = add_increments(elements, delta, active)
        iterations = iterations + active
        previous = p
    limit = settings.max_parallax
    within = np.ones(batch, dtype=bool) if limit is None else largest <= limit
    return PairResult(elements=elements, parallaxes=p, reduction=reduction,
                      converged=converged, iterations=iterations, method=method,
                      tolerance=tolerance, within_tolerance=np.asarray(within),
                      _elements_history=elements_history,
                      _max_parallax_history=largest_history, steps=steps,
                      inputs=(x, y, x_star, y_star, f) if floats else None, roles=roles)


def _in_blocks(x, y, x_star, y_star, f, roles, settings):
    """:func:`orient_pair` of a batch of more than :data:`BLOCK` models (float64): a block
    of models at a time, the results joined into one.

    Each model's approximation is its own, so the blocks give what the whole batch would.
    A block that stops sooner than another carries its history on with its last entry,
    as the whole batch would have: a model that has stopped keeps its elements, and their
    reduction gives the same remaining y-parallaxes again.
    """
    batch = np.shape(x_star)[:-1]
    flat = [np.broadcast_to(a, batch + np.shape(a)[-1:]).reshape(-1, np.shape(a)[-1])
            for a in (x, y, x_star, y_star)]
    parts = [_approximations(*(a[start:start + BLOCK] for a in flat), f, roles, settings,
                             True)
             for start in range(0, len(flat[2]), BLOCK)]

    def joined(arrays):
        return np.concatenate(arrays).reshape(batch + np.shape(arrays[0])[1:])

    def history(name, index):
        """Entry ``index`` of each block's history ``name`` (its last if it has fewer)."""
        return [entries[min(index, len(entries) - 1)]
                for entries in (getattr(part, name) for part in parts)]

    length = max(len(part._elements_history) for part in parts)
    return PairResult(
        elements=Elements(*(joined([part.elements[k] for part in parts]) for k in range(5))),
        parallaxes=joined([part.parallaxes for part in parts]),
        reduction=Reduction(*(joined([part.reduction[k] for part in parts])
                              for k in range(len(Reduction._fields)))),
        converged=joined([part.converged for part in parts]),
        iterations=joined([part.iterations for part in parts]),
        method=settings.method, tolerance=settings.tolerance,
        within_tolerance=joined([part.within_tolerance for part in parts]),
        _elements_history=[Elements(*(joined([e[k] for e in history("_elements_history", i)])
                                      for k in range(5))) for i in range(length)],
        _max_parallax_history=[joined(history("_max_parallax_history", i))
                               for i in range(length)],
        inputs=(x, y, x_star, y_star, f), roles=roles)
