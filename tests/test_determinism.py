"""Determinism: executing a notebook twice gives identical text outputs.

Each notebook of a representative subset is executed twice, each time in a fresh kernel
the way the book build runs it (jupyter-cache's executor, as myst-nb calls it in
``tools/build_book.py``), the two with different
string-hash seeds (PYTHONHASHSEED 0 and 1: set and dict orders of strings differ between
them); every text output (streams, text/plain, text/html, text/latex, errors) must be the
same. Aside, as the project allows: timings and memory addresses in reprs. (The element ids
of the HTML tables are counted by :func:`classroom.display.show_table`, not random as pandas'
Styler makes them, so they must agree too.)

The subset, and why: executing all eleven notebooks twice takes some 100 s of the 2-core
project machine, these three some 20 s (measured when this test was written), and they are
the most exposed to nondeterminism:

* 07-hand-computation: the desk calculator (``decimal`` arithmetic, table look-ups with
  interpolation) and the computing forms, DataFrames built from dicts of per-point values;
* 10-crosscheck: iterative solvers from other libraries (scipy's least squares, OpenCV's
  essential matrix with RANSAC, which samples points at random);
* 11-strip-accuracy: the studies of strips over seeded random terrain and readings.

All eleven notebooks were executed twice in this way when the test was written, and all
gave identical text outputs.
"""

from __future__ import annotations

import difflib
import re
from pathlib import Path

import nbformat
import pytest

from conftest import execute_like_the_build

REPO = Path(__file__).resolve().parent.parent
NOTEBOOKS = REPO / "notebooks"
SUBSET = ("07-hand-computation.ipynb", "10-crosscheck.ipynb", "11-strip-accuracy.ipynb")

ASIDE = [
    (re.compile(r"\b0x[0-9a-fA-F]{6,}\b"), "0xADDRESS"),                 # object reprs
    (re.compile(r"(Wall time|CPU times):[^\n]*"), r"\1: TIME"),          # IPython %time
    (re.compile(r"\b(took|in|after) \d+(\.\d+)?\s?(s|ms|µs|us|ns|seconds)\b"),
     r"\1 TIME"),                                                         # "in 0.35 s"
]


def normalised(text):
    text = "".join(text) if isinstance(text, list) else str(text)
    for pattern, replacement in ASIDE:
        text = pattern.sub(replacement, text)
    return text


def text_outputs(nb):
    """Every text output of the code cells: (cell number, kind, normalised text)."""
    found = []
    for number, cell in enumerate(nb.cells, start=1):
        if cell.cell_type != "code":
            continue
        for output in cell.get("outputs", []):
            kind = output.get("output_type")
            if kind == "stream":
                found.append((number, f"stream {output.get('name')}", normalised(output.text)))
            elif kind in ("execute_result", "display_data"):
                for mime, value in output.get("data", {}).items():
                    if mime.startswith("text/"):
                        found.append((number, mime, normalised(value)))
            elif kind == "error":
                found.append((number, "error", f"{output.ename}: {output.evalue}"))
    return found


def test_aside_patterns_leave_numbers_alone():
    """The normalisation takes away addresses and timings, not results (table ids are
    counted by classroom.display.show_table, so they stay)."""
    assert normalised("<Figure at 0x7f3a2b1c9d00>") == "<Figure at 0xADDRESS>"
    assert normalised("done in 0.35 s") == "done in TIME"
    assert normalised("Wall time: 1.2 s") == "Wall time: TIME"
    kept = "omega = 0.0012345 rad, 1.5 mm, T_count 12, a division 12 s, total: 3"
    assert normalised(kept) == kept


def execute(path, out, hash_seed):
    """Execute ``path`` in a fresh kernel like the book build; the executed notebook."""
    nb, error = execute_like_the_build(path, out, {"PYTHONHASHSEED": hash_seed})
    assert not error, f"{path.name} failed to execute:\n{error}"
    return nb


@pytest.mark.parametrize("name", SUBSET)
def test_notebook_executed_twice_gives_the_same_text(tmp_path, name):
    path = NOTEBOOKS / name
    assert path.exists(), f"{name} is gone: update SUBSET in {__file__}"
    first = text_outputs(execute(path, tmp_path / "a" / name, "0"))
    second = text_outputs(execute(path, tmp_path / "b" / name, "1"))
    assert first, f"{name} has no text output to compare"
    assert [o[:2] for o in first] == [o[:2] for o in second], "different outputs"
    for (cell, kind, a), (_, _, b) in zip(first, second):
        diff = "\n".join(difflib.unified_diff(a.splitlines(), b.splitlines(), lineterm="",
                                              n=1))
        assert a == b, f"{name}, cell {cell} ({kind}) differs between two runs:\n{diff}"
