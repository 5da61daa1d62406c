"""Property-based tests over the domain of tests/test_exactness.py: elements up to
0.1 rad (by/bx, bz/bx up to 0.1), relief up to 30 % of the flying height (depths within
+-15 %), points anywhere on a 230 mm format, aerial principal distances 88 to 305 mm.

* The forward chain (2)-(7) and the reductions (8)-(13) are each other's inverse.
* A noise-free pair is recovered: whenever the orientation accepts its result (converged,
  and the remaining y-parallaxes within the required tolerance of section 12,
  ``max_parallax``: here 1e-6 mm, as noise-free readings allow), the elements are the true
  ones; otherwise it says so (not accepted, or a GeometryError for points that do not
  determine the elements), and the command line exits with 3 (or 2). On a nearly
  degenerate geometry (five points on one line and two beside it) other elements can fit
  the readings as exactly: the assessment refuses that geometry as too imprecise
  (exit status 2), and the test requires it to.

Found by these tests (see :func:`test_known_false_fixed_point`): with exactly six points,
one reading more than the five unknowns, the successive approximation of section 12 can
settle on a false fixed point: the increments from (14) vanish although the remaining
y-parallaxes do not (some 0.01 to 0.6 mm on noise-free readings), and the elements are wrong
by 0.01 to 0.5 rad. Measured on random noise-free pairs in this domain: about 0.3 % of
six-point pairs for the general and the flat method, rarer for the mountain method; none in
10,000 pairs of seven to fourteen points. The paper's own test catches it: it repeats the
approximation "until the remaining ordinate differences (y-parallaxes) are within the
required tolerances", so such a result is not accepted (``jerie pair --max-parallax``, exit
status 3); and without any limit the rigorous solution of the same readings, started from
the approximation's elements, shows it (jerie.blunders: it leaves far smaller y-parallaxes;
exit status 3 by default). With five points (no redundant reading) the relative orientation has several
exact solutions, and converging on another one is not a fault of the method.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, event, example, given, settings
from hypothesis import strategies as st

from jerie.errors import GeometryError
from jerie.pair import orient_pair
from jerie.parallax import Elements
from jerie.points import ON_NEW_PICTURE, ROLE_SIGN
from jerie.projection import project, rotate_kappa, rotate_omega, rotate_phi
from jerie.reduction import reduce, reduce_rotations
from jerie.rigorous import orient_coplanarity
from jerie.rotation import rotation_matrix
from jerie.settings import Settings
from jerie.synthetic import point_at_depth, synthetic_pair

from domain import (FLYING_HEIGHT, HALF_FORMAT, angle, coordinate, depth_factor, focal,
                    ratio)
from conftest import examples



# --- the round trip -----------------------------------------------------------------------

@settings(max_examples=examples(300), deadline=None)
@given(coordinate, coordinate, depth_factor, angle, angle, angle, ratio, ratio, focal)
def test_reduction_undoes_the_forward_chain(x, y, relief, omega, phi, kappa, by_bx, bz_bx, f):
    Z = FLYING_HEIGHT * (1 + relief)
    X, Y = x * Z / f, -y * Z / f                   # (1): the point in the preceding picture
    bx = 0.4 * 230.0 * FLYING_HEIGHT / f
    seen = project(X, Y, Z, bx, by_bx * bx, bz_bx * bx, omega, phi, kappa, f)
    back = reduce(seen.x_star, seen.y_star, np.float64(x), omega, phi, kappa, by_bx, bz_bx, f)
    scale = 1e-12 * f
    assert abs(back.x1 - seen.x1) < scale           # (12) gives back (2)
    assert abs(back.y1 - y) < scale                 # (13): y(1) = y, no y-parallax
    for name in ("x3", "y3", "x4", "y4", "x5", "y5"):
        assert abs(getattr(back, name) - getattr(seen, name)) < scale, name


@settings(max_examples=examples(300), deadline=None)
@given(coordinate, coordinate, angle, angle, angle, focal)
def test_rotations_forward_of_their_reduction(x_star, y_star, omega, phi, kappa, f):
    x5, y5, x4, y4, x3, y3 = reduce_rotations(np.float64(x_star), np.float64(y_star), omega,
                                              phi, kappa, f)
    again = rotate_kappa(*rotate_phi(*rotate_omega(x3, y3, omega, f), phi, f), kappa)
    assert abs(again[0] - x_star) < 1e-12 * f and abs(again[1] - y_star) < 1e-12 * f


# --- a noise-free pair is recovered, or the failure is reported ---------------------------

@st.composite
def noise_free_pairs(draw, six_points=False):
    """A noise-free dependent pair in the domain: the new camera displaced by (bx, by, bz),
    turned by omega, phi, kappa; points anywhere on the format of the preceding picture
    that also fall on the format of the new one, at least 1 mm apart (a point measured
    twice is one point). With ``six_points`` the first six are the points of section 4 at
    their ideal positions (d = 40 to 80 mm)."""
    f = draw(focal)
    elements = Elements(draw(angle), draw(angle), draw(angle), draw(ratio), draw(ratio))
    bx = 0.4 * 230.0 * FLYING_HEIGHT / f
    C = np.array([bx, elements.by_bx * bx, elements.bz_bx * bx])
    M = rotation_matrix(elements.omega, elements.phi, elements.kappa)
    n = draw(st.integers(6 if six_points else 7, 14))
    points = np.array(draw(st.lists(st.tuples(coordinate, coordinate, depth_factor),
                                    min_size=n, max_size=n,
                                    unique_by=lambda p: (round(p[0]), round(p[1])))))
    px, py = points[:, 0], points[:, 1]
    Z = FLYING_HEIGHT * (1 + points[:, 2])
    X, Y = px * Z / f, -py * Z / f                  # on the rays of the preceding picture
    if six_points:
        d = draw(st.floats(40.0, 80.0))
        px[:6], py[:6] = 0.0, ROLE_SIGN * d
        X[:6], Y[:6] = 0.0, -py[:6] * Z[:6] / f
        Xn, Yn, _ = point_at_depth(px[:6], py[:6], Z[:6], C, M, f)    # points 2, 4, 6
        X[:6] = np.where(ON_NEW_PICTURE, Xn, X[:6])
        Y[:6] = np.where(ON_NEW_PICTURE, Yn, Y[:6])
    x, y = f * X / Z, -f * Y / Z
    seen = project(X, Y, Z, C[0], C[1], C[2], *elements[:3], f)
    inside = (np.abs(x) <= HALF_FORMAT) & (np.abs(y) <= HALF_FORMAT)
    inside &= (np.abs(seen.x_star) <= HALF_FORMAT) & (np.abs(seen.y_star) <= HALF_FORMAT)
    if six_points:
        assume(inside[:6].all())
    assume(inside.sum() >= (6 if six_points else 7))
    keep = inside if not six_points else np.r_[np.ones(6, bool), inside[6:]]
    return f, elements, x[keep], y[keep], seen.x_star[keep], seen.y_star[keep]


REQUIRED_MM = 1e-6
"""The required tolerance of the remaining y-parallaxes (section 12) for noise-free readings."""


def assert_recovered_or_reported(result, elements, tolerance):
    """Not accepted (reported: exit status 3 on the command line), or the true elements
    with remaining y-parallaxes at the tolerance, or other elements that fit the readings
    as well on a geometry the assessment refuses (weak, or too imprecise for the reading
    accuracy: exit status 2)."""
    if not bool(result.converged):
        return "not converged"
    if not bool(result.accepted):
        return "settled with remaining y-parallaxes above the required tolerance"
    assert np.abs(result.parallaxes).max() <= REQUIRED_MM
    found, true = np.asarray(result.elements.stack()), np.asarray(elements.stack())
    if np.allclose(found, true, rtol=0, atol=1e-7):
        return "recovered"
    assessment = result.assess()
    assert bool(assessment.weak_geometry | assessment.imprecise), (found, true)
    return "another exact solution, on a geometry the assessment refuses"


NEARLY_ON_A_LINE = (96.0, Elements(0.0, 0.0, 0.0, 0.0, -0.09375),
                    np.array([0.0, 0.0, 1.0, 2.0, 3.0, 4.0, -1.0]),
                    np.array([0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]),
                    np.array([-75.72990354, -75.72990354, -83.49820789, -82.58064516,
                              -81.66308244, -80.74551971, -85.33333333]),
                    np.array([0.0, 0.92604502, 0.0, 0.0, 0.0, 0.0, 0.91756272]))
"""Found by Hypothesis: five of seven points on one line; other elements (phi 0.0173,
bz/bx -0.0746) leave y-parallaxes of 6e-10 mm, and the assessment calls it imprecise."""


@settings(max_examples=examples(150), deadline=None)
@given(noise_free_pairs())
@example(NEARLY_ON_A_LINE)
def test_general_method_recovers_a_noise_free_pair(case):
    f, elements, x, y, x_star, y_star = case
    try:
        result = orient_pair(x, y, x_star, y_star, f,
                             settings=Settings(tolerance=1e-10, max_iterations=100,
                                               max_parallax=REQUIRED_MM))
    except GeometryError:
        event("GeometryError")                # reported: the points do not determine it
        return
    event(assert_recovered_or_reported(result, elements, 1e-10))


@settings(max_examples=examples(100), deadline=None)
@given(noise_free_pairs(six_points=True), st.sampled_from(["mountain", "flat"]))
def test_six_point_methods_recover_a_noise_free_pair(case, method):
    f, elements, x, y, x_star, y_star = case
    result = orient_pair(x, y, x_star, y_star, f, roles=np.arange(6),
                         settings=Settings(method=method, tolerance=1e-10, max_iterations=100,
                                           max_parallax=REQUIRED_MM))
    event(f"{method}: {assert_recovered_or_reported(result, elements, 1e-10)}")


FALSE_FIXED_POINT = dict(seed=8207, relief=0.2914847695245885, f=286.4198005192965,
                         max_angle=0.1, max_base_ratio=0.1)
"""A noise-free pair of the paper's six points at their ideal positions (d = 80 mm), 29 %
relief, f = 286 mm, inside the domain, on which the general and the mountain method both
settle on a false fixed point (remaining y-parallaxes 0.016-0.017 mm, elements wrong by
0.03-0.04 rad); the rigorous coplanarity solution from zero finds the truth."""


@pytest.mark.parametrize("method", ["general", "mountain"])
def test_known_false_fixed_point(method):
    """The approximation settles (converged) on wrong elements, and the required tolerance
    of the remaining y-parallaxes refuses the result: it is reported, not returned as right."""
    pair = synthetic_pair(**FALSE_FIXED_POINT)
    assert np.abs(np.r_[pair.x, pair.y, pair.x_star, pair.y_star]).max() <= HALF_FORMAT
    result = orient_pair(pair.x, pair.y, pair.x_star, pair.y_star, pair.f, roles=pair.roles,
                         settings=Settings(method=method, tolerance=1e-10, max_iterations=100,
                                           max_parallax=REQUIRED_MM))
    assert bool(result.converged)
    assert np.abs(result.elements.stack() - pair.elements.stack()).max() > 1e-3   # wrong
    assert not bool(result.accepted)                                               # refused


def test_known_false_fixed_point_exits_3(tmp_path):
    """Through the command line, with its defaults (no --max-parallax, no --sigma: the
    rigorous solution started from the approximation's elements shows the false fixed
    point) and with a strict absolute limit: exit status 3, one line, nothing on stdout;
    with --accept-blunders a warning and the result."""
    from conftest import run_jerie

    pair = synthetic_pair(**FALSE_FIXED_POINT)
    path = tmp_path / "false.csv"
    pair.write_csv(path, decimals=12)
    for extra in ((), ("--max-parallax", "0.001"), ("--method", "mountain")):
        done = run_jerie("pair", path, "--focal", pair.f, "--tolerance", "1e-10",
                         "--max-iterations", "100", *extra)
        assert done.returncode == 3, done.stderr
        assert done.stdout == "" and len(done.stderr.splitlines()) == 1
        assert done.stderr.startswith(f"jerie: {path}: the approximation settled on a false "
                                      f"fixed point")
    done = run_jerie("pair", path, "--focal", pair.f, "--tolerance", "1e-10",
                     "--max-iterations", "100", "--accept-blunders")
    assert done.returncode == 0 and "Elements:" in done.stdout
    assert done.stderr.startswith(f"jerie: warning: {path}: the approximation settled on a "
                                  f"false fixed point")


def test_the_false_fixed_point_is_not_a_solution():
    """The rigorous coplanarity solution from zero recovers the pair above: the false fixed
    point belongs to the approximation, not to the readings."""
    pair = synthetic_pair(**FALSE_FIXED_POINT)
    found, _ = orient_coplanarity(pair.x, pair.y, pair.x_star, pair.y_star, pair.f)
    np.testing.assert_allclose(np.asarray(found), pair.elements.stack(), atol=1e-9)
    general = orient_pair(pair.x, pair.y, pair.x_star, pair.y_star, pair.f,
                          settings=Settings(tolerance=1e-10, max_iterations=100))
    assert bool(general.converged) and 1e-3 < np.abs(general.parallaxes).max() < 0.1


@settings(max_examples=examples(150), deadline=None)
@given(noise_free_pairs(six_points=True), st.sampled_from(["general", "mountain", "flat"]))
def test_without_a_limit_the_tests_refuse_what_is_not_recovered(case, method):
    """No max_parallax, no sigma: a converged result that passes the tests of
    :meth:`jerie.pair.PairResult.assess` (the false fixed point by the rigorous solution,
    the geometry, the residuals) has the true elements; one refused as a false fixed point
    has wrong elements, and the rigorous solution the true ones."""
    f, elements, x, y, x_star, y_star = case
    try:
        result = orient_pair(x, y, x_star, y_star, f, roles=np.arange(6),
                             settings=Settings(method=method, tolerance=1e-10,
                                               max_iterations=100))
    except GeometryError:
        event("GeometryError")
        return
    if not bool(result.converged):
        event("not converged")
        return
    assessment = result.assess(Settings())
    if bool(assessment.failed):
        event(f"{method}: refused ({assessment.reason()})")
        if assessment.reason() == "false fixed point":       # and rightly: wrong elements
            wrong = np.abs(result.elements.stack() - elements.stack()).max()
            assert wrong > 1e-6
            np.testing.assert_allclose(assessment.rigorous_elements.stack(),
                                       elements.stack(), rtol=0, atol=1e-6)
        return
    np.testing.assert_allclose(np.asarray(result.elements.stack()),
                               np.asarray(elements.stack()), rtol=0, atol=1e-7)
    event(f"{method}: recovered")
