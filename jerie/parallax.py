"""Section 3: the parallax equation (14) and, at the six points of section 4, (16).

p = y* - y = x* kappa + x* y*/f phi + f (1 + y*^2/f^2) omega
             + y* (x - x*)/f bz/bx + (x - x*) by/bx                              (14)

the first-order series of the exact reductions (8), (9), (10), (13) in the five unknowns.
In the later approximations the reduced x(1), y(1) take the place of x*, y* and
b = x - x(1) the place of x - x* (section 7), so that (14) gives the increments of the
elements from the remaining y-parallaxes y(1) - y.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

ELEMENTS = ("omega", "phi", "kappa", "by_bx", "bz_bx")
"""The five unknowns of a dependent pair, in the order used for arrays of elements."""


class Elements(NamedTuple):
    """The elements of relative orientation of the new picture of a dependent pair.

    Angles in radians (Jerie's convention unless said otherwise); by_bx, bz_bx the ratios
    of the base components. Each field is an array over the batch of models (or a scalar).
    """

    omega: object
    phi: object
    kappa: object
    by_bx: object
    bz_bx: object

    def __add__(self, other):
        return Elements(*(a + b for a, b in zip(self, other)))

    def stack(self):
        """The elements as one float array, shape batch + (5,), in :data:`ELEMENTS` order."""
        try:
            rows = np.array(self, dtype=float)
        except ValueError:                      # shapes differ: broadcast them first
            rows = np.array(np.broadcast_arrays(*(np.asarray(e, dtype=float) for e in self)))
        return rows if rows.ndim == 1 else np.ascontiguousarray(np.moveaxis(rows, 0, -1))

    @classmethod
    def from_array(cls, array):
        """Inverse of :meth:`stack`."""
        array = np.asarray(array)
        return cls(array[..., 0], array[..., 1], array[..., 2], array[..., 3], array[..., 4])

    @classmethod
    def zeros(cls, zero=0.0):
        """All five elements equal to ``zero`` (an array over the batch, or a scalar)."""
        return cls(zero, zero, zero, zero, zero)


class Coefficients(NamedTuple):
    """The five coefficients of (14) at given points, in the paper's order of terms."""

    kappa: object
    phi: object
    omega: object
    bz_bx: object
    by_bx: object

    def in_order(self):
        """The five coefficients in :data:`ELEMENTS` order (the paper's order of terms is
        the fields')."""
        return (self.omega, self.phi, self.kappa, self.by_bx, self.bz_bx)

    def matrix(self):
        """Design matrix, shape points.shape + (5,), columns in :data:`ELEMENTS` order."""
        return np.swapaxes(self.transposed(), -1, -2)

    def transposed(self):
        """The transposed design matrix, shape batch + (5, points) (for a batch a view of
        an array with the five rows along its first axis)."""
        rows = self.in_order()
        try:
            stacked = np.array(rows)
        except ValueError:                      # shapes differ: broadcast them first
            stacked = np.array(np.broadcast_arrays(*rows))
        return stacked if stacked.ndim == 2 else np.moveaxis(stacked, 0, -2)

    def rows(self):
        """The transposed design matrix with the points before the models: shape
        (5, points) + batch, a row per element in :data:`ELEMENTS` order. A sum over the
        points then runs along whole rows of models, which numpy does much faster for a
        batch than sums of six numbers each."""
        rows = self.in_order()
        shape = np.broadcast_shapes(*(np.shape(row) for row in rows))
        stacked = np.empty((5, shape[-1]) + shape[:-1])
        for k, row in enumerate(rows):
            stacked[k] = np.moveaxis(np.broadcast_to(row, shape), -1, 0)
        return stacked


def parallax_coefficients(x_star, y_star, b, f):
    """(14) the coefficients of kappa, phi, omega, bz/bx, by/bx at points (x*, y*).

    ``b`` is x - x* (x the corrected abscissa in the preceding picture); in the later
    approximations pass the reduced x(1), y(1) and b = x - x(1).
    """
    return Coefficients(
        kappa=x_star,                              # x* kappa
        phi=x_star * y_star / f,                   # x* y*/f phi
        omega=f * (1 + y_star**2 / f**2),          # f (1 + y*^2/f^2) omega
        bz_bx=y_star * b / f,                      # y* (x - x*)/f bz/bx
        by_bx=b,                                   # (x - x*) by/bx
    )


def parallax(x_star, y_star, b, f, elements):
    """(14) the y-parallax p = y* - y to first order in the elements."""
    c = parallax_coefficients(x_star, y_star, b, f)
    e = elements
    return (c.kappa * e.kappa + c.phi * e.phi + c.omega * e.omega
            + c.bz_bx * e.bz_bx + c.by_bx * e.by_bx)


def six_point_coefficients(b_i, d, f):
    """(16) the coefficients of (14) at the six points of section 4.

    Points 1, 3, 5 lie on the principal vertical of the preceding picture (x = 0, so
    x* = -b_i), points 2, 4, 6 on that of the new picture (x* = 0); points 1 and 2 at
    y* = 0, points 3 and 4 at y* = +d, points 5 and 6 at y* = -d. ``b_i`` has the six
    bases along its last axis, in the paper's numbering (index 0 is point 1).
    Returns the design matrix, shape b_i.shape + (5,), columns in :data:`ELEMENTS` order.
    """
    b_i = np.asarray(b_i)
    d = np.asarray(d)[..., None]
    x_star = np.array([-1.0, 0.0, -1.0, 0.0, -1.0, 0.0]) * b_i
    y_star = np.array([0.0, 0.0, 1.0, 1.0, -1.0, -1.0]) * d
    return parallax_coefficients(x_star, y_star, b_i, f).matrix()
