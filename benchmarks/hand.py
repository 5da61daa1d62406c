"""Benchmark: the hand computation of one dependent pair, ``jerie sheet FILE --desk``, for
10 to 10,000 points.

Each run is the whole command in a fresh process: the desk-calculator computation with its
computing forms (every written quantity kept for the forms), the float64 run, and the
first-order bound of the effect of the rounding (:func:`jerie.hand.bound.rounding_bound`),
all printed. Measured per size: wall time, processor time (user + system of the child,
the steadier figure on a loaded machine) and peak memory (the maximum resident set of the
child process; both from ``os.wait4``), and beside it a peer measured in the same run: the
same command without ``--desk`` (the float64 forms alone). Printed: the figures, the desk
over the peer, and the exponent of a power-law fit of time and memory against the points
(1 = linear), of the totals and of what the run adds to the smallest one (the interpreter
and the libraries are some 100 MB and one second of every run).

Targets: 1,000 points under 60 s and 1 GiB, growth linear.

The point files are synthetic pairs (:func:`jerie.synthetic.synthetic_pair`, seed 1, 20 %
relief, the six points of section 4 and the others anywhere in the overlap, readings to
0.001 mm).

    .venv/bin/python benchmarks/hand.py               # 10, 100, 1000, 10000 points
    .venv/bin/python benchmarks/hand.py --sizes 10 100 1000
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from jerie.synthetic import synthetic_pair

SIZES = (10, 100, 1000, 10000)
TARGET_SECONDS = 60.0
TARGET_BYTES = 2**30


def point_file(n, directory):
    """A synthetic pair of ``n`` points written in the ``jerie pair`` format."""
    pair = synthetic_pair(seed=1, relief=0.2, extra_points=n - 6)
    path = Path(directory) / f"pair_{n}.csv"
    pair.write_csv(path, decimals=3)
    return path, pair.f


def measure(arguments):
    """(wall seconds, processor seconds, peak resident bytes) of ``python -m jerie`` with
    ``arguments``, in a fresh process whose output is discarded; raises on a non-zero
    exit."""
    start = time.perf_counter()
    process = subprocess.Popen([sys.executable, "-m", "jerie", *map(str, arguments)],
                               stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(process.pid, 0)
    seconds = time.perf_counter() - start
    process.returncode = os.waitstatus_to_exitcode(status)
    error = process.stderr.read().decode(errors="replace")
    process.stderr.close()
    if process.returncode != 0:
        raise RuntimeError(f"jerie {' '.join(map(str, arguments))}: exit "
                           f"{process.returncode}: {error.strip()}")
    return seconds, usage.ru_utime + usage.ru_stime, usage.ru_maxrss * 1024   # maxrss: kB


def exponent(sizes, values):
    """The exponent b of a least-squares fit values = a sizes**b (log-log)."""
    sizes, values = np.asarray(sizes, dtype=float), np.asarray(values, dtype=float)
    keep = values > 0
    if keep.sum() < 2:
        return float("nan")
    return float(np.polyfit(np.log(sizes[keep]), np.log(values[keep]), 1)[0])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=list(SIZES))
    args = parser.parse_args(argv)

    rows = []
    with tempfile.TemporaryDirectory(prefix="jerie-hand-") as tmp:
        print(f"{'':7} {'desk':^26} | {'float64 (peer)':^26} | {'desk / float64':^20}")
        print(f"{'points':>7} {'wall s':>8} {'cpu s':>8} {'MiB':>8} | {'wall s':>8} "
              f"{'cpu s':>8} {'MiB':>8} | {'cpu':>9} {'memory':>10}", flush=True)
        for n in args.sizes:
            path, f = point_file(n, tmp)
            desk = measure(["sheet", path, "--focal", f, "--desk"])
            peer = measure(["sheet", path, "--focal", f])
            rows.append((n, *desk))
            print(f"{n:7d} {desk[0]:8.1f} {desk[1]:8.1f} {desk[2] / 2**20:8.0f} | "
                  f"{peer[0]:8.1f} {peer[1]:8.1f} {peer[2] / 2**20:8.0f} | "
                  f"{desk[1] / peer[1]:9.1f} {desk[2] / peer[2]:10.2f}", flush=True)
    n, seconds, cpu, memory = (np.array([r[i] for r in rows], dtype=float) for i in range(4))
    print("\nGrowth with the points (power-law exponent, 1 = linear), desk run:")
    for label, values in (("wall time", seconds), ("processor time", cpu), ("memory", memory)):
        print(f"  {label:15} {exponent(n, values):5.2f}; beyond the smallest run "
              f"{exponent(n[1:], values[1:] - values[0]):5.2f}")
    if 1000 in args.sizes:
        i = list(args.sizes).index(1000)
        ok = seconds[i] < TARGET_SECONDS and memory[i] < TARGET_BYTES
        print(f"Target: 1,000 points under {TARGET_SECONDS:.0f} s and 1 GiB: measured "
              f"{seconds[i]:.1f} s ({cpu[i]:.1f} s of processor), "
              f"{memory[i] / 2**20:.0f} MiB: "
              f"{'met' if ok else 'NOT met'}")


if __name__ == "__main__":
    main()
