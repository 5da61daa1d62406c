"""Benchmark of the dependent-pair orientation: per-pair speed and batched throughput.

Prints, measured in the same run on the same noise-free synthetic pairs (six points, 20 %
relief):

1. time per pair of the general method (least squares of (14), section 12 iteration)
   against a rigorous coplanarity solution with scipy.optimize.least_squares, at the same
   accuracy: for each accuracy level the scipy tolerance is the loosest of a ladder whose
   element errors are no larger than the general method's on the same pairs;
2. the throughput of orienting 10,000 pairs along a batch axis, in blocks of
   ``jerie.pair.BLOCK`` models (the default) and, as its peer, all at once.

Targets on the 2-core project machine: at least 10 times faster per pair than scipy, at
least 100,000 pairs per second batched. Run: ``.venv/bin/python benchmarks/pair.py``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from scipy.optimize import least_squares

from jerie import pair as pair_module
from jerie.pair import orient_pair
from jerie.rigorous import coplanarity_residuals
from jerie.settings import Settings
from jerie.synthetic import synthetic_pair

XTOL_LADDER = (1e-1, 1e-2, 1e-3, 1e-4, 1e-6, 1e-8, 1e-10, 1e-12)


def best_time(function, repeat):
    """The fastest of ``repeat`` runs of ``function()`` in seconds, and its last value."""
    best, value = np.inf, None
    for _ in range(repeat):
        start = time.perf_counter()
        value = function()
        best = min(best, time.perf_counter() - start)
    return best, value


def jerie_general(pairs, tolerance):
    return [orient_pair(p.x, p.y, p.x_star, p.y_star, p.f,
                        settings=Settings(tolerance=tolerance)).elements.stack()
            for p in pairs]


def scipy_coplanarity(pairs, xtol):
    return [least_squares(coplanarity_residuals, np.zeros(5),
                          args=(p.x, p.y, p.x_star, p.y_star, p.f),
                          xtol=xtol, ftol=1e-15, gtol=1e-15).x for p in pairs]


def error(pairs, solutions):
    return max(np.abs(s - p.elements.stack()).max() for p, s in zip(pairs, solutions))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--pairs", type=int, default=50, help="pairs timed one at a time")
    parser.add_argument("--batch", type=int, default=10_000, help="pairs in the batch")
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args(argv)

    pairs = [synthetic_pair(seed=s, relief=0.2) for s in range(args.pairs)]
    print(f"Per pair ({args.pairs} noise-free pairs, six points, 20 % relief, one at a time):")
    print(f"{'tolerance mm':>12} {'error rad':>10} {'jerie ms':>9} | {'scipy xtol':>10} "
          f"{'error rad':>10} {'scipy ms':>9} | ratio")
    ratios = []
    for tolerance in (1e-4, 1e-6, 1e-10):
        t_jerie, ours = best_time(lambda: jerie_general(pairs, tolerance), args.repeat)
        e_jerie = error(pairs, ours)
        for xtol in XTOL_LADDER:
            theirs = scipy_coplanarity(pairs, xtol)
            if error(pairs, theirs) <= e_jerie:
                break
        t_scipy, theirs = best_time(lambda: scipy_coplanarity(pairs, xtol), args.repeat)
        ratio = t_scipy / t_jerie
        ratios.append(ratio)
        print(f"{tolerance:12.0e} {e_jerie:10.1e} {1e3 * t_jerie / len(pairs):9.3f} | "
              f"{xtol:10.0e} {error(pairs, theirs):10.1e} {1e3 * t_scipy / len(pairs):9.3f} | "
              f"{ratio:5.1f}x")

    batch = synthetic_pair(seed=1, relief=0.2, n_models=args.batch)
    t_batch, result = best_time(lambda: orient_pair(batch.x, batch.y, batch.x_star,
                                                    batch.y_star, batch.f), args.repeat)
    e_batch = np.abs(result.elements.stack() - batch.elements.stack()).max()
    blocks = (f"{pair_module.BLOCK:,} at a time" if args.batch > pair_module.BLOCK
              else "at once (no more than a block)")
    print(f"\nBatched: {args.batch:,} pairs (tolerance 1e-4 mm), {blocks}: {t_batch:.3f} s, "
          f"{args.batch / t_batch:,.0f} pairs per second; all converged: "
          f"{bool(result.converged.all())}, largest element error {e_batch:.1e} rad")
    if args.batch > pair_module.BLOCK:
        block = pair_module.BLOCK
        pair_module.BLOCK = args.batch              # the peer: the whole batch at once
        t_whole, _ = best_time(lambda: orient_pair(batch.x, batch.y, batch.x_star,
                                                   batch.y_star, batch.f), args.repeat)
        pair_module.BLOCK = block
        print(f"         the same {args.batch:,} all at once: {t_whole:.3f} s, "
              f"{args.batch / t_whole:,.0f} pairs per second ({t_whole / t_batch:.2f} times "
              f"the time in blocks)")
    print(f"\nTargets: >= 10x scipy per pair (measured {min(ratios):.1f}x to {max(ratios):.1f}x), "
          f">= 100,000 pairs/s batched (measured {args.batch / t_batch:,.0f})")


if __name__ == "__main__":
    main()
