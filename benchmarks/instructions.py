"""Instructions per pair of the dependent-pair orientation, counted by valgrind.

Wall-clock times on the 2-core project machine swing by up to 1.8 times from one half-hour
to the next, even when it is quiet; the number of instructions a run executes does not.
This script counts them (valgrind's cachegrind, one thread, hash seed and address layout
fixed) for:

* one pair at a time (six points, 20 % relief, the pairs of ``benchmarks/pair.py``) at the
  tolerances 1e-4, 1e-6 and 1e-10 mm, and the approximations each needs;
* a batch of 2,000 pairs at once (per pair);
* the parts of one approximation of a single pair: the reduction (8)-(13), the
  least-squares solution of (14), and, as the unit of them all, one numpy multiplication
  of six numbers by six.

Each count is the difference of a run that does the work once and one that does it six
times, divided by five: the start-up and the imports cancel. ``--code DIR`` counts the
code of another checkout (say ``git archive REV | tar -x -C DIR``) with this one's
interpreter, for a before/after pair of figures. About four minutes on the project machine.

    .venv/bin/python benchmarks/instructions.py [--code DIR]
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TOLERANCES = ("1e-4", "1e-6", "1e-10")
SINGLE = 20
"""The pairs oriented one at a time in a run (seeds 0 to 19)."""
BATCH = 2000

SETUP = """
import numpy as np
from jerie.approximate import least_squares
from jerie.pair import orient_pair
from jerie.parallax import Elements
from jerie.reduction import reduce
from jerie.settings import Settings
from jerie.synthetic import synthetic_pair
pairs = [synthetic_pair(seed=s, relief=0.2) for s in range({single})]
one = pairs[3]
x, y, xs, ys, f = (np.asarray(a, dtype=float) for a in (one.x, one.y, one.x_star,
                                                         one.y_star, one.f))
e = Elements(*(np.asarray(v) for v in one.elements))
r = reduce(xs, ys, x, *e, f)
p, b = r.y1 - y, x - r.x1
"""

WORK = {
    **{f"pair {t}": ("settings = Settings(tolerance={t})".format(t=t),
                     "for q in pairs: orient_pair(q.x, q.y, q.x_star, q.y_star, q.f, "
                     "settings=settings)", SINGLE) for t in TOLERANCES},
    "batch": (f"batch = synthetic_pair(seed=1, relief=0.2, n_models={BATCH})",
              "orient_pair(batch.x, batch.y, batch.x_star, batch.y_star, batch.f)", BATCH),
    "reduction (8)-(13)": ("", "reduce(xs, ys, x, *e, f)", 1),
    "least squares of (14)": ("", "least_squares(r.x1, r.y1, b, p, f)", 1),
    "six times six numbers": ("", "x * y", 1),
}
NEEDED = "valgrind and setarch are needed (Debian: apt-get install valgrind util-linux)"
REPEAT = 200
"""The calls of a part of an approximation counted at a time (a pair: its work once)."""


def child(name, times):
    """The work ``name`` done ``times`` times (the process valgrind counts)."""
    setup, statement, _ = WORK[name]
    scope = {}
    exec(SETUP.format(single=SINGLE) + setup, scope)
    repeat = 1 if name.startswith(("pair", "batch")) else REPEAT
    exec(compile(f"for _ in range({times * repeat}):\n    {statement}\n", name, "exec"), scope)


def count(name, times, code):
    """Instructions of a run of the work ``name`` done ``times`` times with ``code``."""
    env = dict(os.environ, PYTHONPATH=str(code), PYTHONHASHSEED="0", OPENBLAS_NUM_THREADS="1",
               OMP_NUM_THREADS="1")
    command = ["setarch", os.uname().machine, "-R", "valgrind", "--tool=cachegrind",
               "--cache-sim=no", "--cachegrind-out-file=/dev/null", sys.executable,
               __file__, "--child", name, str(times)]
    out = subprocess.run(command, env=env, capture_output=True, text=True, check=True).stderr
    return int(re.search(r"I\s+refs:\s+([\d,]+)", out).group(1).replace(",", ""))


def per_unit(name, code):
    """Instructions per pair (or per call of a part), and the approximations of a pair."""
    once, six = count(name, 1, code), count(name, 6, code)
    units = WORK[name][2] * (1 if name.startswith(("pair", "batch")) else REPEAT)
    return (six - once) / 5 / units


def approximations(code):
    """The mean number of increments a pair needs at each tolerance (the same pairs)."""
    script = (SETUP.format(single=SINGLE) + "for t in {t}:\n"
              "    s = Settings(tolerance=float(t))\n"
              "    print(np.mean([int(orient_pair(q.x, q.y, q.x_star, q.y_star, q.f, "
              "settings=s).iterations) for q in pairs]))").format(t=TOLERANCES)
    out = subprocess.run([sys.executable, "-P", "-c", script],    # -P: the code of PYTHONPATH
                         env=dict(os.environ, PYTHONPATH=str(code)), capture_output=True,
                         text=True, check=True)
    return dict(zip(TOLERANCES, map(float, out.stdout.split())))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--code", type=Path, default=ROOT,
                        help="the checkout whose jerie is counted (default: this one)")
    parser.add_argument("--child", nargs=2, help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.child:
        return child(args.child[0], int(args.child[1]))
    if not shutil.which("valgrind") or not shutil.which("setarch"):
        sys.exit(f"benchmarks/instructions.py: {NEEDED}")
    with ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
        counts = dict(zip(WORK, pool.map(lambda name: per_unit(name, args.code), WORK)))
    steps = approximations(args.code)
    print(f"Instructions counted by valgrind, code of {args.code}:")
    rows = [(f"one pair at a time, tolerance {t} mm", counts[f"pair {t}"],
             f"a pair ({steps[t]:.2f} increments a pair)") for t in TOLERANCES]
    rows.append((f"a batch of {BATCH:,} pairs at once", counts["batch"], "a pair"))
    rows += [(f"one {name}", counts[name], "") for name in
             ("reduction (8)-(13)", "least squares of (14)", "six times six numbers")]
    width = max(len(label) for label, _, _ in rows)
    for label, value, unit in rows:
        print(f"  {label + ':':<{width + 1}} {value:>11,.0f} {unit}".rstrip())


if __name__ == "__main__":
    main()
