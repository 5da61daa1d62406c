"""(8)-(13) and Appendix 1: the measured picture coordinates reduced back to x^(1), y^(1).

(8)-(10) are the inverse picture maps of (7), (6), (5): the transposed rotation acting on the
ray.  (11)-(13) are obtained by eliminating the model point from the shifted projections
(1)-(4), with ``bz = (bz/bx) bx`` and ``by = (by/bx) bx`` so that the scale drops out.
"""
from functools import lru_cache

import sympy as sp

from .algebra import equal
from .projection import Rx, Ry, Rz, omega_map, phi_map, kappa_map, rotated_picture, \
    shifted_picture
from .symbols import (X, Y, Z, bx, by, bz, by_bx, bz_bx, f, kappa, omega, phi, x, x1, x2,
                      x3, y, y1, y2, y3)


def kappa_inverse(xs, ys, a=kappa):
    """(8): undo (7), ``Rz(kappa)`` acting on the ray of ``(x*, y*)``."""
    return rotated_picture(Rz(a), xs, ys)


def phi_inverse(xp, yp, a=phi):
    """(9): undo (6), ``Ry(phi).T`` acting on the ray of ``(x^(5), y^(5))``."""
    return rotated_picture(Ry(a).T, xp, yp)


def omega_inverse(xp, yp, w=omega):
    """(10): undo (5), ``Rx(omega).T`` acting on the ray of ``(x^(4), y^(4))``."""
    return rotated_picture(Rx(w).T, xp, yp)


def inverse_pairs():
    """(8)-(10) against (7)-(5): the pairs (forward, inverse), innermost last.

    Returns
    -------
    list of (str, callable, callable)
    """
    return [("8", kappa_map, kappa_inverse), ("9", phi_map, phi_inverse),
            ("10", omega_map, omega_inverse)]


def is_inverse(forward, inverse, xp=x3, yp=y3):
    """(8)-(10): True if ``inverse(forward(p)) == p`` and ``forward(inverse(p)) == p``."""
    there = inverse(*forward(xp, yp))
    back = forward(*inverse(xp, yp))
    return equal(there, (xp, yp)) and equal(back, (xp, yp))


def ground_truth():
    """Picture coordinates of one model point at every stage of (1)-(4).

    ``x, y`` are (1) (the previous picture, at the origin, not turned), ``x^(1) ... y^(3)``
    are (2)-(4).  Every correct line of (11)-(13) and of Appendix 1 holds identically after
    this substitution.

    Returns
    -------
    dict
        symbol -> expression in X, Y, Z, bx, by, bz, f.
    """
    out = {}
    for stage, (u, v) in enumerate([(x, y), (x1, y1), (x2, y2), (x3, y3)]):
        out[u], out[v] = shifted_picture(stage)
    return out


def holds(equation):
    """(11)-(13), A1: True if ``equation`` (in picture coordinates) holds for every point.

    The ratios ``by/bx``, ``bz/bx`` are replaced by ``by/bx``, ``bz/bx`` of the base.
    """
    g = dict(ground_truth())
    g[by_bx], g[bz_bx] = by / bx, bz / bx
    return equal(equation.lhs.xreplace(g), equation.rhs.xreplace(g))


def same_step(printed, derived):
    """Appendix 1: True if the printed line IS the derived step, not merely a true line.

    Both sides are compared identically in the symbols the line is written in (x^(3),
    x^(1), x, y^(3), y^(1), Y, Z, by, bz, by/bx, bz/bx, f), with no model point put in:
    a line that is true of every model point but is another step (say (12) where the text
    claims "(11) put in") is not the step.
    """
    return equal(printed.lhs, derived.lhs) and equal(printed.rhs, derived.rhs)


@lru_cache(maxsize=None)
def depth():
    """(11): the depth ``Z`` from x and x^(1), by eliminating X from (1) and (2).

    Returns
    -------
    sympy.Expr
        ``bx f / (x - x^(1))``.
    """
    g = ground_truth()
    sol = sp.solve([sp.Eq(x, g[x]), sp.Eq(x1, g[x1])], [X, Z], dict=True)
    (s,) = sol
    return s[Z]


@lru_cache(maxsize=None)
def x1_from_x3():
    """(12): x^(1) from x^(3) and x, eliminating X, Z from (1), (2), (4).

    Returns
    -------
    sympy.Expr
        in x^(3), x, f and bz/bx.
    """
    g = ground_truth()
    eqs = [sp.Eq(x, g[x]), sp.Eq(x1, g[x1]), sp.Eq(x3, g[x3])]
    (s,) = sp.solve(eqs, [X, Z, x1], dict=True)
    return sp.factor(s[x1].subs(bz, bz_bx * bx))


@lru_cache(maxsize=None)
def y1_from_y3():
    """(13): y^(1) from y^(3), x and x^(1), eliminating X, Y, Z from (1), (2), (4).

    Returns
    -------
    sympy.Expr
        in y^(3), x, x^(1), f, by/bx and bz/bx.
    """
    g = ground_truth()
    eqs = [sp.Eq(x, g[x]), sp.Eq(x1, g[x1]), sp.Eq(y3, g[y3]), sp.Eq(y1, g[y1])]
    (s,) = sp.solve(eqs, [X, Y, Z, y1], dict=True)
    return sp.expand(s[y1].subs({bz: bz_bx * bx, by: by_bx * bx}))


def reduce_measured(xs, ys, xl, w=omega, a=phi, kp=kappa, ry=by_bx, rz=bz_bx):
    """(8), (9), (10), (12), (13) in turn: the measured ``(x*, y*)`` reduced to x^(1), y^(1).

    Parameters
    ----------
    xs, ys : sympy.Expr
        measured picture coordinates x*, y* of the new picture.
    xl : sympy.Expr
        corrected abscissa x of the same point in the previous picture.
    w, a, kp, ry, rz : sympy.Expr
        omega, phi, kappa, by/bx, bz/bx.

    Returns
    -------
    tuple of sympy.Expr
        ``(x^(1), y^(1))``.
    """
    u, v = kappa_inverse(xs, ys, kp)
    u, v = phi_inverse(u, v, a)
    u, v = omega_inverse(u, v, w)
    s12 = {x3: u, x: xl, bz_bx: rz}
    u1 = x1_from_x3().xreplace(s12)
    v1 = y1_from_y3().xreplace({y3: v, x: xl, x1: u1, bz_bx: rz, by_bx: ry})
    return u1, v1


def _with_11(e):
    """Replace Z by (11) and by, bz by their ratios to bx, term by term."""
    e = e.subs(Z, bx * f / (x - x1)).subs({bz: bz_bx * bx, by: by_bx * bx})
    return sp.expand(e)


def appendix_steps():
    """Appendix 1, line by line: each line derived from the one before by one operation.

    Returns
    -------
    dict
        part ("1" ... "10 (13)") -> sympy Eq, in the order of the appendix.
    """
    g = ground_truth()
    ratio = sp.cancel(g[x3] / g[x2])                      # (4): x3 = x2 Z/(Z - bz)
    assert sp.cancel(g[x2] - g[x1]) == 0                  # (3): x2 = x1
    s1 = sp.Eq(x3, x1 / sp.expand(1 / ratio))             # x3 = x1 / (1 - bz/Z)
    (r2,) = sp.solve(s1, x1)
    s2 = sp.Eq(x1, x3 * sp.expand(r2 / x3))              # x1 = x3 (1 - bz/Z)
    s3 = sp.Eq(x1, x3 * _with_11(s2.rhs / x3))            # (11) put in
    s4 = sp.Eq(x1, sp.collect(sp.expand(s3.rhs), x1))     # multiplied out
    (r5,) = sp.solve(s4, x1)                              # all x1 grouped
    s5 = sp.Eq(x1, sp.factor(r5))
    s6 = sp.Eq(y3, g[y3])
    s7 = sp.Eq(y3 * (1 - bz / Z), sp.cancel(g[y3] * (1 - bz / Z)))
    s8 = sp.Eq(s7.lhs, y1 + sp.cancel(s7.rhs - g[y1]))    # (2): -Y f/Z = y1
    (r9,) = sp.solve(s8, y1)
    s9 = sp.Eq(y1, y3 * (1 - bz / Z) + sp.expand(r9 - y3 * (1 - bz / Z)))
    s10 = sp.Eq(y1, y3 * _with_11(1 - bz / Z) + _with_11(s9.rhs - y3 * (1 - bz / Z)))
    return {"1": s1, "2": s2, "3": s3, "4": s4, "5 (12)": s5, "6": s6, "7": s7, "8": s8,
            "9": s9, "10 (13)": s10}
