"""Physical constants, defined once for the whole project (SI units).

The tyre package (`tyres/`) is the reusable bottom layer and needs none of them.
"""

G = 9.81                        # gravitational acceleration [m/s^2]
GRAVITY = (0.0, 0.0, -G)        # its vector in the ISO 8855 frame, z up [m/s^2]
