"""``python -m derivations [--json]``: the verification report of every printed formula.

Prints the errata table (equation, part, what was checked, verdict, one-line reason) and the
count of records per verdict, the paper's formulas and claims apart from the project's
additions, or with ``--json`` a JSON list of the records of
:func:`derivations.errata.records`.  Exit status 0 when every record holds (a misprint
found is a result, not a failure), 1 otherwise.

The table is for a terminal: the records' ``$...$`` LaTeX printed as Unicode (ω, φ, x^(1)),
the cells wrapped to the terminal's width (``COLUMNS``, 100 when there is no terminal; at
least 65 characters).
The JSON keeps the LaTeX.
"""
import argparse
import functools
import json
import os
import re
import shutil
import sys
import textwrap
import time

from .errata import records, summary, verdict_label

HEADS = ("eq.", "part", "checked", "verdict", "reason")
WIDTHS = (10, 14, 26, 13)
"""The widest the first four columns are wrapped to; the reason takes the rest. In a narrow
terminal the reason, the part and what was checked give way, down to 16, 8 and 10
characters: the table is at least MIN_WIDTH wide."""
MIN_WIDTH = WIDTHS[0] + 8 + 10 + WIDTHS[3] + 16 + 2 * (len(HEADS) - 1)


def terminal_width():
    """The terminal's width in characters (``COLUMNS``; 100 when there is no terminal)."""
    return shutil.get_terminal_size((100, 24)).columns


def _verdict(r):
    return verdict_label(r) + ("" if r["holds"] else " FAILED")


MATH = re.compile(r"\$([^$]*)\$")
"""A formula of a record's text: LaTeX between dollar signs (the rest is plain text)."""
FUNCTIONS = ("sin", "cos", "tan", "sec", "arctan")


@functools.cache
def _latex_to_text():
    from pylatexenc.latex2text import (LatexNodes2Text, MacroTextSpec,   # for the table only
                                       get_default_latex_context_db)

    macros = get_default_latex_context_db()
    macros.add_context_category("functions", prepend=True, macros=[
        MacroTextSpec(name, f" {name} ") for name in FUNCTIONS])          # "sec φ", not "φ"
    return LatexNodes2Text(latex_context=macros, math_mode="text").latex_to_text


def plain(text):
    """``text`` with its formulas (``$\\omega$``, ``$x^{(1)}$``, ``$y \\sec\\varphi$``)
    as Unicode text (ω, x^(1), y sec φ); the words between them as they are."""
    text = MATH.sub(lambda formula: _latex_to_text()(formula.group(0)), text)
    return re.sub(r"([(\[]) ", r"\1", " ".join(text.split()))


def table(recs, width=None):
    """The errata table of ``recs``, its cells wrapped so that no line is wider than
    ``width`` (default: the terminal's; at least :data:`MIN_WIDTH`)."""
    from tabulate import tabulate

    width = max(width or terminal_width(), MIN_WIDTH)
    rows = [(r["equation"], r["part"], r["checked"], _verdict(r), r["reason"] +
             (f" [{r['error']}]" if r["error"] else "")) for r in recs]
    rows = [[plain(cell) for cell in row] for row in rows]
    room = width - 2 * (len(HEADS) - 1)                 # two spaces between the columns
    eq, part, checked, verdict = WIDTHS
    reason = max(min(max(room - sum(WIDTHS), (room - eq - verdict) // 2),
                     room - eq - verdict - 8 - 10), 16)
    spare = room - reason - eq - verdict                # narrow: part and checked give way
    part = max(8, spare * part // (part + checked))
    checked = max(10, spare - part)
    return tabulate(rows, HEADS, tablefmt="simple", disable_numparse=True,
                    maxcolwidths=[eq, part, checked, verdict, reason])


def main(argv=None):
    """Run the report; return the exit status."""
    ap = argparse.ArgumentParser(prog="python -m derivations", description=__doc__.split("\n")[0])
    ap.add_argument("--json", action="store_true", help="print the records as JSON")
    args = ap.parse_args(argv)
    start = time.perf_counter()
    recs = records()
    elapsed = time.perf_counter() - start
    ok = all(r["holds"] for r in recs)
    if args.json:
        print(json.dumps(recs, indent=1, ensure_ascii=False))
    else:
        width = terminal_width()
        print(table(recs, width))
        print()
        for line in ("The paper's formulas and claims: " + summary(recs, "paper"),
                     "The project's additions: " + summary(recs, "project"),
                     f"{sum(not r['holds'] for r in recs)} records failed; {elapsed:.1f} s"):
            print(textwrap.fill(line, width, subsequent_indent="  "))
    return 0 if ok else 1


if __name__ == "__main__":
    try:
        sys.exit(main())
    except BrokenPipeError:             # the reader closed the pipe (`| head`): no traceback
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        sys.exit(0)
