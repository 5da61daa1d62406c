"""Figures of the walkthrough: the missing Fig. 1 redrawn, the five y-parallax patterns
(notebook 02), what (14) neglects (notebook 04), the successive approximation (notebook 05)
and a formed strip in plan and profile (notebook 08).

Each function returns a matplotlib Figure (:func:`parallax_patterns` also a table); the
notebooks only call them.
"""

from __future__ import annotations

import numpy as np
import matplotlib as mpl
import matplotlib.pyplot as plt

from jerie.parallax import ELEMENTS, Elements, parallax_coefficients
from jerie.points import ROLE_SIGN
from jerie.projection import project

LABELS = {"omega": r"$d\omega$", "phi": r"$d\varphi$", "kappa": r"$d\kappa$",
          "by_bx": r"$d(b_y/b_x)$", "bz_bx": r"$d(b_z/b_x)$"}


def figure_1(f=152.0, base=92.0, d=80.0, photo_format=230.0):
    """A redrawing of the paper's Fig. 1 (missing from the transcription).

    Left: the camera in its standard position seen from the side: projection centre O at the
    origin, Z the depth (downward), the picture plane at distance f, a point P and its
    picture coordinate x = f X/Z, and the camera displaced by bx. Right: the two pictures of
    a dependent pair in plan (picture coordinates of the preceding picture, mm), their
    principal verticals, and the six points of section 4 with the paper's numbering.
    """
    fig, (side, plan) = plt.subplots(1, 2, figsize=(10, 4.6), gridspec_kw={"width_ratios": [1, 1.15]})
    # side view (X to the right, Z downward), units of the flying height
    H, X_P = 1.0, 0.45
    bx = 0.55
    plane = 0.16                                        # the picture, at depth f (scaled)
    for x0, name in ((0.0, "O"), (bx, r"O$'$")):
        side.plot([x0 - 0.16, x0 + 0.16], [plane, plane], color="0.3", lw=2)
        side.plot(x0, 0, "ko")
        side.annotate(name, (x0, 0), (x0 + 0.02, -0.04))
        side.plot([x0, X_P], [0, H], color="C0", lw=0.8)
        side.plot(x0 + (X_P - x0) * plane / H, plane, "C0.", ms=6)
    side.annotate("", (bx, 0.0), (0.0, 0.0), arrowprops=dict(arrowstyle="->", color="C3"))
    side.text(bx / 2, -0.05, r"$b_x$", color="C3", ha="center", va="bottom")
    side.plot(X_P, H, "C0o")
    side.text(X_P + 0.03, H, r"$P(X, Y, Z)$", va="center")
    side.plot([-0.3, 0.9], [H, H], color="0.6", lw=0.6, ls="--")
    side.annotate("", (-0.25, 0.3), (-0.25, 0.0), arrowprops=dict(arrowstyle="->"))
    side.text(-0.23, 0.3, "Z", va="top")
    side.annotate("", (0.3, 0.0), (0.0, 0.0), arrowprops=dict(arrowstyle="->"))
    side.text(0.3, 0.03, "X")
    side.text(-0.36, plane + 0.06, r"pictures, at distance $f$", fontsize=8)
    side.text(0.5, 0.55, r"$x = f\,X/Z$" "\n" r"$y = -f\,Y/Z$" "\n" r"$x^{(1)} = f\,(X - b_x)/Z$",
              fontsize=9)
    side.set_xlim(-0.4, 1.0)
    side.set_ylim(1.12, -0.15)
    side.set_aspect("equal")
    side.axis("off")
    side.set_title("The camera in its standard position, and displaced by $b_x$", fontsize=10)
    # plan of the overlap, coordinates of the preceding picture (mm)
    half = photo_format / 2
    for x0, name, colour in ((0.0, "preceding picture", "C0"), (base, "new picture", "C1")):
        plan.add_patch(plt.Rectangle((x0 - half, -half), photo_format, photo_format, fill=False,
                                     ec=colour, lw=1.2))
        plan.plot([x0, x0], [-half, half], color=colour, lw=0.6, ls=":")
        plan.text(x0, half + 6, name, color=colour, ha="center", fontsize=8)
    for i, sign in enumerate(ROLE_SIGN):
        x0 = base if i % 2 else 0.0
        plan.plot(x0, sign * d, "ko", ms=4)
        plan.annotate(str(i + 1), (x0, sign * d), (x0 + 4, sign * d + 4), fontsize=9)
    plan.annotate("", (0, -d), (0, 0), arrowprops=dict(arrowstyle="<->", color="C3"))
    plan.text(-4, -d / 2, "d", color="C3", ha="right")
    plan.annotate("", (base, -half - 10), (0, -half - 10), arrowprops=dict(arrowstyle="<->", color="C3"))
    plan.text(base / 2, -half - 20, r"$b = x - x^{*}$", color="C3", ha="center", fontsize=9)
    plan.set_xlim(-half - 10, base + half + 10)
    plan.set_ylim(-half - 30, half + 20)
    plan.set_aspect("equal")
    plan.set_xlabel("x (mm)")
    plan.set_ylabel("y (mm)")
    plan.set_title("The six points of section 4 (paper's numbering)", fontsize=10)
    fig.tight_layout()
    return fig


def parallax_patterns(f=152.0, flying_height=1500.0, base=92.0, step=0.01, grid=7,
                      photo_format=230.0):
    """The five y-parallax patterns: how each unknown moves picture points (quiver plots).

    For a change ``step`` of one element (radians, or a ratio), the exact forward chain
    (2)-(7) over flat terrain at the flying height moves each point of a grid on the new
    picture; the arrows show that displacement (x and y) and the colour its y part, the
    y-parallax that (14) predicts: x* kappa, x* y*/f phi, f (1 + y*^2/f^2) omega,
    y* b/f bz/bx, b by/bx. Returns (figure, table of the largest |dy| from the chain and
    from (14)).
    """
    import pandas as pd

    half = photo_format / 2 * 0.9
    x_star, y_star = np.meshgrid(np.linspace(-half, half, grid), np.linspace(-half, half, grid))
    Z = np.full_like(x_star, flying_height)
    bx = base * flying_height / f
    # object points seen at (x*, y*) by the new picture in its standard position
    X, Y = x_star * Z / f + bx, -y_star * Z / f
    b = np.full_like(x_star, base)
    zero = project(X, Y, Z, bx, 0.0, 0.0, 0.0, 0.0, 0.0, f)
    coefficients = parallax_coefficients(x_star, y_star, b, f)
    fig, grid_axes = plt.subplots(2, 3, figsize=(9.6, 6.6), sharex=True, sharey=True)
    axes = grid_axes.ravel()
    rows = []
    for ax, name in zip(axes, ELEMENTS):
        e = dict.fromkeys(ELEMENTS, 0.0)
        e[name] = step
        moved = project(X, Y, Z, bx, e["by_bx"] * bx, e["bz_bx"] * bx, e["omega"], e["phi"],
                        e["kappa"], f)
        dx, dy = moved.x_star - zero.x_star, moved.y_star - zero.y_star
        largest = max(np.hypot(dx, dy).max(), 1e-12)
        ax.quiver(x_star, y_star, dx, dy, dy, cmap="coolwarm", clim=(-largest, largest),
                  angles="xy", scale_units="xy", scale=largest / 28, width=0.007, pivot="mid")
        ax.set_title(LABELS[name] + f" = {step:g}", fontsize=10)
        ax.set_aspect("equal")
        ax.set_xlim(-half * 1.3, half * 1.3)
        ax.set_ylim(-half * 1.3, half * 1.3)
        ax.grid(False)
        linear = getattr(coefficients, name) * step
        rows.append({"element": name, "largest |dy| chain (mm)": np.abs(dy).max(),
                     "largest |dy| (14) (mm)": np.abs(linear).max(),
                     "largest difference (mm)": np.abs(dy - linear).max()})
    for ax in grid_axes[:, 0]:
        ax.set_ylabel("y* (mm)")
    for ax in grid_axes[-1]:
        ax.set_xlabel("x* (mm)")
        ax.xaxis.set_tick_params(labelbottom=True)
    key = axes[-1]
    key.axis("off")
    key.text(0.05, 0.5, "Each arrow: how far a point of\nthe new picture moves (enlarged,\n"
             "each panel to its own scale).\n\nColour: the y part of the move,\n"
             "the y-parallax (red +, blue -).", transform=key.transAxes, fontsize=9,
             va="center")
    fig.suptitle("How a small change of each element moves the points of the new picture",
                 fontsize=11)
    fig.tight_layout()
    return fig, pd.DataFrame(rows)


# ---------------------------------------------------------------------------------------
# Figures of notebooks 04, 05 and 08
# ---------------------------------------------------------------------------------------

def neglected_terms(grid, growth, base=92.0, d=80.0):
    """What (14) neglects: a map over the overlap, and its growth with the elements.

    ``grid`` a result of :func:`classroom.symbolic.parallax_over_picture`, ``growth``
    one of :func:`classroom.symbolic.growth_with_size`. Left: exact y-parallax less
    (14) over the overlap of the new picture (mm), the six points of section 4 marked.
    Right: the largest neglected part against the size of the elements, log-log, with the
    third-order remainder and the reading unit 0.001 mm.
    """
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4.2),
                                      gridspec_kw={"width_ratios": [1, 1.25]})
    diff = grid["exact"] - grid["first"]
    lim = np.abs(diff).max()
    mesh = left.pcolormesh(grid["x_star"], grid["y_star"], diff, cmap="coolwarm",
                           vmin=-lim, vmax=lim, shading="gouraud", rasterized=True)
    fig.colorbar(mesh, ax=left, label="exact p less (14) (mm)", shrink=0.9)
    xs = np.array([-base, 0.0, -base, 0.0, -base, 0.0])
    ys = np.array([0.0, 0.0, d, d, -d, -d])
    left.plot(xs, ys, "ko", ms=4)
    for i, (u, v) in enumerate(zip(xs, ys)):
        left.annotate(str(i + 1), (u, v), (u + 3, v + 4), fontsize=8)
    left.set_aspect("equal")
    left.set_xlabel("x* (mm)")
    left.set_ylabel("y* (mm)")
    left.grid(False)
    left.set_title("Neglected part over the overlap, elements 0.02", fontsize=10)
    cols = list(growth.columns)
    size = growth[cols[0]]
    for col, style, label in ((cols[2], "o-", "exact less (14): second order"),
                              (cols[3], "s-", "less the second-order terms too")):
        right.loglog(size, growth[col], style, ms=4, label=label)
    right.loglog(size, growth[cols[1]], "^--", ms=4, color="0.5", label="the parallax (14) itself")
    right.axhline(0.001, color="C3", lw=0.8, ls=":")
    right.text(size.iloc[-1], 0.0006, "0.001 mm, the reading unit", color="C3", fontsize=8,
               ha="right", va="top")
    right.xaxis.set_minor_formatter(mpl.ticker.NullFormatter())
    right.set_xticks(list(size), [f"{v:g}" for v in size])
    right.set_xlabel("every element (rad, or ratio)")
    right.set_ylabel("largest over the overlap (mm)")
    right.legend(fontsize=8, loc="upper left")
    right.set_title("Growth with the size of the elements", fontsize=10)
    fig.tight_layout()
    return fig


def convergence(results, tolerance=None, title=None):
    """The successive approximation: largest remaining |y-parallax| after each one.

    ``results``: a dict method -> :class:`jerie.pair.PairResult`. A log-scale line per
    method; ``tolerance`` (mm) drawn as a line when given.
    """
    fig, ax = plt.subplots(figsize=(6.4, 3.8))
    markers = {"flat": "o-", "mountain": "s-", "general": "^-"}
    for method, result in results.items():
        h = result.history
        ax.semilogy(h["iteration"], h["max_abs_p"], markers.get(method, "o-"), ms=4,
                    label=f"{method} ({int(result.iterations)} increments)")
    if tolerance is not None:
        ax.axhline(tolerance, color="C3", lw=0.8, ls=":")
        ax.text(0, tolerance * 1.3, f"{tolerance:g} mm", color="C3", fontsize=8)
    ax.set_xlabel("approximation (increments added)")
    ax.set_ylabel("largest |p| left (mm)")
    ax.legend(fontsize=9)
    ax.set_title(title or "Remaining y-parallaxes, approximation after approximation",
                 fontsize=10)
    fig.tight_layout()
    return fig


def strip_plan_profile(strip, truth=None):
    """A formed strip in plan and in profile: projection centres and points.

    ``strip`` a :class:`jerie.strip.Strip`. Plan: X, Y of the points (coloured by the
    first model that holds them) and of the projection centres (triangles, named).
    Profile: heights along X (height above the control datum = -h0 - Z), the centres
    above the points. With ``truth`` (a synthetic strip) the true heights of the points
    are drawn too (the truth fitted onto the strip by a similarity).
    """
    pts = strip.points
    centres = np.asarray(strip.centres, dtype=float)
    h0 = float(strip.h0) if strip.h0 is not None else 0.0
    first_model = {}
    for k, m in enumerate(strip.models):
        for i in m.points:
            first_model.setdefault(strip.point_names[i], k)
    colour = [f"C{first_model.get(n, 0) % 10}" for n in pts["point"]]
    fig, (plan, profile) = plt.subplots(2, 1, figsize=(9, 7),
                                        gridspec_kw={"height_ratios": [1.3, 1]}, sharex=True)
    plan.scatter(pts["X"], pts["Y"], c=colour, s=14, zorder=3)
    plan.plot(centres[:, 0], centres[:, 1], "k^-", ms=7, lw=0.8, zorder=4)
    for name, (u, v, _) in zip(strip.photo_names, centres):
        plan.annotate(name, (u, v), (u + 40, v + 60), fontsize=8)
    plan.set_ylabel("Y (m)")
    plan.set_aspect("equal", adjustable="datalim")
    plan.set_title("Plan: projection centres (triangles) and points, coloured by model",
                   fontsize=10)
    height = -h0 - pts["Z"].to_numpy()
    profile.scatter(pts["X"], height, c=colour, s=14, zorder=3, label="points (strip)")
    profile.plot(centres[:, 0], -h0 - centres[:, 2], "k^-", ms=7, lw=0.8, label="centres")
    if truth is not None:
        from .numeric import similarity_fit

        index = {n: i for i, n in enumerate(truth.point_names)}
        rows = [index[n] for n in pts["point"]]
        found = np.r_[pts[["X", "Y", "Z"]].to_numpy(), centres]
        level = np.r_[truth.P[rows], truth.centres]
        s, R, t, _ = similarity_fit(level, found)
        fitted = s * truth.P[rows] @ R.T + t
        order = np.argsort(fitted[:, 0])
        profile.plot(fitted[order, 0], -h0 - fitted[order, 2], color="0.6", lw=0.8,
                     zorder=1, label="terrain (truth)")
    profile.set_xlabel("X along the strip (m)")
    profile.set_ylabel("height above datum (m)")
    profile.legend(fontsize=8, loc="center right", ncol=3, bbox_to_anchor=(1.0, 0.55))
    profile.set_title("Profile: heights along the strip", fontsize=10)
    fig.tight_layout()
    return fig


def three_photographs(photo_format=230.0, overlap=0.60, d=80.0):
    """Three consecutive photographs of a strip in plan, and the six points of section 4 of
    both their models (notebook 01).

    ``photo_format`` the side of the square picture (mm), ``overlap`` the forward overlap,
    ``d`` the ordinate of points 3, 4 (+d) and 5, 6 (-d), mm. The pictures follow each
    other at the picture base b = (1 - overlap) ``photo_format`` (a small vertical offset
    only separates their frames); each principal vertical (dotted) carries three points
    that serve both models: 2, 4, 6 of the model before (red numbers, left of a point) and
    1, 3, 5 of the model after (purple, right). The triple overlap is shaded.
    """
    s, b = photo_format, (1 - overlap) * photo_format
    fig, ax = plt.subplots(figsize=(6.4, 3.4))
    colours = ["tab:blue", "tab:orange", "tab:green"]
    for k in range(3):                      # photographs 1, 2, 3 along the flight line
        x0, dy = k * b, (k - 1) * 4.0       # small vertical offset only to separate the frames
        ax.add_patch(plt.Rectangle((x0 - s / 2, -s / 2 + dy), s, s, fill=False,
                                   ec=colours[k], lw=1.4, label=f"photograph {k + 1}"))
        ax.plot(x0, 0, "+", color=colours[k], ms=10, mew=1.5)
        ax.plot([x0, x0], [-s / 2 + dy, s / 2 + dy], ":", color=colours[k], lw=0.8)
    ax.axvspan(2 * b - s / 2, s / 2, color="0.85", zorder=0, label="triple overlap")
    # points of model 1 (photographs 1-2) and model 2 (photographs 2-3)
    for m, (x_left, x_right) in enumerate([(0.0, b), (b, 2 * b)], start=1):
        colour = "tab:red" if m == 1 else "tab:purple"
        dx = -9 if m == 1 else 4            # model 1 numbered left of a point, model 2 right
        for (n_left, n_right), y in zip([(1, 2), (3, 4), (5, 6)], [0.0, d, -d]):
            for n, x in ((n_left, x_left), (n_right, x_right)):
                ax.plot(x, y, "o", color="k", ms=4)
                ax.annotate(str(n), (x, y), xytext=(dx, 4), textcoords="offset points",
                            fontsize=8, color=colour)
    ax.set_aspect("equal")
    ax.set_xlim(-s / 2 - 10, 2 * b + s / 2 + 10)
    ax.set_ylim(-s / 2 - 12, s / 2 + 12)
    ax.set_xlabel("x along the flight line (mm in the picture)")
    ax.set_ylabel("y (mm)")
    ax.set_title(f"Three photographs at {overlap * 100:g} % overlap; points of model 1 (red), "
                 f"model 2 (purple)")
    ax.grid(False)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.22), ncol=4, fontsize=8)
    return fig
