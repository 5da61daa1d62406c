"""``python -m derivations``: its table as a reader sees it in a terminal.

Its table prints the records' LaTeX as Unicode and wraps to the terminal's width; the JSON
keeps the LaTeX. Run on a few real records (all of them take some ten seconds to derive; the slow tests of
tests/test_derivations_report.py run the table on all).
"""

import json
import re

import pytest

from derivations import __main__ as report
from derivations import errata

SAMPLE = [("1", "standard position"), ("6", "x(5)"), ("7", "x*"), ("8", "y(5)")]
"""Records quick to derive, with Greek letters, a transposed matrix, sub- and superscripts
and the verdicts agrees and transcription."""


@pytest.fixture(scope="module")
def sample():
    return [errata.record(equation, part) for equation, part in SAMPLE]


def test_the_sample_holds_latex_to_print(sample):
    assert all("$" in r["checked"] + r["reason"] for r in sample)


@pytest.mark.parametrize("width", [40, 65, 72, 100, 160])
def test_the_table_is_plain_unicode_within_the_width(sample, width):
    text = report.table(sample, width)
    assert "$" not in text and not re.search(r"\\[A-Za-z]", text), text
    assert {"ω", "φ", "κ", "𝖳", "θ"} <= set(text)          # the formulas, in Unicode
    assert max(len(line) for line in text.splitlines()) <= max(width, report.MIN_WIDTH)
    assert "transcription" in text and "agrees" in text


def test_plain_reads_the_paper_notation():
    assert report.plain(r"$x^{(2)}$ in terms of $x^{(1)}$") == "x^(2) in terms of x^(1)"
    assert report.plain(r"at $\omega = \varphi = \kappa = 0$") == "at ω = φ = κ = 0"
    assert report.plain(r"the line gives $y^{(4)} \sec\varphi$, as derived") == \
        "the line gives y^(4) sec φ, as derived"
    assert report.plain(r"drops $b_x' \sin\Phi \sin\Omega$") == "drops b_x' sin Φ sin Ω"
    # the words between the formulas are not LaTeX: & and % stay
    assert report.plain("Wolf & DeWitt, 20 % relief") == "Wolf & DeWitt, 20 % relief"


def test_the_command_wraps_to_the_terminal_and_json_keeps_latex(sample, monkeypatch, capsys):
    monkeypatch.setattr(report, "records", lambda: sample)
    monkeypatch.setenv("COLUMNS", "80")
    assert report.main([]) == 0
    out = capsys.readouterr().out
    assert max(len(line) for line in out.splitlines()) <= 80
    assert "0 records failed" in out and "$" not in out
    assert report.main(["--json"]) == 0
    recs = json.loads(capsys.readouterr().out)
    assert [r["checked"] for r in recs] == [r["checked"] for r in sample]
    assert any("$\\omega$" in r["checked"] for r in recs)
