"""Jerie's elements in the textbook convention (Wolf & DeWitt) and in OpenCV's, derived.

Wolf & DeWitt, *Elements of Photogrammetry*: ``M_W = R3(kappa) R2(phi) R1(omega)`` with the
passive (coordinate) rotations :func:`R1`, :func:`R2`, :func:`R3`, image vector
``(x, y, -f)`` (camera looking down its -z axis), model Z up:
``x = -f q1/q3``, ``y = -f q2/q3``, ``q = M_W (P_W - C_W)``.

Jerie's camera frame ``c`` (:mod:`derivations.projection`) looks along +Z with the second axis
against the picture ordinate; W&D's is ``q = D c`` with ``D = diag(1, -1, -1)`` (same picture
coordinates), and the model frames are ``P_W = D P``.  Hence ``M_W = D M D``; entry by entry
``M_W[2,0] = -M[2,0] = sin phi``, ``M_W[2,1] = M[2,1] = cos phi sin omega``,
``M_W[1,0] = -M[1,0] = sin kappa cos phi``, which are W&D's ``sin phi_W``,
``-sin omega_W cos phi_W``, ``-sin kappa_W cos phi_W``: so
``omega_W = -omega``, ``phi_W = phi``, ``kappa_W = -kappa`` and ``C_W = (bx, -by, -bz)``.

OpenCV's camera frame (x right, y down, z forward) is Jerie's ``c``; the normalised image
point is ``(x/f, -y/f)``; ``R = M2 M1.T`` and ``t = M2 (C1 - C2)/|C1 - C2|``, i.e. with the
first picture at the origin unturned (a dependent pair) ``R = M``, ``t = -M b/|b|``.
"""
import sympy as sp

from .algebra import equal
from .projection import collinearity, point, project, rotation_matrix
from .symbols import bx, by, bz, f, kappa, omega, phi

D = sp.diag(1, -1, -1)


def R1(a):
    """(7) in W&D: rotation about x (passive): [[1,0,0],[0,c,s],[0,-s,c]]."""
    c, s = sp.cos(a), sp.sin(a)
    return sp.Matrix([[1, 0, 0], [0, c, s], [0, -s, c]])


def R2(a):
    """(7) in W&D: rotation about y (passive): [[c,0,-s],[0,1,0],[s,0,c]]."""
    c, s = sp.cos(a), sp.sin(a)
    return sp.Matrix([[c, 0, -s], [0, 1, 0], [s, 0, c]])


def R3(a):
    """(7) in W&D: rotation about z (passive): [[c,s,0],[-s,c,0],[0,0,1]]."""
    c, s = sp.cos(a), sp.sin(a)
    return sp.Matrix([[c, s, 0], [-s, c, 0], [0, 0, 1]])


def wolf_dewitt_matrix(w, a, k):
    """(7) in W&D: ``M_W = R3(kappa) R2(phi) R1(omega)``."""
    return R3(k) * R2(a) * R1(w)


def to_wolf_dewitt(w=omega, a=phi, k=kappa, base=(bx, by, bz)):
    """(7) in W&D's convention: Jerie's elements and base -> W&D's.

    Returns
    -------
    dict
        ``omega, phi, kappa`` (W&D) and ``C`` (the second centre in W&D's model frame).
    """
    return {"omega": -w, "phi": a, "kappa": -k, "C": D * sp.Matrix(base)}


def wolf_dewitt_projection(w, a, k, C):
    """(7) in W&D: the collinearity ``(x, y) = (-f q1/q3, -f q2/q3)``, ``q = M_W (D P - C)``."""
    q = wolf_dewitt_matrix(w, a, k) * (D * point() - sp.Matrix(C))
    return (-f * q[0] / q[2], -f * q[1] / q[2])


def wolf_dewitt_holds():
    """(7) in W&D: prove ``M_W(-omega, phi, -kappa) = D M D`` and equal picture coordinates.

    Returns
    -------
    bool
    """
    m = to_wolf_dewitt()
    same_matrix = equal(wolf_dewitt_matrix(m["omega"], m["phi"], m["kappa"]),
                        D * rotation_matrix() * D)
    same_picture = equal(wolf_dewitt_projection(m["omega"], m["phi"], m["kappa"], m["C"]),
                         collinearity())
    return same_matrix and same_picture


def to_opencv(w=omega, a=phi, k=kappa, base=(bx, by, bz)):
    """(7) in OpenCV: the second picture of a dependent pair -> OpenCV's ``R``, ``t`` (|t| = 1).

    Returns
    -------
    R : sympy.Matrix
    t : sympy.Matrix
    """
    M = rotation_matrix(w, a, k)
    t = -M * sp.Matrix(base)
    return M, t / sp.sqrt(sum(c**2 for c in base))


def normalised(xp, yp):
    """(1) in OpenCV: the normalised image point of Jerie's picture point, ``(x/f, -y/f, 1)``."""
    return sp.Matrix([xp / f, -yp / f, 1])


def opencv_holds():
    """(7) in OpenCV: prove the mapping for a model point seen in both pictures of a dependent pair.

    With ``t_b = -M b`` (``t = t_b/|b|``, and ``|M b| = |b|`` as M is a rotation) checks
    that ``X2 = R X1 + t_b`` reproduces (7) in normalised coordinates, and the epipolar
    constraint ``x2.T [t]x R x1 = 0``.

    Returns
    -------
    bool
    """
    R = rotation_matrix()
    tb = -R * sp.Matrix([bx, by, bz])
    X1 = point()                                  # first picture: at the origin, unturned
    X2 = R * X1 + tb
    xs, ys = collinearity()
    n2 = normalised(xs, ys)
    same = equal((X2[0] / X2[2], X2[1] / X2[2]), (n2[0], n2[1]))
    xl, yl = project(X1)
    n1 = normalised(xl, yl)
    tx = sp.Matrix([[0, -tb[2], tb[1]], [tb[2], 0, -tb[0]], [-tb[1], tb[0], 0]])
    epipolar = equal((n2.T * tx * R * n1)[0], 0)
    norm = equal((tb.T * tb)[0], bx**2 + by**2 + bz**2)
    return same and epipolar and norm
