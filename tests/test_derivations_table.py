"""``python -m derivations``: its table as a reader sees it in a terminal.

Its table prints the records' LaTeX as Unicode and wraps to the terminal's width; the JSON
keeps the LaTeX. Run on a few real records (all of them take some ten seconds to derive).
"""

import json
import re

import pytest

from derivations import __main__ as report
from derivations import errata

SAMPLE = [("1", "standard position"), ("6", "x(5)"), ("7", "chain (4)-(7)"),
          ("15", "kappa")]


@pytest.fixture(scope="module")
def sample():
    return [errata.record(equation, part) for equation, part in SAMPLE]


def test_the_sample_holds_latex_to_print(sample):
    assert all("$" in r["checked"] + r["reason"] for r in sample)


@pytest.mark.parametrize("width", [72, 100, 160])
def test_the_table_is_plain_unicode_within_the_width(sample, width):
    text = report.table(sample, width)
    assert "$" not in text and not re.search(r"\\[A-Za-z]", text), text
    assert "ω, φ, κ" in text and "R_z(κ)^𝖳" in text
    assert max(len(line) for line in text.splitlines()) <= width
    assert "transcription" in text and "agrees" in text


def test_plain_reads_the_paper_notation():
    assert report.plain(r"$x^{(2)}$ in terms of $x^{(1)}$") == "x^(2) in terms of x^(1)"
    assert report.plain(r"at $\omega = \varphi = \kappa = 0$") == "at ω = φ = κ = 0"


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
