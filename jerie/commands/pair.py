"""``jerie pair FILE.csv --focal F``: orient one dependent pair (section 12, eqs 8-18)."""

from __future__ import annotations

import json
import math

import numpy as np

from ..errors import GeometryError, NotConverged
from ..io import read_pair
from ..pair import DIVERGED_MM, METHODS, orient_pair
from ..parallax import ELEMENTS
from ..points import assign_roles
from ..rotation import to_wolf
from . import options

CONVENTIONS = ("jerie", "wolf")


def add_parser(sub):
    p = sub.add_parser(
        "pair", help="orient one dependent pair from y-parallaxes",
        description=(
            "Orient the new (right) picture of a dependent pair against the already oriented "
            "(left) one by successive approximation (section 12). FILE.csv has the header "
            "point,x_left,y_left,x_right,y_right (mm): the corrected coordinates of the left "
            "picture and the measured coordinates of the right one; an optional column "
            "gruber (1-6) gives the roles of the six points of section 4 (otherwise they are "
            "assigned by nearest ideal position)."),
        epilog="Exit status: 0 converged, 2 bad input, 3 no convergence (or remaining "
               "y-parallaxes above --max-parallax).")
    p.add_argument("file", metavar="FILE.csv", type=options.input_file,
                   help="the pair's picture coordinates (mm; - reads standard input)")
    add_orientation_options(p)
    p.add_argument("--bx", type=options.base_component, metavar="BX",
                   help="base component bx (any unit): also print by and bz in that unit")
    p.add_argument("--convention", choices=CONVENTIONS, default="jerie",
                   help="convention of the printed elements: Jerie's, or Wolf & Dewitt's "
                        "(omega, kappa, by, bz change sign)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)
    return p


MAX_PARALLAX_MM = 0.02
"""Default of --max-parallax: four times the 5 micrometre precision of a stereocomparator."""


def add_orientation_options(parser, what="the pair"):
    """The options of pair and strip: --focal, --method, --tolerance, --max-iterations,
    --max-parallax (section 12's "required tolerances" of the remaining y-parallaxes)."""
    parser.add_argument("--focal", type=options.focal, required=True, metavar="F",
                        help="principal distance f in mm")
    parser.add_argument("--method", choices=METHODS, default="general",
                        help="approximate elements by flat terrain (15), mountainous terrain "
                             "(18), or least squares of (14) over all points (default: general)")
    parser.add_argument("--tolerance", type=options.tolerance, default=1e-4, metavar="MM",
                        help=f"stop the approximation of {what} when no y-parallax changes by "
                             f"more than this (mm; default 0.0001)")
    parser.add_argument("--max-iterations", type=options.max_iterations, default=50,
                        metavar="N",
                        help=f"give up on {what} after N approximations (default 50)")
    parser.add_argument(
        "--max-parallax", type=options.max_parallax, default=MAX_PARALLAX_MM, metavar="MM",
        help="the required tolerance of the remaining y-parallaxes (section 12): a larger "
             "one after the approximation has settled is a blunder in the readings or a "
             f"false fixed point, exit status 3 (mm; default {MAX_PARALLAX_MM:g})")


def orient_file(args):
    """Read the file and orient the pair as the arguments say.

    Returns
    -------
    (PairInput, roles or None, PairResult)

    Raises
    ------
    InputError, GeometryError
        A bad file (:func:`jerie.io.read_pair`), a tolerance finer than float64 resolves
        for it, degenerate geometry (the message starts with the file name).
    """
    data = read_pair(args.file, method=args.method)
    options.check_resolution(data.path, args, data.x, data.y, data.x_star, data.y_star)
    roles = None
    try:
        if args.method != "general":
            roles = data.roles if data.roles is not None else assign_roles(
                data.x, data.y, data.x_star, data.y_star, where=data.path)
        result = orient_pair(data.x, data.y, data.x_star, data.y_star, args.focal,
                             method=args.method, roles=roles, tolerance=args.tolerance,
                             max_iterations=args.max_iterations,
                             max_parallax=args.max_parallax)
    except GeometryError as error:
        raise in_file(error, data, roles) from None
    return data, roles, result


def in_file(error, data, roles=None):
    """The GeometryError of a pair file: its message prefixed with the file name, and
    for a point of section 4 (``error.role``) with the point's name and line.

    Parameters
    ----------
    error : GeometryError
        As raised by :func:`jerie.pair.orient_pair` or :func:`jerie.points.assign_roles`.
    data : jerie.io.PairInput
    roles : array of the rows of points 1..6 of section 4, or None
    """
    message = str(error)
    role = getattr(error, "role", None)
    if role is not None and roles is not None:          # name the point and its line
        row = int(roles[role - 1])
        prefix = f"point {role} of section 4"
        message = (f"{data.path}:{data.lines[row]}: point {data.points[row]!r} ({prefix})"
                   + message[len(prefix):])
    elif not message.startswith(data.path):
        message = f"{data.path}: {message}"
    return GeometryError(message)


def finite(value):
    """A float for JSON: NaN and infinities (a run-away approximation) become None."""
    value = float(value)
    return value if math.isfinite(value) else None


def not_converged_message(where, result):
    """The one line of a pair (or model) that did not converge: the largest |p| (mm) of
    the last three approximations, and whether the approximation ran away."""
    largest = np.asarray(result.history["max_abs_p"], dtype=float)
    last = ", ".join(f"{v:.3g}" for v in largest[-3:])
    iterations = int(np.asarray(result.iterations).reshape(-1)[0])
    runaway = not np.isfinite(largest[-1]) or largest[-1] > DIVERGED_MM
    how = ("the approximation ran away (diverged)" if runaway
           else "the approximation did not converge")
    return (f"{where}: {how} in {iterations} iterations; largest |p| (mm) in the last "
            f"iterations: {last}")


def above_tolerance_message(where, result, points, max_parallax):
    """The one line of a pair (or model) that settled with a remaining y-parallax above the
    required tolerance: the point, its parallax, and what it means."""
    p = np.asarray(result.parallaxes, dtype=float).reshape(-1)
    worst = int(np.argmax(np.abs(p)))
    return (f"{where}: the approximation settled, but the remaining y-parallax at point "
            f"{points[worst]!r} is {p[worst]:.4f} mm, above --max-parallax {max_parallax:g} "
            f"mm: a blunder in the readings, or wrong elements at a false fixed point of the "
            f"approximation (more points, or the general method, may help)")


def report(args, data, result):
    """The JSON object of a pair's result (elements in the chosen convention)."""
    elements = to_wolf(result.elements) if args.convention == "wolf" else result.elements
    out = {"convention": args.convention, "method": args.method,
           "iterations": int(result.iterations), "converged": bool(result.converged),
           "within_tolerance": bool(result.within_tolerance), "max_parallax": args.max_parallax}
    out.update({name: finite(value) for name, value in zip(ELEMENTS, elements)})
    if args.bx is not None:
        out["bx"] = args.bx
        out["by"] = finite(float(elements.by_bx) * args.bx)
        out["bz"] = finite(float(elements.bz_bx) * args.bx)
    out["points"] = [{"point": point, "y_parallax": finite(p)}
                     for point, p in zip(data.points, result.parallaxes)]
    out["history"] = history_records(result)
    return out


def history_records(result):
    """The history of the approximation as JSON records (non-finite values as None)."""
    return [{key: (int(value) if key in ("iteration", "model") else finite(value))
             for key, value in row.items()}
            for row in result.history.to_dict(orient="records")]


def _text(args, data, roles, result, out):
    lines = [f"Dependent pair {data.path}: method {args.method}, f = {args.focal:g} mm, "
             f"convention {args.convention}", "", "Successive approximation (section 12):"]
    history = result.history.copy()
    lines.append(history.to_string(index=False, float_format=lambda v: f"{v:.7f}"))
    lines += ["", "Elements:"]
    units = {"omega": "rad", "phi": "rad", "kappa": "rad", "by_bx": "", "bz_bx": ""}
    for name in ELEMENTS:
        lines.append(f"  {name:6s} = {_number(out[name], 9)} {units[name]}")
    if args.bx is not None:
        for name in ("bx", "by", "bz"):
            lines.append(f"  {name:6s} = {_number(out[name], 6)}")
    role_of = {} if roles is None else {int(r): i + 1 for i, r in enumerate(roles)}
    lines += ["", "Final y-parallaxes (mm):"]
    for i, entry in enumerate(out["points"]):
        tag = f"  (point {role_of[i]} of section 4)" if i in role_of else ""
        lines.append(f"  {entry['point']:>8s} {_number(entry['y_parallax'], 6)}{tag}")
    state = "converged" if out["converged"] else "NOT converged"
    lines.append(f"\n{state} after {out['iterations']} approximations "
                 f"(tolerance {args.tolerance:g} mm)")
    return "\n".join(lines)


def _number(value, decimals):
    return f"{value: .{decimals}f}" if value is not None else "  nan"


def run(args):
    """Orient the pair and print it (text or JSON); exit status 3 if it did not converge."""
    data, roles, result = orient_file(args)
    out = report(args, data, result)
    if args.json:
        print(json.dumps(out, indent=2, allow_nan=False))
    else:
        print(_text(args, data, roles, result, out))
    if not out["converged"]:
        raise NotConverged(not_converged_message(data.path, result), result)
    if not out["within_tolerance"]:
        raise NotConverged(above_tolerance_message(data.path, result, data.points,
                                                   args.max_parallax), result)
    return 0
