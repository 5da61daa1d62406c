"""``python -m derivations``: the report, its records and its exit status.

Its speed (under 30 s) is measured by benchmarks/derivations.py, not here.
"""
import json
import subprocess
import sys

import pytest

from derivations import errata
from derivations.printed import PRINTED

pytestmark = pytest.mark.slow

NUMBERED = [str(i) for i in range(1, 22) if i != 18] + ["18a", "18b", "18c", "18d", "18e"]


@pytest.fixture(scope="module")
def report_json():
    out = subprocess.run([sys.executable, "-m", "derivations", "--json"], capture_output=True,
                         text=True)
    return out, None


def test_json_report_exits_0(report_json):
    out, _ = report_json
    assert out.returncode == 0, out.stderr


def test_json_records(report_json):
    recs = json.loads(report_json[0].stdout)
    for r in recs:
        assert {"equation", "part", "verdict", "confidence", "origin", "restates", "printed",
                "derived", "reason"} <= set(r)
        assert r["verdict"] in errata.VERDICTS
        assert "(" not in r["equation"]
        assert r["holds"], (r["equation"], r["part"], r["error"])
    eqs = {r["equation"] for r in recs}
    assert set(NUMBERED) <= eqs and "A1" in eqs
    assert {(r["equation"], r["part"]) for r in recs} == set(PRINTED)


def test_x_and_y_lines_have_records(report_json):
    recs = json.loads(report_json[0].stdout)
    keys = {(r["equation"], r["part"]) for r in recs}
    for eq, parts in {"1": ("x", "y"), "4": ("x(3)", "y(3)"), "5": ("x(4)", "y(4)"),
                      "8": ("x(5)", "y(5)"), "10": ("x(3)", "y(3)")}.items():
        assert all((eq, p) in keys for p in parts)


@pytest.fixture(scope="module")
def recs_in_process():
    return {(r["equation"], r["part"]): r for r in errata.records()}


@pytest.mark.parametrize("check", errata.CHECKS, ids=lambda c: f"({c.equation}) {c.part}")
def test_each_derivation_holds(check, recs_in_process):
    """One test per printed formula: the derivation goes through and the verdict fits."""
    r = recs_in_process[(check.equation, check.part)]
    assert r["error"] is None, r["error"]
    assert r["holds"], r
    if r["verdict"] in ("misprint", "undecided"):
        assert r["counterexample"]
        assert r["evidence"] if r["verdict"] == "misprint" else r["decide"]
    elif r["verdict"] == "deviation":
        assert not r["equal"] and r["test"]
    else:
        assert r["equal"]


def test_table_report(recs_in_process):
    """Every record in the table, in Unicode, within the width (tests/test_derivations_table.py
    tests the table itself on a few records)."""
    from derivations import __main__ as main
    for width in (main.MIN_WIDTH, 80, 100):
        out = main.table(list(recs_in_process.values()), width)
        lines = out.splitlines()
        assert lines[0].split()[:4] == ["eq.", "part", "checked", "verdict"]
        # a record's first line names its equation; the lines its cells wrap to leave it blank
        eq = main.WIDTHS[0]
        assert sum(not line[:eq].isspace() for line in lines) == len(recs_in_process) + 2
        assert "FAILED" not in out and "$" not in out
        assert max(map(len, lines)) <= width


def test_main_exit_status_0(monkeypatch, capsys):
    from derivations import __main__ as main
    good = [c for c in errata.CHECKS if (c.equation, c.part) == ("16", "p_1")]
    monkeypatch.setattr(errata, "CHECKS", good)
    monkeypatch.setattr(main, "records", errata.records)
    assert main.main([]) == 0
    out = capsys.readouterr().out
    assert "0 records failed" in out
    assert "The paper's formulas and claims: 1 record: 1 agrees" in out
    assert "The project's additions: 0 records" in out


def test_a_wrong_verdict_fails_the_report(monkeypatch):
    """Claiming 'agrees' for a misprinted formula makes the record fail, and the exit 1."""
    from derivations import __main__ as main
    bad = [c for c in errata.CHECKS if (c.equation, c.part) == ("18c", "u")][0]
    monkeypatch.setattr(bad, "verdict", "agrees")
    assert not errata.record("18c", "u")["holds"]
    monkeypatch.setattr(errata, "CHECKS", [bad])
    monkeypatch.setattr(main, "records", errata.records)
    assert main.main([]) == 1


def test_latex_renders():
    from derivations.parallax import parallax_equation
    from derivations.symbols import tex
    expr, _ = parallax_equation()
    assert r"\frac{b_y}{b_x}" in tex(expr) and r"\varphi" in tex(expr)


def test_the_record_lookup_example_runs():
    """The ``>>>`` example of :func:`derivations.errata.record` (doctest)."""
    import doctest
    result = doctest.testmod(errata, verbose=False)
    assert result.attempted >= 3 and result.failed == 0

