"""Sections 6 and 7: approximate elements from the y-parallaxes, (15), (17), (18), and a
general least-squares solution of (14).

The y-parallaxes ``p`` of the six points of section 4 have the points along their last
axis in the paper's numbering (index 0 is point 1): 1 and 2 the principal points of the
preceding and of the new picture, 3 and 5 on the principal vertical of the preceding picture
at y = +d and -d, 4 and 6 on that of the new picture at y = +d and -d.

How b, b_i and d are taken from real measurements (the paper assumes ideal positions):
b_i = x_i - x*_i in the first approximation and x_i - x(1)_i in the later ones (section 7);
the flat-terrain b of (15) is the mean of the six b_i; d is the mean of |y| of points 3-6,
y being y* in the first approximation and the reduced y(1) in the later ones, i.e. the
ordinate at which (14) is evaluated (see :func:`bases_and_d`).
"""

from __future__ import annotations

import numpy as np

from . import arith
from .arith import step, written
from .errors import GeometryError
from .parallax import Elements, parallax_coefficients, six_point_coefficients


@step("approximation", count="b_i, d")
def bases_and_d(x, x_reduced, y_reduced):
    """b_i = x - x(1) (x - x* in the first approximation) and d = mean |y| of points 3-6.

    All arrays have the six points of section 4 along the last axis, paper's numbering.
    Returns (b_i, d).
    """
    b_i = written(x - x_reduced, "coordinate", "b = x - x(1)")
    d = written(sum(abs(y_reduced[..., i]) for i in (2, 3, 4, 5)) / 4, "coordinate",
                "d = mean |y|")
    return b_i, d


@step("approximation", count="(15)")
def flat_terrain(p, b, d, f):
    """(15) the approximate elements for flat terrain, x - x* = b, |y| = d (points 3-6).

    kappa = -1/(3b) (p1 + p3 + p5 - p2 - p4 - p6)
    phi   = -f/(2bd) (p3 - p5 - p4 + p6)
    omega = -f/(4d^2) (2p1 + 2p2 - p3 - p4 - p5 - p6)
    bz/bx = f/(2bd) (p4 - p6)
    by/bx = 1/(3b) (p2 + p4 + p6) - 1/(3b) (3f + 2d^2/f) omega

    This is exactly the least-squares solution of (16) with all b_i = b (see derivations).
    Returns (Elements, intermediates): the sums of parallaxes that a computer forms first.
    """
    p1, p2, p3, p4, p5, p6 = (p[..., i] for i in range(6))
    sums = {
        "p1+p3+p5-p2-p4-p6": written(p1 + p3 + p5 - p2 - p4 - p6, "parallax",
                                     "p1+p3+p5-p2-p4-p6"),
        "p3-p5-p4+p6": written(p3 - p5 - p4 + p6, "parallax", "p3-p5-p4+p6"),
        "2p1+2p2-p3-p4-p5-p6": written(2 * p1 + 2 * p2 - p3 - p4 - p5 - p6, "parallax",
                                       "2p1+2p2-p3-p4-p5-p6"),
        "p4-p6": written(p4 - p6, "parallax", "p4-p6"),
        "p2+p4+p6": written(p2 + p4 + p6, "parallax", "p2+p4+p6"),
    }
    kappa = written(-1 / (3 * b) * sums["p1+p3+p5-p2-p4-p6"], "angle", "κ")
    phi = written(-f / (2 * b * d) * sums["p3-p5-p4+p6"], "angle", "φ")
    omega = written(-f / (4 * d**2) * sums["2p1+2p2-p3-p4-p5-p6"], "angle", "ω")
    bz_bx = written(f / (2 * b * d) * sums["p4-p6"], "ratio", "bz/bx")
    by_bx = written(1 / (3 * b) * sums["p2+p4+p6"]
                    - 1 / (3 * b) * (3 * f + 2 * d**2 / f) * omega, "ratio", "by/bx")
    return Elements(omega, phi, kappa, by_bx, bz_bx), sums


@step("approximation", count="b (15)")
def flat_terrain_from_bases(p, b_i, d, f):
    """(15) with b the mean of the six bases b_i: the flat-terrain rule of section 6.

    The same signature as :func:`mountain_terrain`, so both serve as a six-point rule of
    :func:`jerie.pair.orient_pair`. Returns (Elements, intermediates with b and the sums).
    """
    b = written(sum(b_i[..., i] for i in range(6)) / 6, "coordinate", "b = mean b_i")
    elements, sums = flat_terrain(p, b, d, f)
    return elements, {"b": b, **sums}


@step("approximation", count="(16)")
def six_point_least_squares(p, b_i, d, f, weights=None):
    """(16) solved by least squares, unweighted or with ``weights`` (float64 only).

    The design matrix is (16) (:func:`jerie.parallax.six_point_coefficients`); weights
    1/b_i**2 give exactly the solution (18) of the weighted equations (17) (section 7:
    "each correction equation is weighted by factor 1/b_i"), unit weights the plain least
    squares the paper says there is "no theoretical need" to leave. The same signature as
    :func:`mountain_terrain`. Returns (Elements, {}).
    """
    A = six_point_coefficients(b_i, d, f)
    w = np.ones(np.shape(p)) if weights is None else np.asarray(weights, dtype=float)
    At = np.swapaxes(A, -1, -2) * w[..., None, :]
    solution = arith.solve(At @ A, (At @ np.asarray(p, dtype=float)[..., None])[..., 0])
    return Elements.from_array(solution), {}


@step("approximation", count="(18)")
def weighted_quotients(p, b_i, d, f):
    """(17) the abbreviations k = d/f, K = 1 + k^2, and the quotients of the equations
    (16) divided by b_i: P_i/b_i and the coefficients of omega, f/b_i (i = 1, 2) and
    K f/b_i (i = 3..6). Returns (k, K, q, a) with q = [P_i/b_i], a = [the omega coefficients].

    The transcription prints both abbreviations as kappa ("d/f = kappa and 1 + d^2/f^2 =
    1 + kappa^2 = kappa"); the paper has k and K.
    """
    k = written(d / f, "ratio", "k = d/f")
    K = written(1 + k**2, "ratio", "K = 1 + k²")
    q = [written(p[..., i] / b_i[..., i], "quotient", "P/b") for i in range(6)]     # P_i/b_i
    a = [written(f / b_i[..., i] * (1 if i < 2 else K), "quotient", "f/b (·K for 3-6)")
         for i in range(6)]
    return k, K, q, a


@step("approximation", count="(18)")
def omega_coefficients(a):
    """(18c) u = 2 f/b1 - K f/b3 - K f/b5,  v = 2 f/b2 - K f/b4 - K f/b6.

    The printed u has b2, b6 for b3, b5: wrong in the text as we have it, in print or in the
    transcription (the errata record it as undecided).
    """
    u = written(2 * a[0] - a[2] - a[4], "quotient", "u")
    v = written(2 * a[1] - a[3] - a[5], "quotient", "v")
    return u, v


@step("approximation", count="(18)")
def omega_from_both_halves(q, u, v):
    """(18b) omega_1 = (2 P1/b1 - P3/b3 - P5/b5)/u,  omega_2 = (2 P2/b2 - P4/b4 - P6/b6)/v;
    (18a) omega = omega_1 u^2/(u^2 + v^2) + omega_2 v^2/(u^2 + v^2).

    Returns (omega, omega_1, omega_2).
    """
    omega_1 = written((2 * q[0] - q[2] - q[4]) / u, "angle", "ω₁")
    omega_2 = written((2 * q[1] - q[3] - q[5]) / v, "angle", "ω₂")
    omega = written(omega_1 * u**2 / (u**2 + v**2) + omega_2 * v**2 / (u**2 + v**2), "angle",
                    "ω")
    return omega, omega_1, omega_2


@step("approximation", count="(18)")
def other_elements(q, a, omega, k):
    """(18d) Pbar_i/b_i = P_i/b_i - f/b_i omega (i = 1, 2), - f/b_i K omega (i = 3..6);
    (18e) phi   = -1/(2k) (Pbar3/b3 - Pbar5/b5 - Pbar4/b4 + Pbar6/b6)
          kappa = -1/3 (Pbar1/b1 + Pbar3/b3 + Pbar5/b5 - Pbar2/b2 - Pbar4/b4 - Pbar6/b6)
          by/bx = 1/3 (Pbar2/b2 + Pbar4/b4 + Pbar6/b6)
          bz/bx = 1/(2k) (Pbar4/b4 - Pbar6/b6)

    Returns (Elements, [Pbar_i/b_i]).
    """
    q_bar = [written(q[i] - a[i] * omega, "quotient", "P̄/b = P/b - (K) f/b ω")    # (18d)
             for i in range(6)]
    phi = written(-1 / (2 * k) * (q_bar[2] - q_bar[4] - q_bar[3] + q_bar[5]), "angle", "φ")
    kappa = written(-(q_bar[0] + q_bar[2] + q_bar[4] - q_bar[1] - q_bar[3] - q_bar[5]) / 3,
                    "angle", "κ")
    by_bx = written((q_bar[1] + q_bar[3] + q_bar[5]) / 3, "ratio", "by/bx")
    bz_bx = written(1 / (2 * k) * (q_bar[3] - q_bar[5]), "ratio", "bz/bx")
    return Elements(omega, phi, kappa, by_bx, bz_bx), q_bar


@step("approximation", count="(18)")
def mountain_terrain(p, b_i, d, f):
    """(17), (18a)-(18e) the approximate elements for mountainous terrain.

    (16) divided by b_i (the weighting 1/b_i of (17)), with k = d/f and K = 1 + k^2, solved
    from its normal equations, in the paper's order: (17) :func:`weighted_quotients`,
    (18c) :func:`omega_coefficients`, (18b) and (18a) :func:`omega_from_both_halves`,
    (18d) and (18e) :func:`other_elements`.

    Returns (Elements, intermediates) with k, K, P/b, u, v, omega_1, omega_2, Pbar/b.
    """
    k, K, q, a = weighted_quotients(p, b_i, d, f)
    u, v = omega_coefficients(a)
    omega, omega_1, omega_2 = omega_from_both_halves(q, u, v)
    elements, q_bar = other_elements(q, a, omega, k)
    intermediates = {"k": k, "K": K, "P/b": q, "f/b": a, "u": u, "v": v,
                     "omega_1": omega_1, "omega_2": omega_2, "Pbar/b": q_bar}
    return elements, intermediates


def normal_equations(x_reduced, y_reduced, b, p, f, weights=None):
    """The normal equations of (14), scaled so that the normal matrix has a unit diagonal.

    Returns (normal matrix, right-hand side, scale): the solution of the scaled system,
    divided by ``scale``, is the least-squares solution of (14). ``weights`` (optional,
    the shape of ``p``) weight the equations. The columns of the design matrix are scaled
    to unit length (the weighted length with ``weights``) before the products are summed
    over the points (:meth:`jerie.parallax.Coefficients.rows`: for a batch the sums run
    along whole rows of models).
    """
    coefficients = parallax_coefficients(x_reduced, y_reduced, b, f)
    p = np.asarray(p, dtype=float)
    w = None if weights is None else np.asarray(weights, dtype=float)
    if p.ndim <= 1:                 # one model: matrix products (quicker than einsum for one)
        At = coefficients.transposed()
        A = At.swapaxes(-1, -2)
        if w is not None:
            At = At * w[..., None, :]
        normal = At @ A
        scale = np.sqrt(normal.diagonal(0, -2, -1))[..., None]      # (..., 5, 1)
        normal /= scale                             # the rows and the columns, in place
        normal /= scale.swapaxes(-1, -2)
        return normal, (At @ p[..., None]) / scale, scale[..., 0]
    rows = coefficients.rows()                          # (5, points) + batch
    weighted = rows if w is None else rows * np.moveaxis(np.broadcast_to(w, p.shape), -1, 0)
    p = np.moveaxis(p, -1, 0)
    scale = np.sqrt(np.einsum("in...,in...->i...", weighted, rows))    # (5,) + batch
    rows = rows / scale[:, None]
    weighted = rows if w is None else weighted / scale[:, None]
    normal = np.einsum("in...,jn...->...ij", weighted, rows)
    absolute = np.einsum("in...,n...->...i", weighted, p)[..., None]
    return normal, absolute, np.moveaxis(scale, 0, -1)


RCOND = 1e-5
"""The smallest reciprocal condition number of the coefficients of (14) (columns scaled to
unit length) at which the points fix the five elements: below it a reading error of 1
micrometre can move an element by some 0.01 rad or more (a condition number of 10^5 on
coefficients of some 100 mm per radian)."""


def check_geometry(normal):
    """Raise :class:`GeometryError` unless the scaled normal matrix of (14) is well
    conditioned: the ratio of its smallest to its largest eigenvalue (the square of the
    reciprocal condition number of the coefficients) must reach RCOND^2. Fewer than five
    useful points, points within a narrow band about one line, zero bases b fail it.

    For a batch the determinant decides first, as it can without the eigenvalues: they
    are at most the trace t of the matrix (positive semi-definite, of order n), so their
    ratio is at least det / t^n; the eigenvalues are computed only for the models whose
    determinant is below t^n RCOND^2.
    """
    if normal.ndim > 2:
        with np.errstate(invalid="ignore", over="ignore", under="ignore"):
            bound = np.trace(normal, axis1=-2, axis2=-1) ** normal.shape[-1] * RCOND**2
            normal = normal[~(np.linalg.det(normal) >= bound)]
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        eigenvalues = np.linalg.eigvalsh(normal if np.isfinite(normal).all()
                                         else np.nan_to_num(normal))
    if not np.all(eigenvalues[..., 0] >= RCOND**2 * eigenvalues[..., -1]):
        raise GeometryError("the points do not determine the five elements (degenerate "
                            "geometry: fewer than five useful points, all within a narrow "
                            "band about one line, or zero bases x - x*)")


def least_squares(x_reduced, y_reduced, b, p, f, weights=None, check=False):
    """(14) solved by least squares at points anywhere: the modern generalisation.

    ``x_reduced``, ``y_reduced`` are x*, y* in the first approximation and x(1), y(1)
    later; ``b`` = x - x* (later x - x(1)); ``p`` the y-parallaxes; points along the last
    axis, models along leading axes. Solved from the normal equations, as the paper solves
    (16) and (17), scaled to a unit diagonal (numpy, batched). With ``check`` the geometry
    is tested first (:func:`check_geometry`). Returns the Elements (float64 only).
    """
    with np.errstate(invalid="ignore", divide="ignore"):
        normal, absolute, scale = normal_equations(x_reduced, y_reduced, b, p, f, weights)
    if check:
        check_geometry(normal)
    try:
        solution = np.linalg.solve(normal, absolute)[..., 0] / scale
    except np.linalg.LinAlgError:
        if normal.ndim < 3:
            raise
        # a model of the batch whose approximation has run away (its matrix singular) gets
        # no solution; the others keep theirs
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            singular = ~(np.linalg.cond(np.nan_to_num(normal)) < 1 / np.finfo(float).eps)
        safe = np.where(singular[..., None, None], np.eye(normal.shape[-1]), normal)
        solution = np.linalg.solve(safe, absolute)[..., 0] / scale
        solution[singular] = np.nan
    return Elements.from_array(solution)
