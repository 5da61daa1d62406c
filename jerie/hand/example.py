"""The built-in worked example: a three-photograph strip over mountainous terrain, and its
first model as a dependent pair.

``python -m jerie sheet`` prints the strip's computing forms in desk-calculator arithmetic
(:func:`worked_example`) beside the float64 run. Both are synthetic (seed :data:`SEED`,
f = :data:`F` mm), 20 % relief, the points of section 4 at their ideal positions and three
further points per model, the readings rounded to 0.001 mm as a stereocomparator gives them.
"""

from __future__ import annotations

import numpy as np

from .desk import DeskCalculator
from ..synthetic import SyntheticPair, synthetic_pair

SEED = 1955
"""The seed of the synthetic pair and strip."""
F = 152.0
"""The principal distance of the worked example (mm)."""


def worked_pair() -> SyntheticPair:
    """The example's pair, readings rounded to 0.001 mm."""
    pair = synthetic_pair(seed=SEED, relief=0.2, extra_points=3, f=F)
    for name in ("x", "y", "x_star", "y_star"):
        setattr(pair, name, np.round(getattr(pair, name), 3))
    return pair


def worked_strip():
    """The built-in worked example: a three-photograph strip over mountainous terrain.

    A synthetic strip (:func:`jerie.synthetic_strip.synthetic_strip`, seed :data:`SEED`):
    three photographs at 60 % overlap, f = 152 mm, flying height 1500 m, relief 20 % of
    the flying height, the points of section 4 on every principal vertical and three
    further points per model; readings rounded to 0.001 mm as the stereocomparator gives
    them; the six points of the first model as control, their ground coordinates rounded
    to 1 mm. Returns (SyntheticStrip, observations, control).
    """
    from ..synthetic_strip import synthetic_strip

    truth = synthetic_strip(n_photos=3, seed=SEED, relief=0.2, extra_points=3, f=F)
    observations = truth.observations.copy()
    observations["x"] = observations["x"].round(3) + 0.0
    observations["y"] = observations["y"].round(3) + 0.0
    control = truth.control_frame()
    for c in ("X", "Y", "Z"):
        control[c] = control[c].round(3)
    return truth, observations, control


def worked_example(arithmetic=None, method="mountain", tolerance=None, max_iterations=50):
    """The worked example's forms (:func:`worked_strip`, a :class:`jerie.hand.forms.Computation`)
    in ``arithmetic`` (default: the desk calculator with its default settings)."""
    from .forms import strip_forms

    _, observations, control = worked_strip()
    arithmetic = DeskCalculator() if arithmetic is None else arithmetic
    return strip_forms(observations, F, control, method=method, arithmetic=arithmetic,
                       tolerance=tolerance, max_iterations=max_iterations)
