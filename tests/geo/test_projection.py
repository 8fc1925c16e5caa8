"""The local frame against pyproj's geodesic on the ellipsoid (an independent computation) and
its own inverse."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("pyproj")

from docopt_cli.geo.projection import GeoError, LocalFrame, parse_crs


@pytest.mark.parametrize("origin", [(24.9447, 60.1712), (7.42, 43.73), (-122.4, 37.8),
                                    (151.2, -33.9), (0.0, 0.0), (179.9, 10.0)])
def test_round_trip_within_a_millimetre(origin):
    frame = LocalFrame(*origin)
    rng = np.random.default_rng(0)
    x, y = rng.uniform(-50_000, 50_000, (2, 2000))
    lon, lat = frame.to_lonlat(x, y)
    x2, y2 = frame.to_local(lon, lat)
    assert np.max(np.hypot(x2 - x, y2 - y)) < 1e-3


def test_distances_and_headings_match_the_geodesic():
    from pyproj import Geod

    frame = LocalFrame(24.9447, 60.1712)
    geod = Geod(ellps="WGS84")
    rng = np.random.default_rng(1)
    lon = 24.9447 + rng.uniform(-0.1, 0.1, 200)
    lat = 60.1712 + rng.uniform(-0.05, 0.05, 200)
    x, y = frame.to_local(lon, lat)
    azimuth, _, dist = geod.inv(np.full(200, 24.9447), np.full(200, 60.1712), lon, lat)
    # Within 5 km of the origin the transverse Mercator's scale error is below 1e-6.
    assert np.allclose(np.hypot(x, y), dist, rtol=1e-6, atol=1e-3)
    # x east, y north: the bearing from north, clockwise.
    bearing = np.degrees(np.arctan2(x, y))
    assert np.allclose(np.mod(bearing - azimuth + 180, 360) - 180, 0, atol=0.01)


def test_origin_maps_to_zero_and_bad_input_is_refused():
    frame = LocalFrame(7.42, 43.73)
    x, y = frame.to_local(7.42, 43.73)
    assert abs(float(x)) < 1e-9 and abs(float(y)) < 1e-9
    with pytest.raises(GeoError, match="out of range"):
        LocalFrame(200.0, 10.0)
    with pytest.raises(GeoError, match="unknown CRS"):
        parse_crs("EPSG:999999")
