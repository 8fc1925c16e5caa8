"""The planners' shared constants: the tolerances of the disk tests (the compiled kernels use
the same) and a full turn."""

from __future__ import annotations

import math

#: Relative tolerance of the collision tests.
GRAZE_TOLERANCE = 1e-9
#: Disks closer than this [m] (gap between their circles) close the passage between them.
GAP_TOLERANCE = 1e-6

TWO_PI = 2.0 * math.pi
