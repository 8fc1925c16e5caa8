"""The fifth audit of round three (docs/mutation-audit.md, "Round three, fifth audit"): what the
planning tests missed, against the docstring's rule."""

from __future__ import annotations

import numpy as np

from docopt_cli.planning.cities import City, blocking_disks


def test_a_cylinder_exactly_as_tall_as_the_flight_blocks_it():
    """blocking_disks: "cylinders at least that tall" block a flight at an altitude: a roof at
    exactly the cruise altitude is hit (no clearance above it), one a centimetre lower is
    not; the blocking disks are those, at their centres and radii plus the clearance."""
    city = City(x=np.array([100.0, 400.0, 700.0]), y=np.array([50.0, 50.0, 50.0]),
                radius=np.array([20.0, 30.0, 40.0]), height=np.array([300.0, 299.99, 450.0]),
                extent=(1000.0, 200.0))
    disks = blocking_disks(city, 300.0, clearance=5.0)
    order = np.argsort(disks.centers[:, 0])
    np.testing.assert_array_equal(disks.centers[order], [[100.0, 50.0], [700.0, 50.0]])
    np.testing.assert_array_equal(disks.radii[order], [25.0, 45.0])
