"""The first model of the built-in worked example as a dependent pair, read here from the
strip's observations (photographs 101 and 102), for the tests of the live notebooks."""

from __future__ import annotations

from jerie.hand.example import worked_strip
from jerie.points import assign_roles


def first_model():
    """{"x", "y", "xs", "ys": the readings (mm), "roles": the six points of section 4,
    "points": the names}: the points both photographs hold, in the order of the first."""
    _, observations, _ = worked_strip()
    left = observations[observations["photo"] == "101"].set_index("point")
    right = observations[observations["photo"] == "102"].set_index("point")
    points = [p for p in left.index if p in right.index]
    x, y = left.loc[points, "x"].to_numpy(), left.loc[points, "y"].to_numpy()
    xs, ys = right.loc[points, "x"].to_numpy(), right.loc[points, "y"].to_numpy()
    return {"x": x, "y": y, "xs": xs, "ys": ys, "roles": assign_roles(x, y, xs, ys),
            "points": points}
