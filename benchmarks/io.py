"""Benchmark: reading the measurement files, 1,000 to 200,000 lines.

Prints, for ``jerie.io.read_pair`` (the ``jerie pair`` and ``jerie sheet`` format) and
``jerie.io.read_photos`` (the ``jerie strip`` PHOTOS format), the time and lines per second
at several sizes, beside a peer measured in the same run on the same file: a plain
``pandas.read_csv`` of it (no checks at all), and the ratio of the two. Also the time to
refuse ``/dev/zero`` (an endless file of NUL bytes) and an endless line without line ends,
which must not depend on the file's length: the reader looks at a bounded first part.

Target on the 2-core project machine: 200,000 pair lines read in under 2 s.

    .venv/bin/python benchmarks/io.py [--sizes 1000 10000 200000] [--no-refusals]

The readers before vectorization (commit af769c6), for comparison (``--no-refusals``: they
read ``/dev/zero`` without bound)::

    mkdir -p /tmp/jerie-old && git archive af769c6 jerie | tar -x -C /tmp/jerie-old
    PYTHONPATH=/tmp/jerie-old .venv/bin/python benchmarks/io.py --sizes 200000 --no-refusals
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd

import jerie
from jerie.errors import InputError
from jerie.io import read_pair, read_photos

SIZES = (1_000, 10_000, 50_000, 200_000)


def best_of(function, repeats=3, at_least=0.3):
    """The fastest of at least ``repeats`` runs (more for short ones), in seconds."""
    times = []
    while len(times) < repeats or sum(times) < at_least:
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)


def pair_file(path, n, seed=0):
    """A pair file of ``n`` points: plausible picture coordinates (mm), roles 1-6 given."""
    rng = np.random.default_rng(seed)
    x = rng.uniform(-10.0, 100.0, n)
    y = rng.uniform(-100.0, 100.0, n)
    frame = pd.DataFrame({"point": np.arange(1, n + 1), "x_left": x, "y_left": y,
                          "x_right": x - 90.0 + rng.normal(0, 0.5, n),
                          "y_right": y + rng.normal(0, 0.5, n),
                          "gruber": [str(r) for r in range(1, 7)] + [""] * (n - 6)})
    frame.to_csv(path, index=False, float_format="%.4f")


def photos_file(path, n, per_photo=1_000, seed=0):
    """A PHOTOS file of ``n`` lines: ``per_photo`` points a photograph, neighbours sharing
    half their points (so that every (photograph, point) is unique)."""
    rng = np.random.default_rng(seed)
    line = np.arange(n)
    photo = line // per_photo
    point = photo * (per_photo // 2) + line % per_photo
    frame = pd.DataFrame({"photo": 100 + photo, "point": point,
                          "x": rng.uniform(-110.0, 110.0, n), "y": rng.uniform(-110.0, 110.0, n)})
    frame.to_csv(path, index=False, float_format="%.4f")


def refusal_time(path):
    """Seconds until the reader refuses ``path`` (and the message), or (None, why not)."""
    start = time.perf_counter()
    try:
        read_pair(path)
    except InputError as error:
        return time.perf_counter() - start, str(error)
    return None, "accepted"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=SIZES)
    parser.add_argument("--no-refusals", action="store_true",
                        help="do not time the refusal of /dev/zero and of an endless line")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as folder:
        print(f"jerie from {Path(jerie.__file__).parent}")
        print(f"{'reader':>11s} {'lines':>8s} {'time (s)':>9s} {'lines/s':>10s} "
              f"{'pandas (s)':>10s} {'ratio':>6s}")
        for name, make, reader in (("read_pair", pair_file, read_pair),
                                   ("read_photos", photos_file, read_photos)):
            for n in args.sizes:
                path = Path(folder) / f"{name}-{n}.csv"
                make(path, n)
                ours = best_of(lambda: reader(path))
                peer = best_of(lambda: pd.read_csv(path))
                print(f"{name:>11s} {n:8d} {ours:9.3f} {n / ours:10.0f} {peer:10.3f} "
                      f"{ours / peer:6.1f}")
        if args.no_refusals:
            return
        print()
        endless = Path(folder) / "one-line.csv"
        endless.write_bytes(b"point,x_left,y_left,x_right,y_right" + b"1" * 50_000_000)
        for what, path in (("/dev/zero", "/dev/zero"),
                           ("a 50 MB file without line ends", endless)):
            if not os.path.exists(path):
                print(f"{what}: not on this machine")
                continue
            seconds, message = refusal_time(path)
            took = "not refused" if seconds is None else f"refused in {seconds:.4f} s"
            print(f"{what}: {took}: {message}")


if __name__ == "__main__":
    main()
