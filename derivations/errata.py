"""The errata table: every printed formula held against its derivation, and the evidence.

Each check derives the formula afresh (from :mod:`projection`, :mod:`reduction`,
:mod:`parallax`, :mod:`approximate`, :mod:`strip`, :mod:`conventions`), compares it with the
printed reading of :mod:`printed`, and carries a verdict:

``agrees``
    the printed formula is the derived one (decided exactly);
``misprint``
    the printed formula is wrong, whoever set it, and the evidence in the text shows that
    the fault is the print's, not the transcription's (``evidence`` says what it is); a
    numerical counterexample is attached;
``transcription``
    the transcription garbled a formula that was right: the intended formula is clear and
    agrees;
``undecided``
    wrong in the text as we have it, but whether the print or the transcription made the
    fault cannot be told from the text (``decide`` says what would decide it, e.g. a scan
    of the printed page); a numerical counterexample is attached;
``deviation``
    the project departs on purpose from what the paper says: the reason, the derivation of
    what each way gives, and ``test``, the test that shows the departure's effect on a
    noise-free strip.

The verdict is a judgement written here; the comparison is computed.  A record ``holds``
when the two are consistent: agrees and transcription need equality; misprint and
undecided a counterexample (to the reading, or for a garble read right, to the literal
text) and their evidence or what would decide; deviation a difference between the paper's
way and the project's, and its test.  :func:`records` runs every check;
:func:`verdict_counts` and :func:`counts_table` count the verdicts without running them.
"""
from dataclasses import dataclass, field
from typing import Callable

import sympy as sp

from . import approximate as ap
from . import conventions as cv
from . import parallax as px
from . import projection as pj
from . import reduction as rd
from . import strip as st
from .algebra import counterexample, equal, is_zero, series_check, taylor
from .printed import PBAR, PRINTED, Pi, X_i, Y_i, bi, omega_1, omega_2, u, v, y_2, y_star3
from .symbols import (B, PAR, PP, UNKNOWNS, K, Omega, Phi, X, Y, Z, b, bx, by, by_bx, bz,
                      bz_bx, d, f, k, kappa, omega, phi, tex, x, x1, x2, x3, x4, x5, x_star,
                      y, y1, y2, y3, y4, y5, y_star)

VERDICTS = ("agrees", "misprint", "transcription", "undecided", "deviation")


@dataclass
class Outcome:
    """What a check computed: the derived formula, whether the printed one equals it."""

    derived: str
    equal: bool
    method: str = "symbolic"
    counterexample: dict = None


@dataclass
class Check:
    """One row of the errata table: the key, what is checked, the verdict and its reason."""

    equation: str
    part: str
    checked: str
    verdict: str
    reason: str
    run: Callable[[], Outcome] = field(repr=False)
    evidence: str = ""
    decide: str = ""
    test: str = ""


def _eq(lhs, rhs):
    return tex(lhs) + " = " + tex(rhs)


def _compare(key, derived_rhs, lhs=None, subs=None, derived_tex=None):
    """Printed rhs against ``derived_rhs`` (both after ``subs``), exactly."""
    e = PRINTED[key]
    a, bb = e.rhs, derived_rhs
    if subs:
        a, bb = sp.sympify(a).xreplace(subs), sp.sympify(bb).xreplace(subs)
    same = is_zero(a - bb)
    cx = None if same else counterexample(a, bb)
    return Outcome(derived_tex or _eq(e.lhs if lhs is None else lhs, derived_rhs), same,
                   "symbolic" if same else "symbolic + numeric counterexample", cx)


# --- (1)-(4) ---------------------------------------------------------------------------

def _stage(eq, part, stage, coord):
    def run():
        der = pj.shifted_picture(stage)[coord]
        return _compare((eq, part), der)
    return run


def _via(eq, part, lhs, prev, kind):
    """Recursive form: derive the factor (or the addend) from the ground truth."""
    def run():
        g = rd.ground_truth()
        if kind == "ratio":
            der = prev * sp.factor(sp.cancel(g[lhs] / g[prev]))
        else:
            der = prev + sp.factor(sp.cancel(g[lhs] - g[prev]))
        e = PRINTED[(eq, part)]
        same = equal(sp.sympify(e.rhs).xreplace(g), g[lhs])
        cx = None if same else counterexample(sp.sympify(e.rhs).xreplace(g), g[lhs])
        return Outcome(_eq(lhs, der), same, "symbolic" if same else
                       "symbolic + numeric counterexample", cx)
    return run


# --- (5)-(10) --------------------------------------------------------------------------

def _map(eq, part, fn, args, coord):
    def run():
        return _compare((eq, part), fn(*args)[coord])
    return run


def _printed_map(eq):
    ex, ey = PRINTED[(eq, {"5": "x(4)", "6": "x(5)", "7": "x*"}[eq])], \
        PRINTED[(eq, {"5": "y(4)", "6": "y(5)", "7": "y*"}[eq])]
    src = {"5": (x3, y3), "6": (x4, y4), "7": (x5, y5)}[eq]

    def step(a, c):
        s = {src[0]: a, src[1]: c}
        return ex.rhs.xreplace(s), ey.rhs.xreplace(s)
    return step


def _chain():
    steps = [_printed_map(e) for e in ("5", "6", "7")]
    M = pj.rotation_matrix()
    same = pj.chain_is_collinearity(steps) and pj.is_rotation(M)
    der = (r"x^* = f\,\frac{c_1}{c_3},\ y^* = -f\,\frac{c_2}{c_3},\ c = M (P - C),\ M = "
           r"R_z(\kappa)^T R_y(\phi) R_x(\omega) = " + tex(M))
    return Outcome(der, same)


def _wolf_dewitt():
    m = cv.to_wolf_dewitt()
    der = (r"M_W = R_3(\kappa_W) R_2(\phi_W) R_1(\omega_W) = D M D,\ D = \mathrm{diag}(1,-1,-1)"
           r",\ \omega_W = " + tex(m["omega"]) + r",\ \phi_W = " + tex(m["phi"]) +
           r",\ \kappa_W = " + tex(m["kappa"]) + r",\ C_W = " + tex(m["C"].T))
    return Outcome(der, cv.wolf_dewitt_holds())


def _opencv():
    der = (r"R = M,\ t = -M b/|b|,\ (u, v) = (x/f, -y/f),\ x_2^T [t]_\times R\, x_1 = 0")
    return Outcome(der, cv.opencv_holds())


# --- (11)-(14) -------------------------------------------------------------------------

def _appendix(part):
    def run():
        der = rd.appendix_steps()[part]
        e = PRINTED[("A1", part)]
        if not rd.holds(der):
            raise AssertionError(f"derived appendix line {part} is false")
        printed = sp.Eq(e.lhs, e.rhs, evaluate=False)
        same = rd.same_step(printed, der) and rd.holds(printed)
        return Outcome(_eq(der.lhs, der.rhs), same,
                       "symbolic: the printed line is the derived step (both sides "
                       "identical) and true of every model point")
    return run


def _condition():
    """(14): exact reductions of an intersecting pair of rays give y^(1) = y."""
    g = rd.ground_truth()
    u1 = rd.x1_from_x3().xreplace({x3: g[x3], x: g[x]})
    v1 = rd.y1_from_y3().xreplace({y3: g[y3], x: g[x], x1: u1})
    v1 = v1.xreplace({by_bx: by / bx, bz_bx: bz / bx})
    u1 = u1.xreplace({by_bx: by / bx, bz_bx: bz / bx})
    same = equal(v1, g[y]) and equal(u1, g[x1])
    return Outcome(r"y^{(1)}[(12), (13)\ \text{of}\ (4)] = -f\,\frac{Y}{Z} = y", same)


def _parallax():
    expr, _ = px.parallax_equation()
    return _compare(("14", "p"), expr)


def _neglected():
    quad, _ = px.second_order_terms()
    first, _ = px.parallax_equation()
    ok = series_check(px.exact_parallax(), UNKNOWNS, 2, [first, quad])
    lower = not series_check(px.exact_parallax(), UNKNOWNS, 2, [first])
    return Outcome(r"p - (14) = " + tex(quad) + r" + O(3)", ok and lower,
                   "symbolic series; numeric check of the O(3) remainder (supplementary)")


# --- (15)-(18) -------------------------------------------------------------------------

def _assumption():
    pts = ap.control_points([b] * 6)
    same = all(sp.expand(xl - xs - b) == 0 for xs, ys, xl in pts) and \
        all(sp.Abs(ys) == d for _, ys, _ in pts[2:])
    return Outcome(r"x - x^* = b\ (\text{all points}),\ |y^*| = d\ (\text{points 3-6})", same)


def _flat(part, unknown):
    def run():
        sol, _ = ap.flat_terrain_solution()
        w = {omega: sol[omega]} if part == "by/bx" else None
        return _compare(("15", part), sol[unknown], subs=w,
                        derived_tex=_eq(unknown, sp.factor(sol[unknown])))
    return run


def _flat_all():
    est = []
    w = PRINTED[("15", "omega")].rhs
    for name in ("kappa", "phi", "omega", "bz/bx", "by/bx"):
        est.append(sp.sympify(PRINTED[("15", name)].rhs).xreplace({omega: w}))
    # the estimator in the order of UNKNOWNS
    A = ap.flat_terrain_system()
    n = ap.left_null_vector(A)
    same = ap.is_least_squares(est, A, PAR)
    return Outcome(r"G A = I,\ G n = 0,\ n = " + tex(sp.Matrix(n).T) +
                   r"\ \Rightarrow\ G = (A^T A)^{-1} A^T", same)


def _p16(i):
    def run():
        return _compare(("16", f"p_{i}"), ap.parallax_equations()[i - 1])
    return run


def _subsequent_b():
    der, u1 = px.exact_by_bx_coefficient()
    same = is_zero(der - (x - u1))
    return Outcome(r"\frac{\partial p}{\partial (by/bx)} = x - x^{(1)}\ \text{exactly, at any "
                   r"elements}", same)


def _abbrev():
    v = ap.weighted_equations()
    back = {k: d / f, K: 1 + d**2 / f**2}
    same = all(equal(vi.xreplace(back), (pi - Pi_) / bi_) for vi, pi, Pi_, bi_ in
               zip(v, ap.parallax_equations(), PP, B))
    return Outcome(r"k = \frac{d}{f},\ K = 1 + \frac{d^2}{f^2} = 1 + k^2", same)


def _v17(i):
    def run():
        return _compare(("17", f"v_{i}"), ap.weighted_equations()[i - 1])
    return run


def _groups():
    g = ap.omega_groups()
    return {u: g["u"], v: g["v"]}, g


def _w18a():
    uv, g = _groups()
    sol, _ = ap.mountain_solution()
    printed = sp.sympify(PRINTED[("18a", "omega")].rhs).xreplace(
        {omega_1: g["omega_1"], omega_2: g["omega_2"]}).xreplace(uv)
    same = is_zero(printed - sol[omega])
    return Outcome(r"\omega_{LS} = \frac{u^2 \omega_1 + v^2 \omega_2}{u^2 + v^2}"
                   r"\ \text{with (18b), (18c) as derived}", same)


def _w18b(part):
    def run():
        uv, g = _groups()
        return _compare(("18b", part), g[part], subs=uv,
                        derived_tex=_eq(sp.Symbol(part), g[part]))
    return run


def _w18c(part):
    def run():
        uv, g = _groups()
        return _compare(("18c", part), g[part])
    return run


def _w18d(part):
    def run():
        idx = [0, 1] if part == "i = 1, 2" else [2, 3, 4, 5]
        red = ap.reduced_observations()
        e = PRINTED[("18d", part)]
        same = True
        cx = None
        for i in idx:
            pr = sp.sympify(e.rhs).xreplace({Pi: PP[i], bi: B[i]})
            if not is_zero(pr - red[i]):
                same, cx = False, counterexample(pr, red[i])
        i0 = idx[0]
        der = _eq(PBAR[i0] / B[i0], red[i0]) + r",\ \dots"
        return Outcome(der, same, counterexample=cx)
    return run


def _w18e(part, unknown):
    def run():
        red = ap.reduced_solution()
        out = _compare(("18e", part), red[unknown])
        # composed: printed (18e) of printed (18d) of (18a) = the full least squares
        uv, g = _groups()
        w = ap.omega_weighted_mean()
        bars = {}
        for i in range(6):
            key = ("18d", "i = 1, 2" if i < 2 else "i = 3, 4, 5, 6")
            bars[PBAR[i]] = sp.sympify(PRINTED[key].rhs).xreplace(
                {Pi: PP[i], bi: B[i], omega: w}) * B[i]
        full, _ = ap.mountain_solution()
        composed = sp.sympify(PRINTED[("18e", part)].rhs).xreplace(bars)
        out.equal = out.equal and is_zero(composed - full[unknown])
        out.method = "symbolic (also: composed with (18a), (18d) = normal equations of (17))"
        return out
    return run


# --- (19)-(21) -------------------------------------------------------------------------

def _simple(key, derived):
    def run():
        return _compare(key, derived())
    return run


def _absolute():
    expr, _ = st.absolute_orientation_equation()
    return _compare(("21", "v_i"), expr, lhs=sp.Symbol("v_i"), subs={X_i: X, Y_i: Y})


def _angle(part):
    name = part.split("_")[0]
    own = {"phi": st.phi_p, "omega": st.omega_p}[name]

    def run():
        ser = st.rotated_elements_series(1)
        first = sp.Add(*ser[name])
        e = PRINTED[("21", part)]
        prime = [s for s in sp.sympify(e.rhs).free_symbols if s.name.endswith("'")][0]
        first = first.xreplace({own: prime})
        same = is_zero(sp.sympify(e.rhs) - first)
        return Outcome(_eq(e.lhs, first) + r" + O(2)", same,
                       "symbolic series of the exact elements of M R^T")
    return run


def _base(part, idx, exact):
    def run():
        e = PRINTED[("21", part)]
        if exact:
            der = st.rotated_base()[idx]
            return _compare(("21", part), der)
        der = st.rotated_base_first_order()[idx]
        pr = sp.Add(*taylor(e.rhs, (Phi, Omega), 1))
        same = is_zero(pr - der)
        cx = None if same else counterexample(e.rhs, st.rotated_base()[idx])
        return Outcome(_eq(e.lhs, der) + r" + O(2)", same,
                       "symbolic, first order in Phi, Omega" +
                       ("" if same else " + numeric counterexample"), cx)
    return run


def _section9(part):
    def run():
        d = st.base_from_ratios()
        e = PRINTED[("section 9", part)]
        ratio = {"by": by_bx, "bz": bz_bx}[part]
        read = sp.sympify(e.rhs).xreplace({ratio: d[f"{part}_bx"], bx: d["bx"]})
        same = is_zero(read - d[part]) and is_zero(d[part] - {"by": by, "bz": bz}[part])
        return Outcome(r"\frac{" + part + r"}{bx}\ \text{of (12), (13)} = " +
                       tex(d[f"{part}_bx"]) + r",\ bx\ \text{of (19)} = " + tex(d["bx"]) +
                       r"\ \Rightarrow\ " + part + " = " + tex(d[part]), same,
                       "symbolic: the ratios solved from (12), (13) for every model point")
    return run


def _section11():
    from .printed import BX2, BY2, BZ2, STRIP
    e = PRINTED[("section 11", "strip coordinates")]
    third = sp.symbols("bx_3 by_3 bz_3", real=True)
    bases = [(BX2[i], BY2[i], BZ2[i]) for i in range(2)] + [third]
    m = st.strip_point(bases, sp.Matrix(STRIP))
    read = sp.sympify(e.rhs).xreplace({X: m[0], Y: m[1], Z: m[2]})
    same = equal(tuple(read), tuple(STRIP))
    return Outcome(r"(X, Y, Z)\ \text{of (20) in model 3} = P_s - C_3,\ C_3 = b_1 + b_2"
                   r"\ \Rightarrow\ " + tex(e.rhs) + " = " + tex(STRIP), same,
                   "symbolic: (20) of the pictures of the third model of a strip")


def _common_picture():
    r = st.reduce_common_picture()
    own = equal(r["8-10"], r["start"])
    moved = equal(r["12-13"], r["displaced"])
    if not (own and moved and r["needs x"]):
        raise AssertionError("the reductions of the common picture are not as derived")
    same = equal(r["own"], r["displaced"])
    cx = counterexample(r["displaced"][1], r["own"][1])
    return Outcome(r"(8){-}(10)\ \text{undo (5)-(7)}:\ x^{(3)}, y^{(3)} = \text{(4), the "
                   r"picture at its centre } C;\ (12), (13):\ x^{(1)}, y^{(1)} = \text{the "
                   r"picture at } C - (0, by, bz)\text{, and (12) needs } x", same,
                   "symbolic: (8)-(10) of (5)-(7), then (12), (13) of (4)", cx)


def _control_heights():
    r = st.three_heights_are_determined()
    same = r["residuals zero"] and r["closing error"] != 0
    return Outcome(r"3\ \text{heights: the exact solution leaves } v_i = 0\text{, so it solves "
                   r"the normal equations};\ \text{a fourth: } v_4 \not\equiv 0\ "
                   r"\text{(the closing error)}", same, "symbolic")


def _pdef():
    e = PRINTED[("21", "p")]
    same = is_zero(e.rhs.xreplace({y_star3: y_star, y_2: y}) - (y_star - y))
    return Outcome(r"p = y^*_{(3)} - y_{(2)}\ \text{(the parallax (14) of the next pair)}",
                   same, "definition")


M_ = "misprint"
A_ = "agrees"
T_ = "transcription"
U_ = "undecided"
D_ = "deviation"

#: what decides a fault of the text that could be the print's or the transcription's
SCAN = "a scan of the printed page"

CHECKS = [
    Check("1", "x", "central projection onto the plane at distance f", A_,
          "the ray through the centre meets the picture plane at f X/Z", _stage("1", "x", 0, 0)),
    Check("1", "y", "central projection, ordinate counted against Y", A_,
          "y = -f Y/Z defines Jerie's picture ordinate", _stage("1", "y", 0, 1)),
    Check("2", "x(1)", "projection of P - (bx, 0, 0)", A_, "as derived",
          _stage("2", "x(1)", 1, 0)),
    Check("2", "y(1)", "projection of P - (bx, 0, 0)", A_, "as derived",
          _stage("2", "y(1)", 1, 1)),
    Check("3", "x(2)", "projection of P - (bx, by, 0)", A_, "as derived",
          _stage("3", "x(2)", 2, 0)),
    Check("3", "x(2) via x(1)", "x(2) in terms of x(1)", A_, "by does not move x",
          _via("3", "x(2) via x(1)", x2, x1, "ratio")),
    Check("3", "y(2)", "projection of P - (bx, by, 0)", A_, "as derived",
          _stage("3", "y(2)", 2, 1)),
    Check("3", "y(2) via y(1)", "y(2) in terms of y(1)", A_, "as derived",
          _via("3", "y(2) via y(1)", y2, y1, "sum")),
    Check("4", "x(3)", "projection of P - (bx, by, bz)", A_, "as derived",
          _stage("4", "x(3)", 3, 0)),
    Check("4", "x(3) via x(2)", "x(3) in terms of x(2)", A_, "Z/(Z - bz) = (1 - bz/Z)^-1",
          _via("4", "x(3) via x(2)", x3, x2, "ratio")),
    Check("4", "y(3)", "projection of P - (bx, by, bz)", U_,
          "printed Y - bz for Y - by: a wrong letter (the shift by moves y, bz does not)",
          _stage("4", "y(3)", 3, 1),
          decide="by and bz are both letters of the paper, (17) v_4 has the same pair swapped "
          "the other way, and the transcription garbles the base's letters elsewhere ('hz', "
          "'hr'' for bz, bx' in (21)); appendix line A1.6 "
          "prints the same formula with Y - by, which shows what the author meant but not "
          "whether the compositor or the OCR slipped in (4). Decided by " + SCAN + " of (4)."),
    Check("4", "y(3) via y(2)", "y(3) in terms of y(2)", U_,
          "printed (1 + bz/Z)^-1 for (1 - bz/Z)^-1: a sign",
          _via("4", "y(3) via y(2)", y3, y2, "ratio"),
          decide="the same factor is right on the x line of (4) and in appendix line A1.7, so "
          "the author had it right; a sign is a fault a compositor and an OCR make alike, and "
          "nothing in the text tells which made this one. Decided by " + SCAN + " of (4)."),
    Check("5", "x(4)", "ray mapped by Rx(omega), projected again", A_, "as derived",
          _map("5", "x(4)", pj.omega_map, (x3, y3), 0)),
    Check("5", "y(4)", "ray mapped by Rx(omega), projected again", A_, "as derived",
          _map("5", "y(4)", pj.omega_map, (x3, y3), 1)),
    Check("6", "x(5)", "ray mapped by Ry(phi), projected again", T_,
          "numerator garbled ('x + y + y + x + phi'); the stray line above it gives x(4) + f "
          "tan phi, the form derived", _map("6", "x(5)", pj.phi_map, (x4, y4), 0)),
    Check("6", "y(5)", "ray mapped by Ry(phi), projected again", T_,
          "numerator garbled ('y + see phi'); the stray line gives y(4) sec phi, as derived",
          _map("6", "y(5)", pj.phi_map, (x4, y4), 1)),
    Check("7", "x*", "ray mapped by Rz(kappa)^T, projected again", A_, "as derived",
          _map("7", "x*", pj.kappa_map, (x5, y5), 0)),
    Check("7", "y*", "ray mapped by Rz(kappa)^T, projected again", A_, "as derived",
          _map("7", "y*", pj.kappa_map, (x5, y5), 1)),
    Check("7", "chain (4)-(7)", "printed (5)-(7) composed on (4) = one collinearity", A_,
          "the chain is x* = f c1/c3, y* = -f c2/c3, c = M (P - C), M = Rz(kappa)^T Ry(phi) "
          "Rx(omega), a rotation", _chain),
    Check("7", "Wolf & DeWitt", "M_W = R3 R2 R1 (passive), image (x, y, -f), Z up", A_,
          "M_W = D M D, D = diag(1,-1,-1): omega_W = -omega, phi_W = phi, kappa_W = -kappa, "
          "C_W = (bx, -by, -bz)", _wolf_dewitt),
    Check("7", "OpenCV", "R, t of findEssentialMat/recoverPose", A_,
          "camera frame = Jerie's ray frame; (u, v) = (x/f, -y/f); R = M, t = -M b/|b|; "
          "epipolar constraint holds", _opencv),
    Check("8", "x(5)", "inverse of (7): Rz(kappa) on the ray", A_, "as derived",
          _map("8", "x(5)", rd.kappa_inverse, (x_star, y_star), 0)),
    Check("8", "y(5)", "inverse of (7): Rz(kappa) on the ray", T_,
          "'lambda*' for y* (an OCR garble: no lambda in the paper)",
          _map("8", "y(5)", rd.kappa_inverse, (x_star, y_star), 1)),
    Check("9", "x(4)", "inverse of (6): Ry(phi)^T on the ray", A_, "as derived",
          _map("9", "x(4)", rd.phi_inverse, (x5, y5), 0)),
    Check("9", "y(4)", "inverse of (6): Ry(phi)^T on the ray", A_, "as derived",
          _map("9", "y(4)", rd.phi_inverse, (x5, y5), 1)),
    Check("10", "x(3)", "inverse of (5): Rx(omega)^T on the ray", A_, "as derived",
          _map("10", "x(3)", rd.omega_inverse, (x4, y4), 0)),
    Check("10", "y(3)", "inverse of (5): Rx(omega)^T on the ray", A_, "as derived",
          _map("10", "y(3)", rd.omega_inverse, (x4, y4), 1)),
    Check("11", "Z", "X eliminated from (1) and (2)", A_,
          "printed only in the appendix (the main text skips from (10) to (12))",
          _simple(("11", "Z"), rd.depth)),
    Check("12", "x(1)", "X, Z eliminated from (1), (2), (4); bz = (bz/bx) bx", A_,
          "as derived; identical to appendix line A1.5", _simple(("12", "x(1)"),
                                                                  rd.x1_from_x3)),
    Check("13", "y(1)", "X, Y, Z eliminated from (1), (2), (4)", A_,
          "as derived; identical to appendix line A1.10", _simple(("13", "y(1)"),
                                                                   rd.y1_from_y3)),
    Check("14", "condition y(1) = y", "(12), (13) applied to (4) of a model point", A_,
          "exact reductions of a point seen in both pictures return y of the previous one",
          _condition),
    Check("14", "p", "first-order series of (8), (9), (10), (12), (13) in the 5 unknowns", A_,
          "exactly the first-order terms", _parallax),
    Check("14", "neglected terms", "second-order terms of the same series", A_,
          "the paper drops them; shown here; what is left after them is of third order",
          _neglected),
    Check("15", "assumption", "control points of section 4 with all b_i = b", T_,
          "garbled 'x - x* = b/y/ ... (for point 3-6) = d'; read x - x* = b, |y| = d for "
          "points 3-6", _assumption),
    Check("15", "kappa", "least squares of (16) with b_i = b", U_,
          "'f_1 + f_3' for p_1 + p_3 (read p_1 + p_3: every sum of (15) is of the parallaxes)",
          _flat("kappa", kappa),
          decide="f is a letter of the paper (the principal distance), so f for p is a slip "
          "a compositor can make as well as an OCR; the text cannot tell them apart. Decided "
          "by " + SCAN + " of (15)."),
    Check("15", "phi", "least squares of (16) with b_i = b", A_, "exactly least squares",
          _flat("phi", phi)),
    Check("15", "omega", "least squares of (16) with b_i = b", A_, "exactly least squares",
          _flat("omega", omega)),
    Check("15", "bz/bx", "least squares of (16) with b_i = b", A_, "exactly least squares",
          _flat("bz/bx", UNKNOWNS[3])),
    Check("15", "by/bx", "least squares of (16) with b_i = b (omega as derived)", A_,
          "exactly least squares", _flat("by/bx", UNKNOWNS[4])),
    Check("15", "all five", "printed (15) is the least-squares map of (16)", A_,
          "every row solves (16) (G A = I) and is orthogonal to the one redundancy n",
          _flat_all),
    Check("16", "p_1", "(14) at point 1: x* = -b_1, y* = 0, x = 0", A_, "as derived", _p16(1)),
    Check("16", "p_3", "(14) at point 3: x* = -b_3, y* = d, x = 0", A_, "as derived", _p16(3)),
    Check("16", "p_5", "(14) at point 5: x* = -b_5, y* = -d, x = 0", A_, "as derived",
          _p16(5)),
    Check("16", "p_2", "(14) at point 2: x* = 0, y* = 0, x = b_2", A_, "as derived", _p16(2)),
    Check("16", "p_4", "(14) at point 4: x* = 0, y* = d, x = b_4", A_, "as derived", _p16(4)),
    Check("16", "p_6", "(14) at point 6: x* = 0, y* = -d, x = b_6", A_, "as derived", _p16(6)),
    Check("16", "b subsequent", "exact coefficient of by/bx in p at any elements", A_,
          "d p/d(by/bx) = x - x(1) exactly (x(1) of (12)); x - x* is its value at zero "
          "elements", _subsequent_b),
    Check("17", "abbreviations", "k and K turn (16)/b_i into (17)", T_,
          "'d/f = kappa' and '1 + kappa^2 = kappa': the letters k and K came through as kappa; "
          "read k = d/f, K = 1 + k^2", _abbrev),
    Check("17", "v_1", "(16)_1 / b_1 less P_1/b_1", U_,
          "'F_4/b_1' for P_1/b_1 (read P_1/b_1: each v_i has its own P_i/b_i)", _v17(1),
          decide="F is no letter of the paper (a reading fault of P), but the index 4 for 1 "
          "could be the print's as well as the OCR's. Decided by " + SCAN + " of (17)."),
    Check("17", "v_3", "(16)_3 / b_3 less P_3/b_3", T_, "'kappa omega' for K omega", _v17(3)),
    Check("17", "v_5", "(16)_5 / b_5 less P_5/b_5", T_, "'kappa omega' for K omega", _v17(5)),
    Check("17", "v_2", "(16)_2 / b_2 less P_2/b_2", A_, "as derived", _v17(2)),
    Check("17", "v_4", "(16)_4 / b_4 less P_4/b_4", U_,
          "printed k by/bx for k bz/bx: a wrong letter ((16)_4 has b_4 d/f bz/bx); 'kappa "
          "omega' for K omega is transcription", _v17(4),
          decide="by and bz are both letters of the paper, (4) y(3) has the same pair swapped "
          "the other way, and the next term is by/bx, so a compositor and an OCR copying it "
          "are alike plausible; (16)_4 as printed is right. Decided by " + SCAN + " of (17)."),
    Check("17", "v_6", "(16)_6 / b_6 less P_6/b_6", T_, "'kappa omega' for K omega", _v17(6)),
    Check("18a", "omega", "normal equations of (17), solved for omega", A_,
          "exactly the least-squares omega (with u of (18c) as derived)", _w18a),
    Check("18b", "omega_1", "omega from points 1, 3, 5 alone", T_,
          "'g_3' for b_3 (no g in the paper)", _w18b("omega_1")),
    Check("18b", "omega_2", "omega from points 2, 4, 6 alone", A_, "as derived",
          _w18b("omega_2")),
    Check("18c", "u", "coefficient of omega in 2 v_1 - v_3 - v_5", U_,
          "printed b_2, b_6 for b_3, b_5: wrong indices (u belongs to points 1, 3, 5, as "
          "omega_1 of (18b) does); 'kappa' for K is transcription", _w18c("u"),
          decide="the wrong indices are those of v, printed beside u (f/b_2 ... f/b_6): a slip "
          "copying from the neighbouring formula, which a compositor and an OCR that writes "
          "LaTeX both make; (18b) has 1, 3, 5 right. Decided by " + SCAN + " of (18c)."),
    Check("18c", "v", "coefficient of omega in 2 v_2 - v_4 - v_6", T_, "'kappa' for K",
          _w18c("v")),
    Check("18d", "i = 1, 2", "P_i/b_i less the omega term of (17)", A_, "as derived",
          _w18d("i = 1, 2")),
    Check("18d", "i = 3, 4, 5, 6", "P_i/b_i less the omega term of (17)", T_,
          "'kappa omega' for K omega", _w18d("i = 3, 4, 5, 6")),
    Check("18e", "phi", "least squares of the reduced (17)", A_, "exactly least squares",
          _w18e("phi", phi)),
    Check("18e", "kappa", "least squares of the reduced (17)", A_, "exactly least squares",
          _w18e("kappa", kappa)),
    Check("18e", "by/bx", "least squares of the reduced (17)", A_, "exactly least squares",
          _w18e("by/bx", UNKNOWNS[4])),
    Check("18e", "bz/bx", "least squares of the reduced (17)", A_, "exactly least squares",
          _w18e("bz/bx", UNKNOWNS[3])),
    Check("19", "bx", "(11) solved for bx", A_, "as derived",
          _simple(("19", "bx"), st.scale_transfer)),
    Check("20", "Z", "(11)", A_, "as derived", _simple(("20", "Z"),
                                                        lambda: st.model_coordinates()[Z])),
    Check("20", "X", "(1) solved for X", A_, "as derived",
          _simple(("20", "X"), lambda: st.model_coordinates()[X])),
    Check("20", "Y", "(1) solved for Y", A_, "as derived",
          _simple(("20", "Y"), lambda: st.model_coordinates()[Y])),
    Check("section 9", "by", "by/bx of (12), (13) times bx of (19)", A_,
          "the ratios that make (12), (13) exact for every point are the base's, and bx of "
          "(19) is the base's, so by = (by/bx) bx is the base component of (4)",
          _section9("by")),
    Check("section 9", "bz", "bz/bx of (12), (13) times bx of (19)", A_,
          "as for by: bz = (bz/bx) bx is the base component of (4)", _section9("bz")),
    Check("section 11", "strip coordinates", "(20) of the third model plus the two bases "
          "before it", A_, "a strip of dependent pairs: each picture in standard position "
          "at its own centre, the centre of picture k the sum of the bases before it; (20) "
          "of model k is referred to that centre, so adding the sum gives the strip "
          "coordinates exactly", _section11),
    Check("section 12", "common picture", "the second picture's measurements reduced for "
          "the next model: (8)-(10), or (8, 9, 10, 12, 13) as printed", D_,
          "the project reduces the common picture by (8)-(10) only. Section 12 says (8, 9, "
          "10, 12, 13), but (12), (13) move the picture to its centre less (0, by, bz) of "
          "the model before, so the next model would be referred to a displaced centre, and "
          "(12) needs the abscissa x of the picture before, which the points new to the next "
          "model do not have. (8)-(10) leave it in standard position at its own centre, "
          "which is what (12), (13) and (20) of the next model assume", _common_picture,
          test="tests/test_derivations_deviations.py::test_common_picture_reduced_by_8_to_10"
          "_and_as_printed"),
    Check("section 12", "control heights", "Phi, Omega, h0 from three control heights, and "
          "from more", A_, "the project follows the paper: more than three heights by the "
          "adjustment (least squares), three by the exact solution of their three "
          "equations, which is the levelling the paper's graphical construction gives (the "
          "model through three heights). With three the adjustment has no redundancy: v = 0 "
          "whatever the heights, so a wrong height goes unnoticed; a fourth gives a closing "
          "error", _control_heights),
    Check("21", "v_i", "section 12: first-order depth change of a rotated model point", U_,
          "the relative sign of the Phi and Omega terms is wrong: with the senses of Phi and "
          "Omega fixed by (21) (by its phi, omega lines, and again by its bx, by lines) a "
          "turned model point changes its depth by X Phi - Y Omega, its height by "
          "-X Phi + Y Omega; the printed + X Phi + Y Omega has one sign for both. Which term "
          "carries the fault depends on the reading of Delta Z: a depth (Z of (20)) puts it "
          "on the Omega term, a height (the h of h0) on the Phi term", _absolute,
          decide="one sign, in a line nothing else in section 12 checks; a compositor's and "
          "an OCR's sign are alike. Decided by " + SCAN + " of section 12."),
    Check("21", "phi_1", "phi of M R^T, first order in all small angles", A_,
          "by construction: the model rotation R is defined (derivations.strip."
          "model_rotation) so that a picture with zero elements, as the first is, gets "
          "phi = Phi exactly; what is checked is the series at any elements",
          _angle("phi_1")),
    Check("21", "phi_2", "phi of M R^T, first order in all small angles", A_,
          "no second-order terms (kappa gets -Phi omega' at second order)", _angle("phi_2")),
    Check("21", "omega_1", "omega of M R^T, first order in all small angles", A_,
          "by construction: the model rotation R is defined so that a picture with zero "
          "elements, as the first is, gets omega = Omega exactly; what is checked is the "
          "series at any elements", _angle("omega_1")),
    Check("21", "omega_2", "omega of M R^T, first order in all small angles", T_,
          "'Omega^2': the index 2 slipped onto Omega; omega_2' + Omega has no second-order "
          "terms", _angle("omega_2")),
    Check("21", "bx", "first component of R b', exact", A_, "exact", _base("bx", 0, True)),
    Check("21", "by", "second component of R b', first order in Phi, Omega", A_,
          "drops bx' sin Phi sin Omega (second order: the 'secondary axis' remark)",
          _base("by", 1, False)),
    Check("21", "bz", "third component of R b', first order in Phi, Omega", M_,
          "two faults: the sign of bx' sin Phi (with it the bx and bz lines are no rotation: "
          "det cos 2 Phi), and the missing - by' sin Omega, of first order in Omega (the by "
          "line keeps bz' sin Omega, a term of the same size); 'hz', 'hr'' garbled bz, bx'",
          _base("bz", 2, False),
          evidence="the missing term is the print's: each base line of (21) is one plane "
          "rotation in one angle (bx and bz in Phi, by in Omega), and the bz line has the "
          "two-term form of the others, so the omission is the author's scheme, which "
          "forgets that the Omega rotation moves bz too; a reading fault would not leave "
          "the line in the form of its neighbours. The sign alone could be the OCR's (this "
          "line's letters are garbled) and would be undecided."),
    Check("21", "p", "section 12: the parallaxes of the next pair", T_,
          "'Y*[3rd picture] - Y[2rd picture]' garbled: read p = y*(3rd) - y(2nd), the "
          "picture ordinates of (14)", _pdef),
] + [
    Check("A1", part, f"appendix line {part}: the step claimed, and true", A_,
          {"1": "(3), (4)", "2": "line 1 inverted", "3": "(11) put in",
           "4": "multiplied out", "5 (12)": "x(1) grouped: (12)", "6": "(4)",
           "7": "line 6 times (1 - bz/Z)", "8": "(2)", "9": "line 8 solved for y(1)",
           "10 (13)": "(11) put in: (13)"}[part], _appendix(part))
    for part in ("1", "2", "3", "4", "5 (12)", "6", "7", "8", "9", "10 (13)")
]


def _literal_counterexample(e):
    """For a garble read right: a point where the literal text and the reading differ."""
    if e.literal is None or isinstance(e.rhs, sp.Tuple):
        return None
    return counterexample(e.literal, e.rhs)


def _consistent(c, out, e):
    """Whether the verdict of check ``c`` fits what it computed (see the module docstring)."""
    if c.verdict in ("agrees", "transcription"):
        return out.equal
    if c.verdict == "misprint":
        return (not out.equal) and out.counterexample is not None and bool(c.evidence)
    if c.verdict == "undecided":
        wrong = (not out.equal and out.counterexample is not None) or \
            (out.equal and out.counterexample is not None and e.literal is not None)
        return wrong and bool(c.decide)
    if c.verdict == "deviation":
        return (not out.equal) and bool(c.test)
    return False


def _record(c):
    e = PRINTED[(c.equation, c.part)]
    try:
        out = c.run()
        error = None
    except Exception as exc:  # a derivation that does not go through is a failure
        out, error = Outcome("", False, "error"), f"{type(exc).__name__}: {exc}"
    if c.verdict == "undecided" and out.equal and error is None:
        out.counterexample = _literal_counterexample(e)    # the text as we have it is wrong
    ok = c.verdict in VERDICTS and _consistent(c, out, e) and error is None
    return {"equation": c.equation, "part": c.part, "verdict": c.verdict,
            "printed": e.latex(), "derived": out.derived, "reason": c.reason,
            "evidence": c.evidence, "decide": c.decide, "test": c.test,
            "checked": c.checked, "source": e.source, "literal": e.literal_latex(),
            "method": out.method, "equal": out.equal, "holds": ok,
            "counterexample": out.counterexample, "error": error}


def records():
    """Run every check; one record per printed formula (see the module docstring).

    Returns
    -------
    list of dict
        keys ``equation, part, verdict, printed, derived, reason`` (LaTeX in printed and
        derived), ``evidence`` (misprint), ``decide`` (undecided), ``test`` (deviation), and
        ``checked, source, literal, method, equal, holds, counterexample, error``.
    """
    return [_record(c) for c in CHECKS]


def record(equation, part):
    """The record of one printed formula, e.g. ``record("18c", "u")``."""
    (c,) = [c for c in CHECKS if (c.equation, c.part) == (equation, part)]
    return _record(c)


def verdict_counts(checks=None):
    """How many records have each verdict (every verdict, in the order of VERDICTS).

    Counted from the checks, without running them (:func:`records` derives them).
    """
    checks = CHECKS if checks is None else checks
    counts = dict.fromkeys(VERDICTS, 0)
    for c in checks:
        counts[c.verdict] += 1
    return counts


#: what each verdict says, in a few words (the column of :func:`counts_table`)
MEANING = {"agrees": "the printed formula is the derived one",
           "misprint": "wrong in the print (the text shows it)",
           "transcription": "garbled by the transcription; right in the print",
           "undecided": "wrong in the text we have; print or transcription cannot be told",
           "deviation": "the project departs from the paper on purpose"}


def counts_table(checks=None):
    """The verdicts counted, a row each: verdict, what it says, count, the formulas.

    Returns
    -------
    pandas.DataFrame
        columns ``verdict``, ``meaning``, ``records``, ``formulas`` (the equation and part
        of each record, for every verdict but agrees), and a last row ``all``.
    """
    import pandas as pd

    checks = CHECKS if checks is None else checks
    rows = []
    for v, n in verdict_counts(checks).items():
        which = "" if v == "agrees" else "; ".join(
            f"({c.equation}) {c.part}" if not c.equation.startswith("section") else
            f"{c.equation}: {c.part}" for c in checks if c.verdict == v)
        rows.append({"verdict": v, "meaning": MEANING[v], "records": n, "formulas": which})
    rows.append({"verdict": "all", "meaning": "", "records": len(checks), "formulas": ""})
    return pd.DataFrame(rows)
