"""The paper's symbols, one SymPy symbol each, named as Jerie names them.

Model and base: ``X, Y, Z`` (Z the depth, positive), ``bx, by, bz``; focal length ``f``.
Elements: ``omega, phi, kappa`` and the ratios ``by_bx, bz_bx`` (printed by/bx, bz/bx).
Picture coordinates: ``x_star, y_star`` (measured, x*, y*), ``x5, y5 ... x1, y1`` (the
stages x^(5) ... x^(1) of (8)-(13)), ``x, y`` (corrected coordinates of the previous picture).
Control points (section 4): ``b, d``; ``b1..b6`` and ``p1..p6`` (the same as P_i of (17)).
Model rotation (21): ``Phi, Omega``; abbreviations of (17): ``k = d/f``, ``K = 1 + k**2``.
"""
import sympy as sp

X, Y, Z = sp.symbols("X Y Z", real=True)
bx, by, bz = sp.symbols("bx by bz", real=True)
f = sp.Symbol("f", positive=True)

omega, phi, kappa = sp.symbols("omega phi kappa", real=True)
by_bx = sp.Symbol("by/bx", real=True)
bz_bx = sp.Symbol("bz/bx", real=True)
#: the five unknowns of relative orientation, in the order of (14)
UNKNOWNS = (kappa, phi, omega, bz_bx, by_bx)

x_star, y_star = sp.symbols("x^* y^*", real=True)
x5, y5 = sp.symbols("x^{(5)} y^{(5)}", real=True)
x4, y4 = sp.symbols("x^{(4)} y^{(4)}", real=True)
x3, y3 = sp.symbols("x^{(3)} y^{(3)}", real=True)
x2, y2 = sp.symbols("x^{(2)} y^{(2)}", real=True)
x1, y1 = sp.symbols("x^{(1)} y^{(1)}", real=True)
x, y = sp.symbols("x y", real=True)
p = sp.Symbol("p", real=True)

b, d = sp.symbols("b d", positive=True)
b1, b2, b3, b4, b5, b6 = B = sp.symbols("b_1:7", positive=True)
p1, p2, p3, p4, p5, p6 = PAR = sp.symbols("p_1:7", real=True)
k = sp.Symbol("k", positive=True)
K = sp.Symbol("K", positive=True)

Phi, Omega = sp.symbols("Phi Omega", real=True)
h0 = sp.Symbol("h_0", real=True)
dZ = sp.Symbol(r"\Delta Z", real=True)
P1, P2, P3, P4, P5, P6 = PP = sp.symbols("P_1:7", real=True)

#: how the paper's names are typeset: base components with subscripts (never "by", which
#: reads as a product), the ratios as fractions, and phi in the one glyph of the prose (\varphi)
_TEX_NAMES = {by_bx: r"\frac{b_y}{b_x}", bz_bx: r"\frac{b_z}{b_x}", bx: "b_x", by: "b_y",
              bz: "b_z", phi: r"\varphi"}


def tex(expr):
    """LaTeX of ``expr``: the ratios as fractions b_y/b_x, b_z/b_x, subscripts, \\varphi."""
    return sp.latex(expr, symbol_names=_TEX_NAMES)
