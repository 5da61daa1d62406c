"""The errata as evidence: the verdicts, the new records, Appendix 1 step by step, the counts.

Each verdict's record must carry what the verdict claims (a misprint its evidence, an
undecided fault what would decide it, a deviation its test), and a record that claims more
than its check shows must fail. The README and notebook 06 must say what the records say.
"""

import dataclasses
import json
import re
from pathlib import Path

import pytest
import sympy as sp

from derivations import errata
from derivations import reduction as rd
from derivations import strip as st
from derivations.printed import PRINTED

ROOT = Path(__file__).resolve().parents[1]


def _check(equation, part):
    (c,) = [c for c in errata.CHECKS if (c.equation, c.part) == (equation, part)]
    return c


def _run(check, **changes):
    """The record of ``check`` with some of its fields changed (the verdict, the evidence)."""
    return errata._record(dataclasses.replace(check, **changes))


# --- the verdicts --------------------------------------------------------------------------

def test_the_five_verdicts_and_no_other():
    assert errata.VERDICTS == ("agrees", "misprint", "transcription", "undecided", "deviation")
    assert {c.verdict for c in errata.CHECKS} <= set(errata.VERDICTS)
    for path in list((ROOT / "derivations").glob("*.py")) + [ROOT / "notebooks/06-errata.ipynb"]:
        assert "ambiguous" not in path.read_text(), path


def test_each_verdict_carries_what_it_claims():
    for c in errata.CHECKS:
        assert bool(c.evidence) == (c.verdict == "misprint"), (c.equation, c.part)
        assert bool(c.decide) == (c.verdict == "undecided"), (c.equation, c.part)
        assert bool(c.test) == (c.verdict == "deviation"), (c.equation, c.part)
        if c.verdict == "undecided":
            assert "scan of the printed page" in c.decide


def test_every_deviation_names_a_test_that_exists():
    for c in errata.CHECKS:
        if c.verdict == "deviation":
            path, name = c.test.split("::")
            assert re.search(rf"^def {name}\(", (ROOT / path).read_text(), re.M), c.test


def test_a_misprint_without_evidence_fails():
    c = _check("21", "bz")
    assert _run(c)["holds"]
    assert not _run(c, evidence="")["holds"]


def test_an_undecided_without_what_would_decide_fails():
    c = _check("4", "y(3)")
    assert _run(c)["holds"]
    assert not _run(c, decide="")["holds"]


def test_undecided_needs_the_text_to_be_wrong():
    """A formula that agrees (no literal garble) cannot be called undecided."""
    c = _check("16", "p_1")
    assert not _run(c, verdict="undecided", decide="a scan of the printed page")["holds"]
    # a garble read right, whose literal text is wrong, can
    c = _check("15", "kappa")
    assert _run(c)["holds"] and _run(c)["equal"] and _run(c)["counterexample"]


def test_a_deviation_without_a_test_or_without_a_difference_fails():
    c = _check("section 12", "common picture")
    assert _run(c)["holds"]
    assert not _run(c, test="")["holds"]
    same = dataclasses.replace(c, run=lambda: errata.Outcome("", True))
    assert not errata._record(same)["holds"]


def test_21_bz_names_both_faults_and_21_angles_say_by_construction():
    bz = errata.record("21", "bz")
    assert "sign of bx' sin Phi" in bz["reason"] and "by' sin Omega" in bz["reason"]
    assert "missing term" in bz["evidence"] and "undecided" in bz["evidence"]
    for part in ("phi_1", "omega_1"):
        assert "by construction" in _check("21", part).reason
    vi = _check("21", "v_i")
    assert "relative sign" in vi.reason and "depth" in vi.reason and "height" in vi.reason


# --- the new records ------------------------------------------------------------------------

NEW = [("section 9", "by"), ("section 9", "bz"), ("section 11", "strip coordinates"),
       ("section 12", "common picture"), ("section 12", "control heights")]


@pytest.mark.parametrize("key", NEW)
def test_new_record_holds(key):
    r = errata.record(*key)
    assert r["holds"] and r["error"] is None, r


def test_section_9_the_ratios_are_solved_not_assumed():
    from derivations.symbols import bx, by, bz, by_bx, bz_bx
    r = st.ratios_of_the_base()
    assert sp.simplify(r[by_bx] - by / bx) == 0 and sp.simplify(r[bz_bx] - bz / bx) == 0
    # a wrong reading (by from the other ratio) fails the record
    c = _check("section 9", "by")
    e = PRINTED[("section 9", "by")]
    wrong = dataclasses.replace(e, rhs=bz_bx * bx)
    PRINTED[("section 9", "by")] = wrong
    try:
        assert not errata._record(c)["holds"]
    finally:
        PRINTED[("section 9", "by")] = e


def test_section_11_without_the_sum_of_the_bases_fails():
    from derivations.printed import BX2, STRIP
    from derivations.symbols import X, Y, Z
    e = PRINTED[("section 11", "strip coordinates")]
    only_last = dataclasses.replace(e, rhs=sp.Tuple(X + BX2[1], Y, Z))
    PRINTED[("section 11", "strip coordinates")] = only_last
    try:
        assert not errata.record("section 11", "strip coordinates")["holds"]
    finally:
        PRINTED[("section 11", "strip coordinates")] = e
    assert len(STRIP) == 3


def test_common_picture_reductions():
    from derivations.algebra import equal
    r = st.reduce_common_picture()
    assert equal(r["8-10"], r["start"])               # (8)-(10) undo (5)-(7)
    assert equal(r["12-13"], r["displaced"])          # (12), (13): at C - (0, by, bz)
    assert not equal(r["own"], r["displaced"]) and r["needs x"]


def test_three_heights_leave_no_residual_and_a_fourth_a_closing_error():
    r = st.three_heights_are_determined()
    assert r["residuals zero"]
    at = {s: v for s, v in zip(sorted(r["closing error"].free_symbols, key=str),
                               [0.3, -1.2, 0.7, 2.0, 0.1, 0.4, -0.2, 0.9, 1.1, -0.5, 0.8, 0.2])}
    assert abs(float(r["closing error"].subs(at))) > 1e-3


# --- Appendix 1: each printed line is the step it claims -----------------------------------

def test_appendix_lines_are_the_derived_steps():
    steps = rd.appendix_steps()
    for part, derived in steps.items():
        e = PRINTED[("A1", part)]
        assert rd.same_step(sp.Eq(e.lhs, e.rhs, evaluate=False), derived), part


def test_a_true_line_that_is_not_the_step_claimed_fails():
    """Line A1.3 claims "(11) put in"; (12) in its place is true of every model point, but
    not that step: the record must fail (it passed when only truth was checked)."""
    e3, e5 = PRINTED[("A1", "3")], PRINTED[("A1", "5 (12)")]
    probe = dataclasses.replace(e3, rhs=e5.rhs)
    assert rd.holds(sp.Eq(probe.lhs, probe.rhs))
    PRINTED[("A1", "3")] = probe
    try:
        assert not errata.record("A1", "3")["holds"]
    finally:
        PRINTED[("A1", "3")] = e3
    assert errata.record("A1", "3")["holds"]


# --- the counts, and what the README and notebook 06 say of them ---------------------------

README_PATTERNS = {
    "all": r"(\d+) formula records",
    "agrees": r"(\d+) agree\b",
    "misprint": r"(\d+) (?:is a misprint|are misprints)",
    "undecided": r"(\d+) (?:is|are) undecided",
    "transcription": r"(\d+) (?:is a fault|are faults) of the transcription",
    "deviation": r"(\d+) (?:is a|are) deliberate departures?",
}


def test_readme_counts_are_those_of_the_records():
    text = " ".join((ROOT / "README.md").read_text().split())
    counts = errata.verdict_counts()
    counts["all"] = len(errata.CHECKS)
    for verdict, pattern in README_PATTERNS.items():
        found = re.findall(pattern, text)
        assert len(found) == 1, (verdict, found)
        assert int(found[0]) == counts[verdict], verdict


#: a number followed by a word that counts records or verdicts: a typed count
TYPED_COUNT = re.compile(r"\b\d+\s+(?:formulas?|records?|derivations?|misprints?|agree|"
                         r"transcription|undecided|deviations?|departures?|faults?|verdicts?)\b",
                         re.I)


def test_notebook_06_types_no_count_and_shows_them_from_code():
    nb = json.loads((ROOT / "notebooks/06-errata.ipynb").read_text())
    markdown = ["".join(c["source"]) for c in nb["cells"] if c["cell_type"] == "markdown"]
    code = "\n".join("".join(c["source"]) for c in nb["cells"] if c["cell_type"] == "code")
    typed = [m.group(0) for text in markdown for m in TYPED_COUNT.finditer(text)]
    assert not typed, typed
    assert "verdict_counts()" in code or "counts_table()" in code
    for v in errata.VERDICTS:
        assert any(f"*{v}*" in text or f"**{v}**" in text for text in markdown), v


def test_the_probe_sees_a_typed_count():
    assert TYPED_COUNT.search("runs all 88 derivations") and TYPED_COUNT.search("6 misprints")


def test_counts_table_sums_to_the_records():
    t = errata.counts_table()
    assert list(t["verdict"]) == list(errata.VERDICTS) + ["all"]
    assert t["records"].iloc[:-1].sum() == t["records"].iloc[-1] == len(errata.CHECKS)
    assert "(21) bz" in t.set_index("verdict").loc["misprint", "formulas"]
