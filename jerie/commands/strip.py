"""``jerie strip PHOTOS.csv --focal F --control CONTROL.csv``: form a strip (sections 8-12)."""

from __future__ import annotations

import json
import warnings

import numpy as np

from ..errors import JerieWarning, NotConverged
from ..io import read_control, read_photos
from ..pair import PairResult
from ..strip import LEVELLINGS, form_strip
from . import options
from .pair import add_orientation_options, history_records


def add_parser(sub):
    p = sub.add_parser(
        "strip", help="form a strip: dependent pairs model after model, scale transfer, "
                      "strip coordinates, absolute orientation of the first model",
        description=(
            "Orient a strip of photographs by dependent pairs (section 12): the first model "
            "with its first picture at zero, scaled by spatial distances between control "
            "points and levelled by Phi, Omega, h0 from their heights (21); every following "
            "picture oriented against the preceding one reduced with its final elements, bx "
            "by scale transfer (19), model coordinates (20), strip coordinates (section 11). "
            "PHOTOS.csv has the header photo,point,x,y (mm), a line per point and "
            "photograph; the strip order is the order in which photographs first appear. "
            "CONTROL.csv has the header point,X,Y,Z (metres, Z the height); only control "
            "points of the first model are used."),
        epilog="Exit status: 0 done, 2 bad input, 3 a model did not converge (or kept "
               "remaining y-parallaxes above --max-parallax).")
    p.add_argument("file", metavar="PHOTOS.csv", type=options.input_file,
                   help="picture coordinates (mm) of every point on every photograph (- reads "
                        "standard input)")
    add_orientation_options(p, what="a model")
    p.add_argument("--control", required=True, metavar="CONTROL.csv", type=options.input_file,
                   help="ground coordinates of control points: point,X,Y,Z (m, Z the height)")
    p.add_argument("--levelling", choices=LEVELLINGS, default="exact",
                   help="apply the model rotation Phi, Omega exactly (default) or once to "
                        "first order as (21) prints it")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)
    return p


def form_file(args):
    """Read the files and form the strip as the arguments say.

    Returns
    -------
    Strip

    Raises
    ------
    InputError, GeometryError
        Bad options or files, too few common or control points, degenerate geometry.
    NotConverged
        A model did not converge (its photographs in ``model``, its PairResult in
        ``result``).
    """
    photos = read_photos(args.file)
    options.check_resolution(photos.path, args, photos.frame["x"], photos.frame["y"])
    control = read_control(args.control)
    strip = form_strip(photos.frame, args.focal, control.frame, method=args.method,
                       tolerance=args.tolerance, max_iterations=args.max_iterations,
                       levelling=args.levelling, source=photos.path,
                       control_source=control.path, max_parallax=args.max_parallax)
    for message in strip.warnings:
        warnings.warn(message, JerieWarning, stacklevel=2)
    return strip


def _text(args, strip, out):
    a = out["absolute"]
    lines = [f"Strip {args.file}: {len(strip.photo_names)} photographs, "
             f"{len(strip.models)} models, method {args.method}, f = {args.focal:g} mm",
             "", f"System: {strip.system}.", "",
             "First model (section 12): "
             f"approximate bx = {a['bx0']:g}, scale from spatial distances = {a['scale']:.9f}",
             f"  Phi = {a['Phi']: .9f} rad, Omega = {a['Omega']: .9f} rad, h0 = {a['h0']:.4f} m "
             f"({a['levelling']} rotation, {a['iterations']} height adjustments)",
             "  residual heights v of the control points (m):"]
    for c in a["control"]:
        lines.append(f"    {c['point']:>10s} {c['v']: .4f}")
    models = strip.models_table
    lines += ["", "Models (bx, by, bz in metres, strip system):",
              models.to_string(index=False, float_format=lambda v: f"{v:.4f}")]
    lines += ["", "Photographs (projection centres, m; elements, rad):",
              strip.photos.to_string(index=False, float_format=lambda v: f"{v:.6f}")]
    lines += ["", "Strip coordinates (m; mean over the models holding a point, spread the "
                  "largest distance of a model's value from it):",
              strip.points.to_string(index=False, float_format=lambda v: f"{v:.4f}")]
    return "\n".join(lines)


def _clean(value):
    """Plain Python numbers for json (numpy scalars to float/int)."""
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_clean(v) for v in value]
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    return value


def not_converged_report(error):
    """The JSON object of a strip whose model did not converge: that model and its history."""
    out = {"converged": False, "message": str(error)}
    if error.model is not None:
        out["model"] = {"left": error.model[0], "right": error.model[1]}
    if isinstance(error.result, PairResult):
        out["iterations"] = int(np.asarray(error.result.iterations).reshape(-1)[0])
        out["history"] = history_records(error.result)
    return out


def run(args):
    """Form the strip and print it (text or JSON); exit status 3 if a model did not
    converge (with ``--json``, a JSON object with ``converged: false`` and its history)."""
    try:
        strip = form_file(args)
    except NotConverged as error:
        if args.json:
            print(json.dumps(not_converged_report(error), indent=2, allow_nan=False))
        raise
    out = _clean(strip.to_dict())
    if args.json:
        print(json.dumps(out, indent=2))
    else:
        print(_text(args, strip, out))
    return 0
