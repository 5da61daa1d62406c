"""(17), (18a)-(18e), each step of the mountainous-terrain approximation on its own."""

import numpy as np
import pytest

from jerie.approximate import (RCOND, check_geometry, flat_terrain_from_bases, least_squares,
                               mountain_terrain, normal_equations, omega_coefficients,
                               omega_from_both_halves, other_elements, six_point_least_squares,
                               weighted_quotients)
from jerie.errors import GeometryError
from jerie.parallax import Elements, parallax_coefficients, six_point_coefficients
from jerie.settings import Settings

F, D = 152.0, 80.0
TRUTH = Elements(0.021, -0.013, 0.034, 0.041, -0.017)


@pytest.fixture
def exact():
    """Parallaxes that obey (16) exactly at uneven bases (mountainous terrain)."""
    b_i = np.array([92.0, 80.0, 104.0, 71.0, 86.0, 110.0])
    return six_point_coefficients(b_i, D, F) @ TRUTH.stack(), b_i


def test_17_quotients(exact):
    p, b_i = exact
    k, K, q, a = weighted_quotients(p, b_i, D, F)
    assert k == D / F and K == 1 + (D / F) ** 2
    np.testing.assert_allclose(q, p / b_i, rtol=1e-15)
    np.testing.assert_allclose(a, F / b_i * np.array([1, 1, K, K, K, K]), rtol=1e-15)


def test_18b_each_half_gives_omega_and_18a_their_weighted_mean(exact):
    """(18b): with exact parallaxes omega_1 = omega_2 = omega; (18a) weights them u^2, v^2."""
    p, b_i = exact
    _, _, q, a = weighted_quotients(p, b_i, D, F)
    u, v = omega_coefficients(a)                                         # (18c)
    omega, omega_1, omega_2 = omega_from_both_halves(q, u, v)
    assert omega_1 == pytest.approx(TRUTH.omega, abs=1e-15)
    assert omega_2 == pytest.approx(TRUTH.omega, abs=1e-15)
    q_noisy = list(q)
    q_noisy[0] += 1e-3                                   # a closing error in the first half
    omega, omega_1, omega_2 = omega_from_both_halves(q_noisy, u, v)
    assert omega == pytest.approx((omega_1 * u**2 + omega_2 * v**2) / (u**2 + v**2), rel=1e-15)


def test_18c_u_and_v_are_the_omega_coefficients_of_the_two_halves(exact):
    """(18c): 2 v1 - v3 - v5 of (17) has omega coefficient u; 2 v2 - v4 - v6 has v."""
    p, b_i = exact
    k, K, q, a = weighted_quotients(p, b_i, D, F)
    u, v = omega_coefficients(a)
    A = six_point_coefficients(b_i, D, F) / b_i[:, None]                  # (17)
    assert (2 * A[0] - A[2] - A[4])[0] == pytest.approx(u, rel=1e-14)     # column 0: omega
    assert (2 * A[1] - A[3] - A[5])[0] == pytest.approx(v, rel=1e-14)
    # the printed u (b_2, b_6 for b_3, b_5) is not the coefficient
    printed = 2 * F / b_i[0] - K * F / b_i[1] - K * F / b_i[5]
    assert printed != pytest.approx(u, rel=1e-3)


def test_18d_18e_the_other_elements_after_omega(exact):
    """(18d) removes the omega part from P/b; (18e) then gives phi, kappa, by/bx, bz/bx."""
    p, b_i = exact
    k, K, q, a = weighted_quotients(p, b_i, D, F)
    elements, q_bar = other_elements(q, a, TRUTH.omega, k)
    without_omega = six_point_coefficients(b_i, D, F)[:, 1:] @ TRUTH.stack()[1:] / b_i
    np.testing.assert_allclose(q_bar, without_omega, atol=1e-15)          # (18d)
    np.testing.assert_allclose(elements.stack(), TRUTH.stack(), atol=1e-15)  # (18e)


def test_18_is_the_whole_chain_and_15_is_18_on_flat_terrain(exact):
    p, b_i = exact
    np.testing.assert_allclose(mountain_terrain(p, b_i, D, F)[0].stack(), TRUTH.stack(),
                               atol=1e-15)
    b = np.full(6, 92.0)
    p_flat = six_point_coefficients(b, D, F) @ TRUTH.stack()
    np.testing.assert_allclose(flat_terrain_from_bases(p_flat, b, D, F)[0].stack(),
                               mountain_terrain(p_flat, b, D, F)[0].stack(), atol=1e-15)


def test_18_is_least_squares_of_16_with_weights_one_over_b_squared():
    rng = np.random.default_rng(8)
    b_i = rng.uniform(60, 120, (30, 6))
    p = rng.normal(0, 0.05, (30, 6))
    np.testing.assert_allclose(mountain_terrain(p, b_i, D, F)[0].stack(),
                               six_point_least_squares(p, b_i, D, F, 1 / b_i**2)[0].stack(),
                               rtol=1e-10, atol=1e-15)


def test_a_model_that_runs_away_does_not_stop_the_batch():
    """Five noisy points of a normal-angle pair over relief (the sixth-point study's case
    "without 4"): model 493 of this batch runs away (elements of 1e20 after ten
    approximations) and its normal matrix becomes singular. Oriented alone it is reported
    not converged; in a batch it is too (a runaway's last steps depend on the rounding), and
    the other model keeps its own result."""
    from jerie.pair import orient_pair
    from jerie.synthetic import synthetic_pair

    pairs = synthetic_pair(seed=[0, 1], relief=0.2, n_models=600, noise=0.005, f=210.0,
                           photo_format=180.0, d=70.0)
    keep, models = [0, 1, 2, 4, 5], [0, 493]
    coordinates = [a[models][..., keep] for a in (pairs.x, pairs.y, pairs.x_star, pairs.y_star)]
    batch = orient_pair(*coordinates, pairs.f, settings=Settings(tolerance=1e-9))
    for i, m in enumerate(models):
        alone = orient_pair(*(a[i] for a in coordinates), pairs.f, settings=Settings(tolerance=1e-9))
        assert batch.converged[i] == alone.converged == (m == 0)
        if alone.converged:
            assert batch.iterations[i] == alone.iterations
            assert np.allclose(batch.elements.stack()[i], alone.elements.stack(), atol=1e-12)


def _scaled_normal(eigenvalues, rng):
    """A symmetric positive semi-definite 5 x 5 matrix with the given eigenvalues."""
    q, _ = np.linalg.qr(rng.normal(size=(5, 5)))
    return (q * eigenvalues) @ q.T


def test_check_geometry_of_a_batch_decides_as_the_eigenvalues_of_each_model():
    """For a batch the determinant decides where it can (check_geometry's bound); the
    verdict is the one the eigenvalue ratio of each model gives alone, at ratios on both
    sides of RCOND^2, also where the determinant leaves it open or, without the trace,
    would pass a model it must refuse."""
    rng = np.random.default_rng(7)
    well = [_scaled_normal(rng.uniform(0.2, 2.0, 5), rng) for _ in range(20)]
    open_but_good = _scaled_normal(np.array([1e-9, 1e-3, 1.0, 1.5, 2.0]), rng)    # ratio 5e-10
    bad = _scaled_normal(np.array([2e-10, 0.7, 0.8, 1.0, 2.5]), rng)               # ratio 8e-11
    assert np.linalg.det(open_but_good) < np.trace(open_but_good) ** 5 * RCOND**2
    assert np.linalg.det(bad) > RCOND**2              # a determinant test without the trace
    for matrix, fails in ((open_but_good, False), (bad, True)):
        for alone in (matrix, np.stack(well[:3] + [matrix] + well[3:])):
            if fails:
                with pytest.raises(GeometryError, match="do not determine the five elements"):
                    check_geometry(alone)
            else:
                check_geometry(alone)
    check_geometry(np.stack(well).reshape(4, 5, 5, 5))                # any leading axes


@pytest.mark.parametrize("n_models", [4, 9])
def test_weights_shared_by_a_batch_weight_each_model(n_models):
    """Weights of the points alone (one row) weight every model of a batch, as they weight
    the model alone (9 models of 9 points: the batch axis as long as the points')."""
    rng = np.random.default_rng(5)
    x_star, y_star = rng.uniform(-90, 90, (2, n_models, 9))
    b = rng.uniform(70, 95, (n_models, 9))
    p = rng.normal(scale=0.05, size=(n_models, 9))
    weights = rng.uniform(0.5, 2, 9)
    batch = least_squares(x_star, y_star, b, p, F, weights=weights).stack()
    for model in range(n_models):
        alone = least_squares(x_star[model], y_star[model], b[model], p[model], F,
                              weights=weights).stack()
        np.testing.assert_allclose(batch[model], alone, rtol=1e-12, atol=1e-15)


def test_normal_equations_are_scaled_to_a_unit_diagonal():
    """normal_equations: the scaled matrix has a unit diagonal, and its solution divided by
    the scale is the least-squares solution of (14), for a model alone and in a batch."""
    rng = np.random.default_rng(3)
    x_star, y_star = rng.uniform(-90, 90, (2, 4, 9))
    b = rng.uniform(70, 95, (4, 9))
    p = rng.normal(scale=0.05, size=(4, 9))
    normal, absolute, scale = normal_equations(x_star, y_star, b, p, F)
    np.testing.assert_allclose(np.diagonal(normal, axis1=-2, axis2=-1), 1.0, rtol=1e-15)
    solution = np.linalg.solve(normal, absolute)[..., 0] / scale
    A = parallax_coefficients(x_star, y_star, b, F).matrix()
    for model in range(4):
        expected = np.linalg.lstsq(A[model], p[model], rcond=None)[0]
        np.testing.assert_allclose(solution[model], expected, rtol=1e-9)
        alone = normal_equations(x_star[model], y_star[model], b[model], p[model], F)
        # a batch sums over the points along rows of models, a model alone by a matrix
        # product: the same sums in another order (entries at most 1 in magnitude)
        np.testing.assert_allclose(alone[0], normal[model], rtol=0, atol=1e-15)
        np.testing.assert_allclose(alone[1], absolute[model], rtol=1e-14)
    np.testing.assert_allclose(Elements.from_array(solution).stack(), solution, rtol=0)
    uneven = parallax_coefficients(x_star, y_star[0], b[:, :1], F)     # shapes broadcast
    rows = np.broadcast_arrays(*(uneven.omega, uneven.phi, uneven.kappa, uneven.by_bx,
                                 uneven.bz_bx))
    np.testing.assert_array_equal(uneven.transposed(), np.stack(rows, axis=-2))
    np.testing.assert_array_equal(np.moveaxis(uneven.rows(), (0, 1), (-2, -1)),
                                  uneven.transposed())
