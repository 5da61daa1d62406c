"""Section 12: noise-free dependent pairs are recovered by every method where it applies."""

import numpy as np
import pytest

from jerie.approximate import flat_terrain, least_squares, mountain_terrain
from jerie.errors import GeometryError, InputError
from jerie import pair as pair_module
from jerie.pair import BAND, check_spread, line_band, orient_pair
from jerie.parallax import Elements, parallax, six_point_coefficients
from jerie.settings import Settings
from jerie.synthetic import synthetic_pair

CASES = [  # (method, relief, ideal positions)
    ("general", 0.0, False), ("general", 0.2, False), ("general", 0.2, True),
    ("mountain", 0.0, True), ("mountain", 0.2, True),
    ("flat", 0.0, True),
]


@pytest.mark.parametrize("method,relief,ideal", CASES)
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_noise_free_pair_is_recovered(method, relief, ideal, seed):
    pair = synthetic_pair(seed=seed, relief=relief, ideal=ideal,
                          extra_points=4 if method == "general" else 0)
    result = orient_pair(pair.x, pair.y, pair.x_star, pair.y_star, pair.f, roles=pair.roles,
                         settings=Settings(method=method, tolerance=1e-12))
    assert result.converged
    np.testing.assert_allclose(result.elements.stack(), pair.elements.stack(), rtol=0, atol=1e-10)
    assert np.abs(result.parallaxes).max() < 1e-10


def test_batch_equals_one_at_a_time():
    pairs = synthetic_pair(seed=7, relief=0.2, n_models=5)
    batch = orient_pair(pairs.x, pairs.y, pairs.x_star, pairs.y_star, pairs.f,
                        settings=Settings(tolerance=1e-10))
    for m in range(5):
        one = orient_pair(pairs.x[m], pairs.y[m], pairs.x_star[m], pairs.y_star[m], pairs.f,
                          settings=Settings(tolerance=1e-10))
        np.testing.assert_allclose(batch.elements.stack()[m], one.elements.stack(), rtol=0,
                                   atol=1e-13)
        assert batch.iterations[m] == one.iterations
    assert len(batch.history) == sum(batch.iterations + 1)


@pytest.mark.parametrize("method", ["general", "mountain"])
def test_a_batch_in_blocks_gives_what_the_whole_batch_gives(monkeypatch, method):
    """A batch of more than BLOCK models is oriented a block at a time: the elements,
    iterations, parallaxes, reduction and history of the whole batch at once, also when
    the blocks stop after different numbers of approximations and the batch has two
    leading axes."""
    pairs = synthetic_pair(seed=7, relief=0.2, n_models=12)
    arrays = [a.reshape(3, 4, -1) for a in (pairs.x, pairs.y, pairs.x_star, pairs.y_star)]
    settings = Settings(tolerance=1e-8, method=method)
    whole = orient_pair(*arrays, pairs.f, roles=pairs.roles, settings=settings)
    monkeypatch.setattr(pair_module, "BLOCK", 5)
    blocks = orient_pair(*arrays, pairs.f, roles=pairs.roles, settings=settings)
    last = whole.iterations.reshape(-1)
    assert len({last[:5].max(), last[5:10].max(), last[10:].max()}) > 1
    np.testing.assert_array_equal(blocks.iterations, whole.iterations)
    np.testing.assert_array_equal(blocks.converged, whole.converged)
    np.testing.assert_allclose(blocks.elements.stack(), whole.elements.stack(), rtol=0,
                               atol=1e-15)
    np.testing.assert_allclose(blocks.parallaxes, whole.parallaxes, rtol=0, atol=1e-12)
    np.testing.assert_allclose(blocks.reduction.x1, whole.reduction.x1, rtol=1e-15)
    assert blocks.elements.omega.shape == (3, 4)
    assert blocks.history.shape == whole.history.shape
    for mine, theirs in zip(blocks._max_parallax_history, whole._max_parallax_history,
                            strict=True):               # the last one decides `diverged`
        np.testing.assert_allclose(mine, theirs, rtol=0, atol=1e-12)
    for mine, theirs in zip(blocks._elements_history, whole._elements_history, strict=True):
        np.testing.assert_allclose(Elements(*mine).stack(), Elements(*theirs).stack(),
                                   rtol=0, atol=1e-15)
    np.testing.assert_allclose(blocks.history.to_numpy(), whole.history.to_numpy(),
                               rtol=0, atol=1e-12)


def test_history_and_stopping_rule():
    """A row per approximation; it stops once no parallax changes by more than the tolerance."""
    pair = synthetic_pair(seed=11, relief=0.1)
    result = orient_pair(pair.x, pair.y, pair.x_star, pair.y_star, pair.f,
                         settings=Settings(tolerance=1e-4))
    history = result.history
    assert list(history.columns) == ["iteration", "omega", "phi", "kappa", "by_bx", "bz_bx",
                                     "max_abs_p"]
    assert len(history) == result.iterations + 1
    assert (history.iloc[0][["omega", "phi", "kappa", "by_bx", "bz_bx"]] == 0).all()
    assert history["max_abs_p"].iloc[0] == pytest.approx(np.abs(pair.y_star - pair.y).max())
    # the last two approximations differ by at most the tolerance, the two before by more
    steps = orient_pair(pair.x, pair.y, pair.x_star, pair.y_star, pair.f,
                        settings=Settings(tolerance=1e-4, keep_steps=True)).steps
    change = [np.abs(b.parallaxes - a.parallaxes).max() for a, b in zip(steps, steps[1:])]
    assert change[-1] <= 1e-4 < change[-2]


def test_flat_method_fails_to_converge_slowly_on_steep_relief_but_reports_it():
    """Non-convergence is reported (converged False), never a silently wrong answer."""
    pair = synthetic_pair(seed=5, relief=0.3)
    result = orient_pair(pair.x, pair.y, pair.x_star, pair.y_star, pair.f, roles=pair.roles,
                         settings=Settings(method="flat", tolerance=1e-12, max_iterations=3))
    assert not result.converged
    assert result.iterations == 3


def test_first_approximation_is_exact_for_the_linear_model():
    """(15) and (18) invert (16) exactly; the general least squares inverts (14)."""
    rng = np.random.default_rng(0)
    f, d = 152.0, 80.0
    truth = Elements(*rng.uniform(-0.05, 0.05, 5))
    b_i = rng.uniform(70.0, 110.0, 6)
    p = six_point_coefficients(b_i, d, f) @ truth.stack()
    found, _ = mountain_terrain(p, b_i, d, f)
    np.testing.assert_allclose(found.stack(), truth.stack(), rtol=0, atol=1e-15)
    b = np.full(6, 90.0)
    p_flat = six_point_coefficients(b, d, f) @ truth.stack()
    found, _ = flat_terrain(p_flat, 90.0, d, f)
    np.testing.assert_allclose(found.stack(), truth.stack(), rtol=0, atol=1e-15)
    x, y = rng.uniform(-100, 100, (2, 9))
    b9 = rng.uniform(70, 110, 9)
    p9 = parallax(x, y, b9, f, truth)
    np.testing.assert_allclose(least_squares(x, y, b9, p9, f).stack(), truth.stack(),
                               rtol=0, atol=1e-14)


def test_degenerate_geometry_is_an_error():
    pair = synthetic_pair(seed=1)
    y_line = np.zeros_like(pair.y)                    # every point on the x-axis
    with pytest.raises(GeometryError):
        orient_pair(pair.x, y_line, pair.x_star, y_line, pair.f)
    with pytest.raises(InputError):
        orient_pair(pair.x, pair.y, pair.x_star, pair.y_star, pair.f,
                    settings=Settings(method="mountain"))


@pytest.mark.parametrize("picture", ["left", "right"])
def test_a_model_of_a_batch_on_a_line_is_named_as_such(picture, monkeypatch):
    """One model of a batch with its points on a straight line: the batch's GeometryError,
    also when the preceding picture's points are shared by every model (one row), whole or
    in blocks."""
    pairs = synthetic_pair(seed=7, relief=0.2, n_models=12, extra_points=2)
    x, y, y_star = pairs.x[0], pairs.y[0].copy(), pairs.y_star.copy()
    if picture == "left":
        y = 0.5 * x + 1.0
    else:
        y_star[3] = 0.5 * pairs.x_star[3] + 1.0
    for block in (pair_module.BLOCK, 5):
        monkeypatch.setattr(pair_module, "BLOCK", block)
        with pytest.raises(GeometryError, match="a model of the batch"):
            orient_pair(x, y, pairs.x_star, y_star, pairs.f)


def test_any_float64_arithmetic_runs_the_general_method():
    """The formulas ask the arithmetic what it can do, not which one it is: a Float64 of
    one's own runs the general method and keeps the readings for the precision."""
    from jerie import arith

    pair = synthetic_pair(seed=3, relief=0.2, extra_points=6, noise=0.002)
    default = orient_pair(pair.x, pair.y, pair.x_star, pair.y_star, pair.f)
    with arith.Float64():
        own = orient_pair(pair.x, pair.y, pair.x_star, pair.y_star, pair.f)
    np.testing.assert_array_equal(own.elements.stack(), default.elements.stack())
    assert float(own.precision.sigma0) == float(default.precision.sigma0)


def test_an_arithmetic_that_cannot_run_the_general_method_says_so():
    from jerie.hand.desk import DeskCalculator

    pair = synthetic_pair(seed=3, relief=0.2)
    with DeskCalculator(), pytest.raises(InputError, match="the desk arithmetic cannot run"):
        orient_pair(pair.x, pair.y, pair.x_star, pair.y_star, pair.f)


def test_line_band_is_measured_across_the_principal_axis():
    """line_band: the band about the principal axis of the points (the right singular
    vector of their centred coordinates with the smallest singular value), for points
    spread out, on a slanting line, on a vertical line and all at one place, one picture
    or both pictures of a batch at once; check_spread refuses a band below BAND of the
    extent in either picture and passes one above it."""
    rng = np.random.default_rng(11)
    u = rng.uniform(-90, 90, (3, 8))
    cases = [(u, rng.uniform(-90, 90, (3, 8))), (u, 0.4 * u + 3), (0 * u + 5, u),
             (0 * u, 0 * u), (u, 0.4 * u + rng.uniform(-0.5, 0.5, (3, 8)))]
    for a, b in cases:
        centred = np.stack([a - a.mean(axis=-1, keepdims=True),
                            b - b.mean(axis=-1, keepdims=True)], axis=-1)
        direction = np.linalg.svd(centred)[2][..., -1, :]
        expected = 2 * np.abs(np.einsum("...ij,...j->...i", centred, direction)).max(axis=-1)
        width, extent = line_band(a, b)
        np.testing.assert_allclose(width, expected, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(extent, 2 * np.linalg.norm(centred, axis=-1).max(axis=-1))
        both = line_band(np.stack([b, a]), np.stack([a, b]))[0]
        np.testing.assert_allclose(both[1], expected, rtol=1e-12, atol=1e-12)
    x, y = rng.uniform(-90, 90, (2, 8))
    line = 0.5 * x
    for band, refused in ((0.5 * BAND, True), (2 * BAND, False)):
        across = band * 150 * np.where(np.arange(8) % 2, 0.5, -0.5)   # extent about 150 mm
        x_star, y_star = x - 0.4 * across, line + across
        width, extent = line_band(x_star, y_star)
        assert (width < BAND * extent) == refused
        if refused:
            with pytest.raises(GeometryError, match="right picture"):
                check_spread(x, y, x_star, y_star)
        else:
            check_spread(x, y, x_star, y_star)
