"""The classroom helpers: what the notebooks call to narrate the numeric module (:mod:`jerie`)
and the derivations (:mod:`derivations`).

They sit above both packages, which know nothing of them: :mod:`classroom.numeric` (tables
of the numeric module), :mod:`classroom.symbolic` (the derivations typeset for the page),
:mod:`classroom.figures` (the figures) and :mod:`classroom.display` (tables in HTML and LaTeX,
the computing forms on the page) and :mod:`classroom.labels` (the one map from the names of
the code to the labels a reader sees).
"""
