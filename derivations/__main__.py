"""``python -m derivations [--json]``: the verification report of every printed formula.

Prints the errata table (equation, part, what was checked, verdict, one-line reason) and the
count of records per verdict, or with ``--json`` a JSON list of the records of
:func:`derivations.errata.records`.  Exit status 0
when every derivation holds (a misprint found is a result, not a failure), 1 otherwise.
"""
import argparse
import json
import sys
import time

from .errata import VERDICTS, records, verdict_counts


def _table(recs):
    heads = ("eq.", "part", "checked", "verdict", "reason")
    rows = [(r["equation"], r["part"], r["checked"], r["verdict"] +
             ("" if r["holds"] else " FAILED"), r["reason"] +
             (f" [{r['error']}]" if r["error"] else "")) for r in recs]
    width = [max(len(h), *(len(row[i]) for row in rows)) for i, h in enumerate(heads[:4])]
    line = lambda cells: "  ".join(c.ljust(w) for c, w in zip(cells[:4], width)) + "  " + \
        cells[4]
    out = [line(heads), line(["-" * w for w in width] + ["-" * 6])]
    out += [line(row) for row in rows]
    return "\n".join(out)


def summary(counts=None):
    """The counts per verdict as one line: ``N records: a agrees, b misprint, ...``."""
    counts = verdict_counts() if counts is None else counts
    return f"{sum(counts.values())} records: " + ", ".join(f"{n} {v}" for v, n in
                                                         counts.items())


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
        print(_table(recs))
        counts = {v: sum(r["verdict"] == v for r in recs) for v in VERDICTS}
        print()
        print(summary(counts) + f"; {sum(not r['holds'] for r in recs)} derivations failed; "
              f"{elapsed:.1f} s")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
