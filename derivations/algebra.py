"""Deciding identities: rational-trigonometric expressions compared exactly.

A difference of rational functions of ``sin``, ``cos``, ``tan``, ``sec`` of some angles is
zero identically if and only if it is zero after the half-angle (Weierstrass) substitution
``cos a = (1 - t**2)/(1 + t**2)``, ``sin a = 2 t/(1 + t**2)``, which turns it into a rational
function of the ``t``; ``sympy.cancel`` decides that exactly.  No ``simplify`` anywhere.
"""
import random

import sympy as sp


def weierstrass(expr):
    """Replace every sin, cos, tan, sec of a symbol by its half-angle rational form.

    Parameters
    ----------
    expr : sympy.Expr

    Returns
    -------
    sympy.Expr
        A rational function of new symbols ``t_<angle>``.
    """
    expr = sp.sympify(expr)
    subs = {}
    for fn in expr.atoms(sp.sin, sp.cos, sp.tan, sp.sec, sp.csc, sp.cot):
        a = fn.args[0]
        if not a.is_Symbol:
            raise ValueError(f"argument {a} of {fn} is not a single symbol")
        t = sp.Symbol(f"t_{a.name}", real=True)
        c, s = (1 - t**2) / (1 + t**2), 2 * t / (1 + t**2)
        subs[fn] = {sp.sin: s, sp.cos: c, sp.tan: s / c, sp.sec: 1 / c,
                    sp.csc: 1 / s, sp.cot: c / s}[fn.func]
    return expr.xreplace(subs)


def is_zero(expr):
    """True if ``expr`` vanishes identically (decided exactly, see module docstring).

    Parameters
    ----------
    expr : sympy.Expr
        Rational in its symbols and in sin/cos/tan/sec of single symbols.

    Returns
    -------
    bool
    """
    num, _ = sp.fraction(sp.cancel(sp.together(weierstrass(expr))))
    return sp.expand(num) == 0


def equal(a, b):
    """True if ``a - b`` vanishes identically; ``a``, ``b`` may be matrices or tuples, which
    are equal only if they have the same shape and every entry is equal (a matrix is never
    equal to a scalar)."""
    sequences = [isinstance(x, (tuple, list)) or isinstance(x, sp.MatrixBase) for x in (a, b)]
    if any(sequences):
        if not all(sequences):
            return False
        a, b = sp.Matrix(a), sp.Matrix(b)
        if a.shape != b.shape:
            return False
        return all(is_zero(u - v) for u, v in zip(a, b))
    return is_zero(a - b)


def sample_point(symbols, seed=1954):
    """Exact rational values for ``symbols``, away from singular places.

    Angles and the small ratios get values of a few hundredths, everything else values of
    order one, each with a different denominator so that no accidental cancellation occurs.

    Parameters
    ----------
    symbols : iterable of sympy.Symbol
    seed : int

    Returns
    -------
    dict
        symbol -> sympy.Rational
    """
    rng = random.Random(seed)
    small = {"omega", "phi", "kappa", "by/bx", "bz/bx", "Phi", "Omega"}
    values = {}
    for s in sorted(set(symbols), key=lambda s: s.name):
        q = rng.randint(97, 211)
        if s.name.rstrip("'") in small:
            values[s] = sp.Rational(rng.choice([-1, 1]) * rng.randint(2, 9), 100 + q)
        else:
            values[s] = sp.Rational(rng.randint(q // 3, 3 * q), q)
    return values


def counterexample(a, b, seed=1954):
    """A point where ``a`` and ``b`` differ, with both values (exact rationals).

    Parameters
    ----------
    a, b : sympy.Expr
    seed : int

    Returns
    -------
    dict or None
        ``{"at": {name: value}, "printed": float, "derived": float}``; None if they agree at
        ten sample points (which proves nothing: use :func:`is_zero` for that).
    """
    syms = sp.sympify(a).free_symbols | sp.sympify(b).free_symbols
    for i in range(10):
        at = sample_point(syms, seed + i)
        va, vb = sp.sympify(a).subs(at), sp.sympify(b).subs(at)
        diff = sp.N(va - vb, 30)
        if diff != 0 and abs(diff) > 1e-25:
            return {"at": {s.name: str(v) for s, v in at.items()},
                    "printed": float(sp.N(va, 17)), "derived": float(sp.N(vb, 17))}
    return None


def _truncated(expr, t, n):
    """Coefficients ``[c0, ..., cn]`` of ``expr`` as a power series in ``t`` (truncated)."""
    if not expr.has(t):
        return [expr] + [sp.S.Zero] * n
    if expr == t:
        return [sp.S.Zero, sp.S.One] + [sp.S.Zero] * (n - 1)
    if expr.is_Add:
        parts = [_truncated(a, t, n) for a in expr.args]
        return [sp.Add(*c) for c in zip(*parts)]
    if expr.is_Mul:
        out = [sp.S.One] + [sp.S.Zero] * n
        for a in expr.args:
            out = _mul(out, _truncated(a, t, n), n)
        return out
    if expr.is_Pow and expr.exp.is_Integer:
        base = _truncated(expr.base, t, n)
        e = int(expr.exp)
        if e < 0:
            base, e = _reciprocal(base, n), -e
        out = [sp.S.One] + [sp.S.Zero] * n
        for _ in range(e):
            out = _mul(out, base, n)
        return out
    if isinstance(expr, (sp.sin, sp.cos, sp.tan, sp.sec, sp.asin, sp.atan)):
        arg = _truncated(expr.args[0], t, n)
        if arg[0] != 0:
            raise ValueError(f"{expr}: argument does not vanish at t = 0")
        u = sp.Dummy("u")
        ser = sp.series(expr.func(u), u, 0, n + 1).removeO()
        out = [sp.S.Zero] * (n + 1)
        power = [sp.S.One] + [sp.S.Zero] * n
        for j in range(n + 1):
            cj = ser.coeff(u, j)
            out = [o + cj * q for o, q in zip(out, power)]
            power = _mul(power, arg, n)
        return out
    raise ValueError(f"cannot expand {expr.func} in a series")


def _mul(a, b, n):
    return [sp.Add(*[a[i] * b[m - i] for i in range(m + 1)]) for m in range(n + 1)]


def _reciprocal(a, n):
    c0 = a[0]
    if c0 == 0:
        raise ValueError("pole at t = 0")
    r = [sp.S.Zero] + [-ai / c0 for ai in a[1:]]
    out = [sp.S.One] + [sp.S.Zero] * n
    power = list(out)
    for _ in range(n):
        power = _mul(power, r, n)
        out = [o + q for o, q in zip(out, power)]
    return [o / c0 for o in out]


def taylor(expr, variables, order):
    """Homogeneous Taylor terms of ``expr`` in ``variables`` about zero, degree 0..order.

    Every variable is scaled by one parameter ``t``; the expression is expanded as a power
    series in ``t`` by truncated series arithmetic (exact, node by node of the expression
    tree; much faster than ``sympy.series`` on nested quotients).  The coefficient of
    ``t**n`` is the homogeneous part of degree ``n``.

    Parameters
    ----------
    expr : sympy.Expr
        Built from +, *, integer powers and sin, cos, tan, sec, asin, atan.
    variables : sequence of sympy.Symbol
    order : int

    Returns
    -------
    list of sympy.Expr
        ``[degree 0, degree 1, ..., degree order]``, each expanded.
    """
    t = sp.Dummy("t")
    scaled = sp.sympify(expr).xreplace({v: t * v for v in variables})
    coeffs = _truncated(scaled, t, order)
    return [sp.expand(sp.cancel(c)) for c in coeffs]


def series_check(expr, variables, order, terms, samples=3, seed=7):
    """Supplementary numeric check that ``terms`` are the Taylor terms of ``expr``.

    At a random point the variables are scaled by ``h`` and ``h/2``; the remainder
    ``expr - sum(terms)`` must fall by about ``2**(order + 1)``.

    Returns
    -------
    bool
    """
    import mpmath

    rng = random.Random(seed)
    total = sp.Add(*terms)
    others = sorted((sp.sympify(expr).free_symbols | total.free_symbols) - set(variables),
                    key=lambda s: s.name)
    args = list(variables) + others
    remainder = sp.lambdify(args, sp.sympify(expr) - total, "mpmath")
    with mpmath.workdps(40):
        for _ in range(samples):
            at = sample_point(others, rng.randint(0, 10**6))
            direction = [mpmath.mpf(rng.randint(-9, 9) or 1) / 10 for _ in variables]
            rest = [mpmath.mpf(at[s].p) / at[s].q for s in others]
            rem = [abs(remainder(*[h * c for c in direction], *rest))
                   for h in (mpmath.mpf(1) / 1000, mpmath.mpf(1) / 2000)]
            if rem[1] == 0:
                continue
            ratio = rem[0] / rem[1]
            if not 2 ** (order + 1) * 0.8 < ratio < 2 ** (order + 1) * 1.25:
                return False
    return True
