"""derivations: every numbered formula of Jerie's paper re-derived in SymPy, and the errata.

Run ``python -m derivations`` (table) or ``python -m derivations --json`` (records).

Public API (all results are SymPy expressions; ``derivations.symbols.tex`` renders LaTeX):

- ``errata.records()`` -> list of dicts ``{equation, part, verdict, printed, derived,
  reason, evidence, decide, test, ...}``; ``errata.record("18c", "u")`` one of them;
  ``errata.VERDICTS`` (agrees, misprint, transcription, undecided, deviation: see
  :mod:`derivations.errata`); ``errata.verdict_counts()``, ``errata.counts_table()`` the
  verdicts counted.  Keys: the equation number without brackets ("4", "18c"), "A1" for the
  lines of Appendix 1, "section 9", "section 11", "section 12" for the unnumbered rules of
  those sections (by, bz from the ratios; strip coordinates; the common picture and the
  control heights); the correction equation ``v_i`` and the parallaxes ``p`` of the next
  pair of section 12 are filed under "21", the flat-terrain assumption of section 6 under
  "15", and the abbreviations k, K under "17".
- ``printed.printed(eq, part)`` -> the formula as printed (``source`` text, ``lhs = rhs``).
- ``projection``: ``rotation_matrix()`` (M of (7)), ``collinearity()``, maps (5)-(7).
- ``reduction``: inverse maps (8)-(10), ``depth()`` (11), ``x1_from_x3()`` (12),
  ``y1_from_y3()`` (13), ``reduce_measured(...)``, ``appendix_steps()``.
- ``parallax``: ``parallax_equation()`` (14), ``second_order_terms()``, ``exact_parallax()``.
- ``approximate``: ``parallax_equations()`` (16), ``flat_terrain_solution()`` (15),
  ``weighted_equations()`` (17), ``mountain_solution()`` / ``mountain_solution_in_d()`` (18).
- ``strip``: ``scale_transfer()`` (19), ``base_from_ratios()`` (section 9),
  ``model_coordinates()`` (20), ``strip_point()`` (section 11), ``rotated_elements()``,
  ``rotated_base()`` (21), ``absolute_orientation_equation()``, ``reduce_common_picture()``,
  ``three_heights_are_determined()`` (section 12).
- ``reduction.same_step(printed, derived)``: a line of Appendix 1 is the step it claims.
- ``conventions``: ``to_wolf_dewitt()``, ``to_opencv()``.

Functions meant for numeric use return ``(expression(s), symbols)``, ready for
``sympy.lambdify(symbols, expression)``.
"""
