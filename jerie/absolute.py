"""Section 12: the absolute orientation of the first model, scale from spatial distances,
the model rotation Phi, Omega and h0 from control heights, and (21).

The first model is oriented with the elements of its first picture provisionally zero and
an approximate bx; its model coordinates (20) then differ from the ground by a scale, a
rotation and a shift. Section 12 takes them away in three steps:

1. The scale, "by comparison of spatial distances" between control points
   (:func:`scale_from_distances`); it gives the final base components.
2. The model rotation Phi, Omega and the vertical shift h0 from the control heights, by
   the correction equations (:func:`adjust_heights`)

       v_i = h0 + X_i Phi - Y_i Omega - dZ_i,    dZ_i = Zc_i - Z_i,  Zc_i = -H_i,

   solved exactly for three heights and by least squares ("the most probable values") for
   more. Z is the depth (downward) of (20); Zc_i = -H_i is the control height H_i turned
   into a depth below the height datum, so dZ_i is control less model and h0 is the depth
   coordinate of the first projection centre in that system (minus its height above the
   datum).
3. (21): Phi and Omega added to phi and omega of both pictures, and the base rotated.

Sign conventions, derived (see ``derivations/strip.py``): Phi and Omega are the increments
of phi and omega of the pictures, phi1 = phi1' + Phi, omega1 = omega1' + Omega, as (21)
prints them. For the first picture, whose elements are zero, its new matrix (7) is
Ry(Phi) Rx(Omega); a camera c = M (P - C) keeps seeing the same rays when the model turns,
P -> R P, if its matrix becomes M R^T; hence the model rotation is

    R = Rx(Omega)^T Ry(Phi)^T          (level = R model, about the first projection centre)

and to first order  X' = X - Phi Z,  Y' = Y + Omega Z,  Z' = Z + Phi X - Omega Y.

So the depth changes by X Phi - Y Omega: the correction equation as printed in section 12,
v_i = h0 + X_i Phi + Y_i Omega - dZ, gives the Phi and Omega terms the same sign, where (20)
and (21) (Y = -y/f Z) fix opposite signs. Which term is wrong depends on the reading: with
dZ a depth, as here, it is the Omega term; with dZ a height, the Phi term (the errata record
it as undecided). What is fixed, the relative sign, is implemented here.

The printed base lines of (21) (garbled in the transcription) read
bx = bx' cos Phi - bz' sin Phi, by = by' cos Omega + bz' sin Omega,
bz = bz' cos Phi - bx' sin Phi. The first two agree with R b to first order. The third has
the wrong sign of bx' sin Phi (the printed bx and bz lines together are not a rotation: the
determinant of [[cos, -sin], [-sin, cos]] is cos^2 - sin^2), and it omits -by' sin Omega,
which is of first order in Omega (though small, by' being small against bx'). Corrected:

    bx = bx' cos Phi - bz' sin Phi
    by = by' cos Omega + bz' sin Omega
    bz = bz' cos Phi + bx' sin Phi - by' sin Omega                                 (21)

:func:`first_order_21` is this corrected (21); :func:`rotate_elements`,
:func:`rotate_base` and :func:`rotate_points` apply R exactly. :func:`level` iterates the
height adjustment with the exact rotation until Phi and Omega change by less than a
tolerance, so that a noise-free model is levelled exactly.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import arith
from .arith import step, written
from .errors import GeometryError, NotConverged
from .rotation import angles, rotation_matrix, rx, ry
from .scale import per_point


# --- 1. scale from spatial distances -------------------------------------------------------

@step("distances")
def spatial_distances(X, Y, Z, name="d"):
    """The spatial distances between every two of the points (X, Y, Z), i < j.

    Returns an array of n (n - 1)/2 distances, in the order (0, 1), (0, 2), ..., (1, 2), ...
    (written on the form as ``name``); points along the last axis, strips of a batch along
    leading axes.
    """
    i, j = np.triu_indices(np.shape(X)[-1], k=1)
    dX, dY, dZ = X[..., j] - X[..., i], Y[..., j] - Y[..., i], Z[..., j] - Z[..., i]
    return written(arith.sqrt(dX * dX + dY * dY + dZ * dZ), "length", name)


@step("distances")
def scale_from_distances(model, ground):
    """Section 12: "Accurate scale value is determined by comparison of spatial distances."

    ``model`` and ``ground`` are (X, Y, Z) of the same control points (three arrays each),
    the model at its provisional scale, the ground in metres (any orthogonal system: the
    distances do not depend on it). The scale factor s (ground = s model) is the least
    squares solution of the distance equations D_ij = s d_ij over every pair of points:

        s = sum D_ij d_ij / sum d_ij^2.

    Why this: the residuals are then in metres on the ground, the same for every distance,
    so long distances (relatively more accurate) count most. For a noise-free model every
    ratio D/d is the same and the choice does not matter.

    Returns (s, d, D): the scale factor, the model and the ground distances.
    """
    if np.shape(model[0])[-1] < 2:
        raise GeometryError("a spatial distance needs two control points")
    d = spatial_distances(*model, name="d (model)")
    D = spatial_distances(*ground, name="D (ground)")
    dd = written((d * d).sum(axis=-1), "quotient", "Σ d²")
    if not np.all(np.asarray(dd, dtype=float) > 0):
        raise GeometryError("the control points coincide in the model")
    s = written((D * d).sum(axis=-1) / dd, "factor", "s (scale)")
    return s, d, D


# --- 2. Phi, Omega and h0 from the control heights ----------------------------------------

@step("heights")
def control_depth(H):
    """The control height H (upward, metres) as a depth below the height datum, Zc = -H."""
    return written(-H, "length", "Zc = -H")


@step("heights")
def height_differences(Z, H):
    """dZ_i = Zc_i - Z_i: control depth less model depth (section 12)."""
    return written(control_depth(H) - Z, "length", "dZ")


def height_coefficients(X, Y):
    """The coefficients of h0, Phi, Omega in v_i = h0 + X_i Phi - Y_i Omega - dZ_i."""
    one = X * 0 + 1
    return np.stack([one, X, -Y], axis=-1)


@dataclass
class HeightAdjustment:
    """Phi, Omega and h0 from the control heights, with dZ and the residuals v."""

    Phi: object
    Omega: object
    h0: object
    dZ: object
    v: object


BAND = 0.05
"""Control heights whose points (in plan) lie within a band narrower than this share of the
model's extent count as on one line: Phi and Omega are then fixed no better than the
heights' errors times the inverse of that share (20 times at 0.05) across the model."""


def height_band(X, Y):
    """The width of the narrowest band (in plan) holding the points (X, Y) (twice the
    largest distance from the line fitting them best) and their extent (the largest
    distance between two of them), per strip of a batch."""
    P = np.stack([np.asarray(X, dtype=float), np.asarray(Y, dtype=float)], axis=-1)
    centred = P - P.mean(axis=-2, keepdims=True)
    _, _, vt = np.linalg.svd(centred, full_matrices=False)
    across = np.abs(centred @ vt[..., -1, :][..., None])[..., 0]
    width = 2 * across.max(axis=-1)
    extent = np.linalg.norm(P[..., :, None, :] - P[..., None, :, :], axis=-1).max(axis=(-2, -1))
    return width, extent


def check_height_geometry(X, Y, extent=None):
    """Raise :class:`GeometryError` unless the control points determine Phi, Omega, h0:
    three or more heights, and not within a narrow band about one line: the band (in plan)
    must be at least :data:`BAND` times ``extent``, the extent of the model (metres;
    default the control points' own extent); for a batch, in every strip. The error has
    the attributes ``width`` and ``extent`` (m) when the band is too narrow."""
    n = np.shape(X)[-1]
    if n < 3:
        raise GeometryError(f"{n} control heights; Phi, Omega and h0 need three")
    width, own = height_band(X, Y)
    extent = own if extent is None else np.asarray(extent, dtype=float)
    if not np.all(width >= BAND * extent):
        worst = np.unravel_index(np.argmin(np.nan_to_num(width / extent, nan=-1.0)),
                                 np.shape(width)) if np.ndim(width) else ()
        w, e = float(np.asarray(width)[worst]), float(np.asarray(extent)[worst])
        error = GeometryError(f"the control heights lie within a band {w:.2f} m wide about "
                              f"one straight line, narrower than {BAND:g} of the model's "
                              f"extent ({e:.0f} m); Phi and Omega need three heights well "
                              f"off a line")
        error.width, error.extent = w, e
        raise error


@step("heights")
def adjust_heights(X, Y, Z, H, extent=None):
    """Section 12: Phi, Omega and h0 from the heights H of control points.

    The correction equations v_i = h0 + X_i Phi - Y_i Omega - dZ_i, dZ_i = -H_i - Z_i
    (X, Y, Z model coordinates, H the given heights, metres): for exactly three points the
    three equations are solved exactly (v = 0); for more, the normal equations give the most
    probable values (least squares). The sign of the Omega term is the one consistent with
    (20) and (21); the printed equation has +Y_i Omega (see the module docstring).

    ``extent`` the model's extent (m) for the test of the geometry
    (:func:`check_height_geometry`). Returns a :class:`HeightAdjustment`.
    """
    check_height_geometry(X, Y, extent)
    dZ = height_differences(Z, H)
    A = height_coefficients(X, Y)
    if np.shape(X)[-1] == 3:
        solution = arith.solve(A, dZ)
    else:
        At = np.swapaxes(A, -1, -2)
        normal = written(At @ A, "quotient", "normal equations")
        absolute = written(At @ dZ if np.ndim(dZ) == 1 else (At @ dZ[..., None])[..., 0],
                           "quotient", "absolute terms")
        solution = arith.solve(normal, absolute)
    solution = np.moveaxis(np.asarray(solution), -1, 0)       # the unknowns first
    h0 = written(solution[0], "length", "h0")
    Phi = written(solution[1], "angle", "Φ")
    Omega = written(solution[2], "angle", "Ω")
    v = written(per_point(h0, X) + X * per_point(Phi, X) - Y * per_point(Omega, X) - dZ,
                "length", "v")
    return HeightAdjustment(Phi, Omega, h0, dZ, v)


# --- 3. the model rotation, exactly and to first order (21) --------------------------------

def model_rotation(Phi, Omega):
    """R = Rx(Omega)^T Ry(Phi)^T: level = R model (about the first projection centre).

    The rotation that adds Phi to phi and Omega to omega of a picture with zero elements,
    exactly: its new matrix is R^T = Ry(Phi) Rx(Omega).
    """
    return np.swapaxes(rx(Omega), -1, -2) @ np.swapaxes(ry(Phi), -1, -2)


@step("rotation")
def rotate_points(R, X, Y, Z, names=("X", "Y", "Z")):
    """The model rotation applied exactly to points: (X, Y, Z) -> R (X, Y, Z) (written on
    the form as ``names``)."""
    R = np.moveaxis(R, (-2, -1), (0, 1))             # R[i, j]: over the batch of strips
    return tuple(written(per_point(R[i, 0], X) * X + per_point(R[i, 1], Y) * Y
                         + per_point(R[i, 2], Z) * Z, "length", names[i]) for i in range(3))


@step("rotation")
def rotate_base(R, bx, by, bz):
    """(21) exact: the base (bx', by', bz') -> R (bx', by', bz')."""
    return rotate_points(R, bx, by, bz, names=("bx", "by", "bz"))


@step("rotation")
def rotate_elements(R, omega, phi, kappa):
    """(21) exact: a picture's new elements, the angles of M R^T (M of its old elements)."""
    M = rotation_matrix(omega, phi, kappa) @ np.swapaxes(R, -1, -2)
    return tuple(written(a, "angle", name) for a, name in zip(angles(M), ("ω", "φ", "κ")))


@step("rotation")
def first_order_21(omega, phi, kappa, bx, by, bz, Phi, Omega):
    """(21) to first order in Phi, Omega, with the sign of the bz line corrected.

    phi = phi' + Phi, omega = omega' + Omega (kappa unchanged), and

        bx = bx' cos Phi - bz' sin Phi
        by = by' cos Omega + bz' sin Omega
        bz = bz' cos Phi + bx' sin Phi - by' sin Omega

    The paper prints - bx' sin Phi and omits - by' sin Omega in the bz line (see the module
    docstring). Agrees with the exact rotation to within terms of second order in Phi,
    Omega (and the angles of the picture).

    Returns (omega, phi, kappa, bx, by, bz).
    """
    cP = written(arith.cos(Phi), "function", "cos Φ")
    sP = written(arith.sin(Phi), "function", "sin Φ")
    cO = written(arith.cos(Omega), "function", "cos Ω")
    sO = written(arith.sin(Omega), "function", "sin Ω")
    return (written(omega + Omega, "angle", "ω"), written(phi + Phi, "angle", "φ"), kappa,
            written(bx * cP - bz * sP, "length", "bx"),
            written(by * cO + bz * sO, "length", "by"),
            written(bz * cP + bx * sP - by * sO, "length", "bz"))


@step("rotation")
def first_order_points(X, Y, Z, Phi, Omega):
    """The model rotation to first order: X - Phi Z, Y + Omega Z, Z + Phi X - Omega Y."""
    Phi, Omega = per_point(Phi, X), per_point(Omega, X)
    return (written(X - Phi * Z, "length", "X"), written(Y + Omega * Z, "length", "Y"),
            written(Z + Phi * X - Omega * Y, "length", "Z"))


# --- the levelling of the first model -------------------------------------------------------

@dataclass
class Levelling:
    """The model rotation of the first model: Phi, Omega (totals), h0, and how found.

    ``R`` the rotation (level = R model), ``adjustment`` the last height adjustment (its
    ``v`` the residual heights of the control points, metres), ``iterations`` the number
    of height adjustments, ``exact`` whether R was applied exactly (otherwise once, to
    first order, as the paper does). For a batch of strips the values are arrays over the
    batch; ``converged`` says per strip whether the iteration ended within
    ``max_iterations`` (a single strip that does not raises :class:`NotConverged`).
    """

    Phi: object
    Omega: object
    h0: object
    R: object
    adjustment: HeightAdjustment
    iterations: object
    exact: bool
    converged: object = True


def _largest(a, b):
    """max(|a|, |b|) as floats (per strip of a batch)."""
    return np.maximum(np.abs(np.asarray(a, dtype=float)), np.abs(np.asarray(b, dtype=float)))


@step("heights")
def level(X, Y, Z, H, exact=True, tolerance=1e-12, max_iterations=20, extent=None):
    """Section 12: Phi, Omega, h0 of the first model from the control heights H.

    ``X, Y, Z`` are the model coordinates (20) of the control points at the final scale,
    ``H`` their heights (points along the last axis, strips of a batch along leading
    axes). With ``exact`` the height adjustment is repeated with the exact
    rotation R(Phi, Omega) applied to the original model coordinates, the increments added
    to Phi and Omega, until both increments are below ``tolerance`` (radians); the fixed
    point is the exact levelling (zero increments mean the rotated model fits the heights
    with no further tilt). Otherwise one adjustment is made, as the paper does, and
    (21) is applied to first order by the caller. The iteration also ends when an
    increment is no smaller than the one before (section 3: "until no more improvements
    can be achieved by computation"), which is where a rounded arithmetic (the desk
    calculator's tables) leaves it; that increment is not added. In a batch every strip
    ends on its own (its elements and adjustment kept from then on). ``extent`` the
    model's extent (m) for the test of the geometry (:func:`check_height_geometry`).

    Returns a :class:`Levelling`.
    """
    adjustment = adjust_heights(X, Y, Z, H, extent)
    Phi, Omega = adjustment.Phi, adjustment.Omega
    batch = np.shape(Z)[:-1]
    active = np.ones(batch, dtype=bool)
    iterations = np.ones(batch, dtype=int)
    previous = _largest(Phi, Omega)
    while exact:
        R = model_rotation(Phi, Omega)
        new = adjust_heights(*rotate_points(R, X, Y, Z), H)
        adjustment = new if active.all() else _select(active, new, adjustment)
        iterations = iterations + active
        increment = _largest(new.Phi, new.Omega)
        add = active & (increment < previous)   # "until no more improvements can be achieved
        if add.all():                           # by computation": that increment not added
            Phi = written(Phi + new.Phi, "angle", "Φ (total)")
            Omega = written(Omega + new.Omega, "angle", "Ω (total)")
        elif add.any():
            Phi = written(np.where(add, Phi + new.Phi, Phi), "angle", "Φ (total)")
            Omega = written(np.where(add, Omega + new.Omega, Omega), "angle", "Ω (total)")
        active = add & (increment > float(tolerance))
        if not active.any():
            break
        previous = np.where(active, increment, previous)
        if np.max(iterations) > max_iterations:
            if not batch:
                raise NotConverged(f"the levelling of the first model did not converge in "
                                   f"{max_iterations} height adjustments (last increments "
                                   f"{float(new.Phi):.3g}, {float(new.Omega):.3g} rad)")
            break
    R = model_rotation(Phi, Omega)
    return Levelling(Phi, Omega, adjustment.h0, R, adjustment,
                     iterations if batch else int(iterations), exact, ~active if exact else
                     np.ones(batch, dtype=bool) if batch else True)


def _select(where, new, old):
    """The height adjustment ``new`` for the strips ``where``, ``old`` for the others."""
    def pick(a, b):
        w = where if np.ndim(a) == np.ndim(where) else where[..., None]
        return np.where(w, a, b)
    return HeightAdjustment(*(pick(getattr(new, k), getattr(old, k))
                              for k in ("Phi", "Omega", "h0", "dZ", "v")))


# --- the precision of the absolute orientation --------------------------------------------

@dataclass
class ControlResiduals:
    """Residuals of control observations with their precision (per strip of a batch).

    ``v`` the residuals (m), ``r_i`` their redundancy numbers, ``redundancy`` the number of
    observations less the unknowns, ``sigma0`` the a-posteriori standard deviation of one
    observation (m; NaN without redundancy).
    """

    v: np.ndarray
    r_i: np.ndarray
    redundancy: int
    sigma0: np.ndarray


def _residuals(v, r_i, unknowns):
    v = np.asarray(v, dtype=float)
    redundancy = v.shape[-1] - unknowns
    with np.errstate(invalid="ignore", divide="ignore"):
        sigma0 = (np.sqrt(np.sum(v * v, axis=-1) / redundancy) if redundancy > 0
                  else np.full(v.shape[:-1], np.nan))
    return ControlResiduals(v, np.asarray(r_i, dtype=float), redundancy, sigma0)


def height_residuals(X, Y, v):
    """The residual heights v of the height adjustment (section 12) with their redundancy
    numbers, the diagonal of I - A (A^T A)^-1 A^T, A the coefficients of h0, Phi, Omega at
    the control points (X, Y): redundancy n - 3."""
    A = np.asarray(height_coefficients(np.asarray(X, dtype=float), np.asarray(Y, dtype=float)))
    At = np.swapaxes(A, -1, -2)
    with np.errstate(invalid="ignore", divide="ignore"):
        hat = np.einsum("...ij,...ji->...i", A, np.linalg.solve(At @ A, At))
    return _residuals(v, 1 - hat, 3)


def distance_residuals(s, d, D):
    """The residuals v = s d - D (m) of the scale from spatial distances, one unknown
    (the scale s): redundancy numbers 1 - d_i^2 / sum d^2, redundancy (distances) - 1."""
    d, D = np.asarray(d, dtype=float), np.asarray(D, dtype=float)
    s = np.asarray(s, dtype=float)
    v = (s[..., None] if np.ndim(s) else s) * d - D
    return _residuals(v, 1 - d * d / np.sum(d * d, axis=-1, keepdims=True), 1)
