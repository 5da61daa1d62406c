"""The walkthrough's figures: they draw, and the parallax patterns agree with (14)."""

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402

from classroom.figures import figure_1, parallax_patterns  # noqa: E402


def test_figure_1_draws_the_six_points():
    fig = figure_1()
    texts = {t.get_text() for ax in fig.axes for t in ax.texts}
    assert {"1", "2", "3", "4", "5", "6"} <= texts


def test_parallax_patterns_match_the_parallax_equation_to_first_order():
    """The exact chain's dy for a step s and (14)'s differ by O(s^2) (halving s quarters it)."""
    _, big = parallax_patterns(step=0.01)
    _, small = parallax_patterns(step=0.005)
    ratio = big["largest difference (mm)"] / small["largest difference (mm)"]
    linear = big["element"] != "by_bx"                 # by/bx enters (3) exactly linearly
    assert np.all((ratio[linear] > 3.5) & (ratio[linear] < 4.5))
    assert np.all(big.loc[~linear, "largest difference (mm)"] < 1e-12)


def test_parallax_patterns_draw_five_panels_and_a_key():
    fig, table = parallax_patterns()
    titled = [ax for ax in fig.axes if ax.get_title()]
    assert len(titled) == 5 and len(table) == 5
    assert any("arrow" in t.get_text() for ax in fig.axes for t in ax.texts)


def test_neglected_terms_figure():
    from classroom.symbolic import growth_with_size, parallax_over_picture
    from classroom.figures import neglected_terms

    fig = neglected_terms(parallax_over_picture(n=9), growth_with_size(sizes=(0.01, 0.02), n=9))
    by_title = {ax.get_title(): ax for ax in fig.axes}
    left = by_title["Neglected part over the overlap, elements 0.02"]
    right = by_title["Growth with the size of the elements"]
    assert right.get_xscale() == "log" and right.get_yscale() == "log"
    assert len(right.get_lines()) >= 3
    assert len(left.get_lines()) == 1             # the six points


def test_convergence_figure_has_a_line_per_method():
    from classroom.figures import convergence
    from jerie.synthetic import synthetic_pair
    from classroom.numeric import compare_methods

    pair = synthetic_pair(seed=1, relief=0.3, max_angle=0.02, max_base_ratio=0.02)
    results = compare_methods(pair)
    fig = convergence(results, tolerance=1e-4)
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert len(labels) == 2 and labels[0].startswith("flat") and labels[1].startswith("mountain")
    assert fig.axes[0].get_yscale() == "log"


def test_strip_plan_profile_draws_centres_and_points():
    from classroom.figures import strip_plan_profile
    from jerie.strip import form_strip
    from jerie.synthetic_strip import synthetic_strip

    truth = synthetic_strip(n_photos=3, seed=4, relief=0.2)
    strip = form_strip(truth.observations, truth.f, control=truth.control_frame())
    fig = strip_plan_profile(strip, truth)
    plan, profile = fig.axes
    names = {t.get_text() for t in plan.texts}
    assert set(strip.photo_names) <= names
    centres = plan.get_lines()[0]
    assert len(centres.get_xdata()) == 3
    assert len(profile.get_lines()) == 2          # centres and the true terrain


def test_three_photographs_show_both_models_points():
    from classroom.figures import three_photographs

    fig = three_photographs(photo_format=230.0, overlap=0.6, d=80.0)
    ax = fig.axes[0]
    numbers = [t.get_text() for t in ax.texts]
    assert sorted(numbers) == sorted([str(n) for n in range(1, 7)] * 2)   # two models
    assert [p.get_label() for p in ax.patches if p.get_label().startswith("photograph")] == [
        "photograph 1", "photograph 2", "photograph 3"]
    assert "60 % overlap" in ax.get_title()
    # the principal verticals at 0, b, 2b: the six points of a model on two of them
    points = [line for line in ax.get_lines() if line.get_marker() == "o"]
    xs = sorted({round(float(line.get_xdata()[0]), 6) for line in points})
    assert xs == [0.0, 92.0, 184.0]
    ys = sorted({round(float(line.get_ydata()[0]), 6) for line in points})
    assert ys == [-80.0, 0.0, 80.0]
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert legend[-1] == "triple overlap"
