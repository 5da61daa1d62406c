"""Studies of the paper's claims, a modern cross-check, and accuracy along a strip.

One module per study, each a function vectorized over a batch of models (the batched
:func:`jerie.pair.orient_pair`), seeded, returning pandas DataFrames, with a plotting helper
for the notebook's figure. ``python -m jerie study NAME`` runs them (:mod:`jerie.commands.study`).

========================  =========================================================  =======
name                      claim or question                                          section
========================  =========================================================  =======
``convergence``           flat terrain (15) converges poorly at 5-10 % relief          7
``weighting``             the 1/b_i weighting of (17) has no measurable influence       7
``sixth-point``           a sixth point improves the accuracy, especially of omega      6
``small-rotations``       the first-order (21) against the exact model rotation         12
``crosscheck``            paper vs coplanarity least squares vs OpenCV                  --
``strip-accuracy``        error growth along a strip of 2 to 30 models                  11, 12
========================  =========================================================  =======
"""

STUDIES = ("convergence", "weighting", "sixth-point", "small-rotations", "crosscheck",
           "strip-accuracy")
"""The study names of the command line (module names with ``-`` for ``_``)."""


def module_name(study: str) -> str:
    """The module of :mod:`jerie.studies` that implements ``study`` (a name of STUDIES)."""
    return {"sixth-point": "sixth_point", "small-rotations": "small_rotations",
            "strip-accuracy": "strip_accuracy"}.get(study, study)
