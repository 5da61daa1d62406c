"""The PDF handouts: one per notebook plus the combined one, with their text intact.

The build (``tools/build_handouts.py``) runs once per test session into a temporary folder
(the session fixture ``handout_build`` of tests/conftest.py, shared with
tests/test_notebooks.py). Missing tools are not a reason to skip: the build, ``pdftotext`` and the fonts are part of the project's environment (CI
installs them with tools/system-packages.sh), so their absence fails with the fix named.
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
import unicodedata
from pathlib import Path

import nbformat
import pandas as pd
import pytest


# one xdist worker runs every test of the handout build (make test: -n 2 --dist loadgroup)
pytestmark = pytest.mark.xdist_group("handouts")

REPO = Path(__file__).resolve().parent.parent
NOTEBOOK_DIR = REPO / "notebooks"
BUILD_SCRIPT = REPO / "tools" / "build_handouts.py"
NUMBERED = sorted(NOTEBOOK_DIR.glob("[0-9][0-9]-*.ipynb"))
COMBINED = "jerie-handouts.pdf"
PAPER_TITLE = "A Contribution to the Problem of Analytical Aerial Triangulation"

#: Text that means an object's repr or raw LaTeX reached the page instead of its rendering.
FORBIDDEN = ["<pandas", "Styler object", "<IPython", "<matplotlib", " object at 0x",
             "\\begin{tabular}", "\\toprule"]

#: Lines running into the margin by more than this (pt) fail the test.
MAX_OVERFULL_PT = 10.0

GREEK_MACROS = {
    name: unicodedata.normalize("NFKC", ch)
    for name, ch in {
        "alpha": "α", "beta": "β", "gamma": "γ", "delta": "δ", "epsilon": "ε",
        "varepsilon": "ε", "zeta": "ζ", "eta": "η", "theta": "θ", "vartheta": "θ",
        "iota": "ι", "kappa": "κ", "varkappa": "κ", "lambda": "λ", "mu": "μ", "nu": "ν",
        "xi": "ξ", "pi": "π", "varpi": "π", "rho": "ρ", "varrho": "ρ", "sigma": "σ",
        "varsigma": "ς", "tau": "τ", "upsilon": "υ", "phi": "φ", "varphi": "φ", "chi": "χ",
        "psi": "ψ", "omega": "ω", "Gamma": "Γ", "Delta": "Δ", "Theta": "Θ", "Lambda": "Λ",
        "Xi": "Ξ", "Pi": "Π", "Sigma": "Σ", "Upsilon": "Υ", "Phi": "Φ", "Psi": "Ψ",
        "Omega": "Ω",
    }.items()
}
GREEK_MACRO_RE = re.compile(r"\\(" + "|".join(sorted(GREEK_MACROS, key=len, reverse=True))
                            + r")(?![A-Za-z])")
H1_RE = re.compile(r"^[ ]{0,3}#[ \t]+(.+?)(?:[ \t]+#+)?[ \t]*$", re.M)


# ---------------------------------------------------------------------------------------
# The session build: the fixture handout_build of tests/conftest.py
# ---------------------------------------------------------------------------------------



# ---------------------------------------------------------------------------------------
# Helpers
# ---------------------------------------------------------------------------------------

def normalize(text: str) -> str:
    """Text for comparing: NFKC (math italic ω -> ω, ligatures -> letters), plain quotes,
    no soft hyphens, whitespace collapsed."""
    text = unicodedata.normalize("NFKC", text)
    text = text.translate(str.maketrans({"’": "'", "‘": "'", "“": '"', "”": '"', "\u00ad": None}))
    return re.sub(r"\s+", " ", text).strip()


def pdftotext(pdf: Path, *pages: int) -> str:
    exe = shutil.which("pdftotext")
    assert exe, "pdftotext not found: install poppler-utils (tools/system-packages.sh does)"
    args = [exe, "-enc", "UTF-8"]
    if pages:
        args += ["-f", str(pages[0]), "-l", str(pages[-1])]
    proc = subprocess.run(args + [str(pdf), "-"], capture_output=True, text=True)
    assert proc.returncode == 0, f"pdftotext {pdf.name} failed: {proc.stderr}"
    return proc.stdout


def shown_cells(nb):
    """(kind, text) of what the handout shows of each cell, honouring the removal tags."""
    for cell in nb.cells:
        tags = set(cell.metadata.get("tags", []))
        if "remove-cell" in tags:
            continue
        if cell.cell_type == "markdown":
            yield "markdown", cell.source
        elif cell.cell_type == "code" and not tags & {"remove-input", "hide-input"}:
            yield "code", cell.source


def greek_letters(nb) -> set[str]:
    """Greek letters the notebook's shown source uses: as characters anywhere, and as LaTeX
    macros in the math of markdown cells (not in code, where r"\\omega" stays literal)."""
    found: set[str] = set()
    for kind, text in shown_cells(nb):
        if kind == "markdown":
            text = re.sub(r"<!--.*?-->", "", text, flags=re.S)
            prose = re.sub(r"```.*?```|`[^`\n]*`", " ", text, flags=re.S)
            found |= {GREEK_MACROS[m.group(1)] for m in GREEK_MACRO_RE.finditer(prose)}
        text = unicodedata.normalize("NFKC", text)
        found |= {ch for ch in text if "\u0370" <= ch <= "\u03ff" or "\u1f00" <= ch <= "\u1fff"}
    return found


def notebook_title(path: Path, nb) -> str:
    if nb.metadata.get("title"):
        return nb.metadata["title"]
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            m = H1_RE.search(cell.source)
            if m:
                return m.group(1)
    return path.stem


def plain_title(title: str) -> str:
    title = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", title)
    return normalize(re.sub(r"[*_`$]", "", title))


def _ids(paths):
    return [p.name for p in paths]


def _pdf(handout_build, name: str) -> Path:
    root, report, log = handout_build
    pdf = root / "handouts" / name
    assert pdf.exists(), f"{name} was not built:\n{log}"
    return pdf


# ---------------------------------------------------------------------------------------
# The build and its PDFs
# ---------------------------------------------------------------------------------------

def test_build_succeeds(handout_build):
    root, report, log = handout_build
    assert report is not None, f"the handout build wrote no report:\n{log}"
    assert report["tool_error"] is None, report["tool_error"]
    assert report["ok"], f"the handout build failed ({report['failures']}):\n{log}"
    assert "exit status 0" in log, log


def test_one_pdf_per_notebook_plus_the_combined_one(handout_build):
    root, report, log = handout_build
    made = {p.name for p in (root / "handouts").glob("*.pdf")}
    expected = {f"{p.stem}.pdf" for p in NUMBERED} | {COMBINED}
    assert made == expected, f"made {sorted(made)}, expected {sorted(expected)}\n{log}"


@pytest.mark.parametrize("path", NUMBERED, ids=_ids(NUMBERED))
def test_handout_text(handout_build, path):
    pdf = _pdf(handout_build, f"{path.stem}.pdf")
    nb = nbformat.read(path, as_version=4)
    text = normalize(pdftotext(pdf))
    title = plain_title(notebook_title(path, nb))
    assert title in text, f"{pdf.name}: the title {title!r} is not in the PDF text"
    assert PAPER_TITLE in text, f"{pdf.name}: the title block does not cite the paper"
    missing = sorted(greek_letters(nb) - set(text))
    assert not missing, (
        f"{pdf.name}: Greek letters of the notebook missing from the PDF text: {missing} "
        "(a font without Greek? see tools/handout_template)"
    )
    leaked = [s for s in FORBIDDEN if s in text]
    assert not leaked, f"{pdf.name}: object reprs or raw LaTeX on the page: {leaked}"


@pytest.mark.parametrize("path", NUMBERED, ids=_ids(NUMBERED))
def test_handout_pages_are_numbered(handout_build, path):
    pdf = _pdf(handout_build, f"{path.stem}.pdf")
    for page in (1, 2):
        lines = [ln.strip() for ln in pdftotext(pdf, page).splitlines() if ln.strip()]
        if not lines:  # a one-page handout has no page 2
            break
        assert lines[-1] == str(page), f"{pdf.name}: page {page} ends with {lines[-1]!r}"


def test_combined_handout_text(handout_build):
    pdf = _pdf(handout_build, COMBINED)
    text = normalize(pdftotext(pdf))
    assert PAPER_TITLE in text
    greek: set[str] = set()
    for path in NUMBERED:
        nb = nbformat.read(path, as_version=4)
        title = plain_title(notebook_title(path, nb))
        assert title in text, f"{COMBINED}: the title {title!r} of {path.name} is missing"
        greek |= greek_letters(nb)
    missing = sorted(greek - set(text))
    assert not missing, f"{COMBINED}: Greek letters missing from the PDF text: {missing}"
    leaked = [s for s in FORBIDDEN if s in text]
    assert not leaked, f"{COMBINED}: object reprs or raw LaTeX on the page: {leaked}"


def test_combined_handout_has_every_page(handout_build):
    """The combined handout is at least as long as the handouts it merges (less their
    title pages' share) and numbers its pages continuously."""
    root, report, log = handout_build
    assert report and report.get("combined"), f"no combined handout in the report:\n{log}"
    pages = [r.get("pages") or 0 for r in report["notebooks"]]
    assert report["combined"]["pages"] >= sum(pages) - len(pages), report["combined"]
    last = report["combined"]["pages"]
    lines = [ln.strip() for ln in pdftotext(_pdf(handout_build, COMBINED), last).splitlines() if ln.strip()]
    assert lines and lines[-1] == str(last)


def _records(report):
    return [(r.get("pdf") or r["name"], r) for r in report["notebooks"]] + (
        [(COMBINED, report["combined"])] if report.get("combined") else []
    )


def test_no_glyph_missing_from_the_fonts(handout_build):
    root, report, log = handout_build
    assert report is not None, log
    missing = {name: r.get("missing_glyphs") for name, r in _records(report) if r.get("missing_glyphs")}
    assert not missing, (
        f"characters the handout fonts lack (they print blank): {missing}; add them to the "
        "fallback list in tools/handout_template/index.tex.j2 or write them otherwise"
    )


def test_no_line_runs_into_the_margin(handout_build):
    root, report, log = handout_build
    assert report is not None, log
    wide = {
        name: [o for o in r.get("overfull") or [] if float(o.split("pt")[0]) > MAX_OVERFULL_PT]
        for name, r in _records(report)
    }
    wide = {k: v for k, v in wide.items() if v}
    assert not wide, f"lines wider than the text by more than {MAX_OVERFULL_PT} pt: {wide}"


# ---------------------------------------------------------------------------------------
# The build's command line
# ---------------------------------------------------------------------------------------

def test_failing_cell_stops_the_build(tmp_path):
    nb_dir, out = tmp_path / "nbs", tmp_path / "out"
    nb_dir.mkdir()
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nb.cells = [
        nbformat.v4.new_markdown_cell("# A notebook that fails"),
        nbformat.v4.new_code_cell("x = 1"),
        nbformat.v4.new_code_cell("raise ValueError('deliberate failure ω')"),
        nbformat.v4.new_code_cell("print('not reached')"),
    ]
    nbformat.write(nb, nb_dir / "01-fails.ipynb")
    proc = subprocess.run(
        [sys.executable, str(BUILD_SCRIPT), "--notebooks", str(nb_dir), "--out", str(out),
         "--jobs", "1"],
        cwd=REPO, capture_output=True, text=True, timeout=300,
    )
    assert proc.returncode == 1, proc.stdout + proc.stderr
    assert "01-fails.ipynb" in proc.stderr
    assert "cell 3" in proc.stderr and "ValueError" in proc.stderr
    assert "deliberate failure ω" in proc.stderr
    assert not list((out / "handouts").glob("*.pdf")), "no PDF after a failed execution"
    report = json.loads((out / "handouts" / "build-report.json").read_text())
    assert report["ok"] is False and report["failures"] == ["01-fails.ipynb"]


def test_only_names_an_unknown_notebook(tmp_path):
    proc = subprocess.run(
        [sys.executable, str(BUILD_SCRIPT), "--only", "99", "--out", str(tmp_path)],
        cwd=REPO, capture_output=True, text=True, timeout=60,
    )
    assert proc.returncode != 0
    assert "no notebook '99'" in proc.stderr


# ---------------------------------------------------------------------------------------
# classroom.display: the tables and figures the handouts rely on
# ---------------------------------------------------------------------------------------

def test_show_table_bundle():
    from classroom.display import table_bundle

    df = pd.DataFrame({"x_1 (mm)": [1.23456, -0.0001, 3.0], "ω": [0.5, -2.0, 1e-4], "n": [1, 2, 3]})
    bundle = table_bundle(df, decimals={"x_1 (mm)": 2, "ω": 5}, caption="Elements & ω, $\\phi$")
    assert set(bundle) == {"text/html", "text/latex", "text/plain"}
    latex, html, plain = bundle["text/latex"], bundle["text/html"], bundle["text/plain"]
    assert "\\toprule" in latex and "\\bottomrule" in latex and "\\begin{tabular}" in latex
    assert "\\jerietablecaption{Elements \\& ω, $\\phi$}" in latex  # caption printed, math kept
    assert "x\\_1 (mm)" in latex and "ω" in latex  # header escaped, Greek kept
    assert "1.23" in latex and "1.23456" not in latex and "0.00010" in latex
    assert "-0.00" not in latex and "0.00 " in latex  # a rounded zero has no sign
    assert "<table" in html and "Elements &amp; ω" in html
    assert plain.splitlines()[0] == "Elements & ω, $\\phi$" and "1.23" in plain
    assert "<pandas" not in plain and "Styler" not in plain


def test_show_table_int_decimals_and_styler():
    from classroom.display import table_bundle

    df = pd.DataFrame({"a": [1.0, 2.0], "b": [3, 4]}, index=pd.Index([1, 2], name="point"))
    latex = table_bundle(df, decimals=3)["text/latex"]
    assert "1.000" in latex and " 3 " in f" {latex} " and "point" in latex
    styler = df.style.format(precision=1).set_caption("From a Styler")
    bundle = table_bundle(styler)
    assert "From a Styler" in bundle["text/latex"] and "\\caption" not in bundle["text/latex"]
    assert "1.0" in bundle["text/latex"] and styler.caption == "From a Styler"


def test_long_tables_break_across_pages():
    from classroom.display import LONG_TABLE_ROWS, table_bundle

    df = pd.DataFrame({"v": range(LONG_TABLE_ROWS + 5)})
    assert "\\begin{longtable}" in table_bundle(df)["text/latex"]


def test_setup_notebook_outside_ipython():
    import matplotlib as mpl
    import numpy as np

    from classroom.display import setup_notebook

    # the settings are global: restore them after the test
    with mpl.rc_context(), np.printoptions(), pd.option_context("display.width", 80):
        setup_notebook()
        assert mpl.rcParams["pdf.fonttype"] == 42
        assert np.get_printoptions()["linewidth"] == 80
