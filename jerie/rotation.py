"""The rotation matrix of Jerie's elements, and the textbook convention of Wolf & DeWitt.

Jerie's chain (5)-(7) is a collinearity projection through one rotation matrix (proved in
``derivations``): with c = M (P - C),

    x = f c1/c3,  y = -f c2/c3,   M = Rz(kappa)^T Ry(phi) Rx(omega),

Rx, Ry, Rz the active rotations about the axes (below). Wolf & DeWitt, Elements of
Photogrammetry, write M_W = R3(kappa) R2(phi) R1(omega) with passive rotations, image vector
(x, y, -f) and model Z up. Jerie's frame (X, Y, Z depth) is Wolf's turned half a turn about
X, D = diag(1, -1, -1), so M_W = D M_J D, and since D Rx(a) D = Rx(a), D Ry(a) D = Ry(-a),
D Rz(a) D = Rz(-a), R1(a) = Rx(-a), R2(a) = Ry(-a), R3(a) = Rz(-a):

    omega_W = -omega,  phi_W = phi,  kappa_W = -kappa,  (bx, by, bz)_W = (bx, -by, -bz).

The left camera is fixed at zero in both, so a pair's elements map one to one.
"""

from __future__ import annotations

import numpy as np

from . import arith
from .parallax import Elements


def _stack(rows):
    return np.stack([np.stack(r, axis=-1) for r in rows], axis=-2)


def rx(a):
    """Active rotation about the x-axis, [[1,0,0],[0,c,-s],[0,s,c]] (batched)."""
    c, s = arith.cos(a), arith.sin(a)
    one, zero = np.ones_like(c), np.zeros_like(c)
    return _stack([[one, zero, zero], [zero, c, -s], [zero, s, c]])


def ry(a):
    """Active rotation about the y-axis, [[c,0,s],[0,1,0],[-s,0,c]] (batched)."""
    c, s = arith.cos(a), arith.sin(a)
    one, zero = np.ones_like(c), np.zeros_like(c)
    return _stack([[c, zero, s], [zero, one, zero], [-s, zero, c]])


def rz(a):
    """Active rotation about the z-axis, [[c,-s,0],[s,c,0],[0,0,1]] (batched)."""
    c, s = arith.cos(a), arith.sin(a)
    one, zero = np.ones_like(c), np.zeros_like(c)
    return _stack([[c, -s, zero], [s, c, zero], [zero, zero, one]])


def rotation_matrix(omega, phi, kappa):
    """(5)-(7) as one matrix: M = Rz(kappa)^T Ry(phi) Rx(omega), object to camera."""
    return np.swapaxes(rz(kappa), -1, -2) @ ry(phi) @ rx(omega)


def angles(M):
    """Jerie's omega, phi, kappa of a rotation matrix M = Rz(kappa)^T Ry(phi) Rx(omega).

    The third row of M is (-sin phi, cos phi sin omega, cos phi cos omega); the first
    column is cos phi (cos kappa, -sin kappa, .).
    """
    M = np.asarray(M)
    phi = arith.arcsin(np.clip(-M[..., 2, 0], -1, 1))
    omega = arith.arctan2(M[..., 2, 1], M[..., 2, 2])
    kappa = arith.arctan2(-M[..., 1, 0], M[..., 0, 0])
    return omega, phi, kappa


def collinearity(P, C, M, f):
    """Picture coordinates of object points P (..., 3) for a camera at C with matrix M.

    x = f c1/c3, y = -f c2/c3 with c = M (P - C): the same as (2)-(7).
    """
    c = np.einsum("...ij,...j->...i", M, np.asarray(P, dtype=float) - np.asarray(C, dtype=float))
    return f * c[..., 0] / c[..., 2], -f * c[..., 1] / c[..., 2]


def wolf_matrix(omega, phi, kappa):
    """Wolf & DeWitt's M = R3(kappa) R2(phi) R1(omega), with their passive rotations."""
    return rz(-kappa) @ ry(-phi) @ rx(-omega)


FLIP = np.diag([1.0, -1.0, -1.0])
"""D: Jerie's frame (Z depth, y = -f Y/Z) from Wolf's (Z up, image vector (x, y, -f))."""


def to_wolf(elements: Elements) -> Elements:
    """A pair's elements in Wolf & DeWitt's convention (left camera fixed at zero)."""
    e = elements
    return Elements(-np.asarray(e.omega), np.asarray(e.phi), -np.asarray(e.kappa),
                    -np.asarray(e.by_bx), -np.asarray(e.bz_bx))


def from_wolf(elements: Elements) -> Elements:
    """Inverse of :func:`to_wolf` (the map is its own inverse)."""
    return to_wolf(elements)
