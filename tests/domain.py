"""The domain the exactness and property tests cover, defined once.

Elements up to 0.1 rad, by/bx and bz/bx up to 0.1; relief up to 30 % of the flying height
(depths within +-15 % of it); points anywhere on a 230 mm format; aerial principal distances
88 to 305 mm.
"""

from hypothesis import strategies as st

HALF_FORMAT = 115.0
FLYING_HEIGHT = 1500.0

angle = st.floats(-0.1, 0.1)
ratio = st.floats(-0.1, 0.1)
coordinate = st.floats(-HALF_FORMAT, HALF_FORMAT)
focal = st.floats(88.0, 305.0)
depth_factor = st.floats(-0.15, 0.15)
