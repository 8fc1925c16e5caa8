"""The fifth audit of round three (docs/mutation-audit.md, "Round three, fifth audit"): what the
weather's tests missed, each against a reference of its own (docs/weather.md's count of solves,
the longitude's convention by hand)."""

from __future__ import annotations

import numpy as np
import xarray as xr

from tests.weather.test_solve import MERIDIAN, _config, _solve, _uniform_file


def test_the_air_that_does_not_depend_on_the_times_takes_one_solve(tmp_path):
    """docs/weather.md: the fixed point on the times stops as soon as the air does not depend on
    them (no temperature, or one constant in space and time): one solve, no time change; a
    temperature that changes in time takes more, until the times settle."""
    weather = {"file": "w.nc", "departure": "2017-01-01T03:00Z"}
    for temperature in (None, 250.0):
        _uniform_file(tmp_path / "w.nc", east=3.0, north=-8.0, temperature=temperature)
        run = _solve(_config(tmp_path, weather, route=MERIDIAN))
        assert run.solution.success
        assert run.weather["rounds"] == 1 and run.weather["time_change_s"] is None
    # a temperature that rises by 20 K from 00Z to 12Z: the density met depends on the times
    _uniform_file(tmp_path / "w.nc", east=3.0, north=-8.0, temperature=250.0)
    with xr.open_dataset(tmp_path / "w.nc") as ds:
        warm = ds.load()
    warm["t"][1] = 270.0
    warm.to_netcdf(tmp_path / "w2.nc", engine="netcdf4")
    run = _solve(_config(tmp_path, {**weather, "file": "w2.nc"}, route=MERIDIAN))
    assert run.solution.success
    assert run.weather["rounds"] >= 2 and run.weather["time_change_s"] <= 1.0
    assert np.isfinite(run.weather["time_change_s"])


def test_profile_longitudes_west_of_greenwich_are_negative_as_the_route_gives_them(tmp_path):
    """profile.csv's ``lon`` is in [-180, 180) (docs/weather.md's convention, the config's
    own): a route along 10 deg W through a grid on 330..360 deg E or on -30..0 deg reads
    -10 at every sample, never 350."""
    from docopt_cli.config import SolveConfig, load_config
    from docopt_cli.weather.run import profile_columns

    west = {"from": {"lon": -10.0, "lat": 40.0}, "to": {"lon": -10.0, "lat": 43.0}}
    weather = {"file": "w.nc", "departure": "2017-01-01T03:00Z"}
    for grid_lon in ((-30.0, 0.0), (330.0, 355.0)):
        _uniform_file(tmp_path / "w.nc", east=3.0, north=-8.0, lon=grid_lon)
        path = _config(tmp_path, weather, route=west)
        run = _solve(path)
        assert run.solution.success
        cols = profile_columns(load_config(path, SolveConfig), run.solution)
        np.testing.assert_allclose(cols["lon"], -10.0, atol=1e-9)
        np.testing.assert_allclose(cols["lat"][[0, -1]], [40.0, 43.0], atol=1e-9)


def test_each_phase_of_a_whole_flight_meets_the_wind_of_the_time_it_is_flown(tmp_path):
    """A file whose wind is the same everywhere but grows in time, a north wind of 5 m/s more
    each hour from 00Z (linear between its two valid times, 00Z and 12Z): along a meridian
    every layer of the climb and of the descent, and every cruise sample, meets a headwind of
    5 m/s times the hours since 00Z at the time the profile says it is flown (departure
    03:00Z), by hand; a descent read at any other time of the flight (its start, the
    departure) would meet a wind several m/s away."""
    from tests.weather.test_whole_flight import _config as whole_config
    from tests.weather.test_whole_flight import _run

    _uniform_file(tmp_path / "w.nc", east=0.0, north=0.0)
    with xr.open_dataset(tmp_path / "w.nc") as ds:
        grown = ds.load()
    grown["v"][1] = -60.0  # from the north: 60 m/s at 12Z
    grown.to_netcdf(tmp_path / "w2.nc", engine="netcdf4")
    weather = {"file": "w2.nc", "departure": "2017-01-01T03:00Z", "hold_edges": True}
    run = _run(whole_config(tmp_path, weather, route=MERIDIAN))
    s = run.solution
    assert s.success and run.weather["rounds"] >= 2
    hours = 3.0 + np.asarray(s.time) / 3600.0
    expected = 5.0 * hours
    for name in ("climb", "cruise", "descent"):
        rows = np.flatnonzero(s.phase == name)
        # a layer flies the wind at its middle (a layer's time is a few tens of seconds:
        # 0.05 m/s of this wind); the times are the last round's, settled to a second
        np.testing.assert_allclose(s.headwind[rows], expected[rows], rtol=0, atol=0.08)
    descent = s.phase == "descent"
    assert np.ptp(expected[descent]) > 0.2  # the descent's own minutes show
    assert np.min(expected[descent]) - expected[0] > 1.5  # far from the departure's wind
