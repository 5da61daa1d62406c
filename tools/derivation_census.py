#!/usr/bin/env python3
"""How much of the method the handouts print: a line per notebook.

    .venv/bin/python tools/derivation_census.py                 # every notebook
    .venv/bin/python tools/derivation_census.py 02 03 04        # some of them
    .venv/bin/python tools/derivation_census.py --json

Counted from the stored notebooks (``notebooks/NN-name.ipynb``):

- code lines: the non-blank source lines of all code cells;
- printed: those of the cells the handout prints (not tagged ``remove-input``,
  ``hide-input`` or ``remove-cell``);
- derivation cells: code cells marked ``"jerie": {"derives": {...}}`` in their metadata
  (tests/test_notebook_derivations.py explains the mark), and the formulas whose result
  they hold (a step on the way, marked with a null result, counts as a cell only);
- exercises and solutions: the ``{exercise}`` and ``{solution}`` directives of the
  markdown, and how many exercises are marked "[JupyterLab]".
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
OUT_OF_PRINT = {"remove-input", "hide-input", "remove-cell"}
EXERCISE_RE = re.compile(r"^(`{3,}|:{3,})\{exercise\}(.*)$", re.M)
SOLUTION_RE = re.compile(r"^(`{3,}|:{3,})\{solution\}", re.M)


def census(path: Path) -> dict:
    """The counts of one notebook (see the module docstring)."""
    cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
    code = [c for c in cells if c["cell_type"] == "code"]
    markdown = "\n".join("".join(c["source"]) for c in cells if c["cell_type"] == "markdown")

    def lines(cell):
        return sum(1 for line in "".join(cell["source"]).splitlines() if line.strip())

    printed = [c for c in code if not OUT_OF_PRINT & set(c.get("metadata", {}).get("tags", []))]
    derives = [c for c in code if c.get("metadata", {}).get("jerie", {}).get("derives")]
    formulas = sorted({k for c in derives for k, v in c["metadata"]["jerie"]["derives"].items()
                       if v is not None})
    exercises = EXERCISE_RE.findall(markdown)
    return {"notebook": path.stem, "code lines": sum(map(lines, code)),
            "printed code lines": sum(map(lines, printed)),
            "derivation cells": len(derives), "formulas derived": len(formulas),
            "formulas": formulas, "exercises": len(exercises),
            "JupyterLab exercises": sum("[JupyterLab]" in title for _, title in exercises),
            "solutions": len(SOLUTION_RE.findall(markdown))}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter,
                                     epilog="\n\n".join(__doc__.split("\n\n")[1:]))
    parser.add_argument("numbers", nargs="*", help="two-digit notebook numbers (default: all)")
    parser.add_argument("--json", action="store_true", help="the counts as JSON")
    args = parser.parse_args(argv)
    paths = sorted((REPO / "notebooks").glob("[0-9][0-9]-*.ipynb"))
    if args.numbers:
        unknown = sorted(set(args.numbers) - {p.name[:2] for p in paths})
        if unknown:
            print(f"derivation_census: no notebook numbered {', '.join(unknown)} in "
                  f"{REPO / 'notebooks'}", file=sys.stderr)
            return 2
        paths = [p for p in paths if p.name[:2] in args.numbers]
    rows = [census(p) for p in paths]
    if args.json:
        print(json.dumps(rows, indent=1, ensure_ascii=False))
        return 0
    heads = ["notebook", "code lines", "printed code lines", "derivation cells",
             "formulas derived", "exercises", "JupyterLab exercises", "solutions"]
    widths = [max(len(h), *(len(str(r[h])) for r in rows)) for h in heads]
    print("  ".join(h.ljust(w) for h, w in zip(heads, widths)))
    for r in rows:
        print("  ".join(str(r[h]).ljust(w) for h, w in zip(heads, widths)))
    total_code = sum(r["code lines"] for r in rows)
    total_printed = sum(r["printed code lines"] for r in rows)
    print(f"all: {total_printed} of {total_code} code lines printed "
          f"({100 * total_printed / max(total_code, 1):.0f} %)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
