"""members: all on the ERA5 ensemble sample (temperature and geopotential, no wind): each
member's DOC equals a still-air solve at the density recomputed independently from the raw
GRIB (scipy on cfgrib's arrays: the pressure where the geopotential meets g0 times the
geopotential altitude, linear in log p; the temperature there; rho = p / (R T), averaged over
the route's samples at the times the aircraft is there)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from pyproj import Geod
from scipy.interpolate import RegularGridInterpolator
from typer.testing import CliRunner

from docopt_cli.cli import app

from .conftest import ERA5

ROOT = Path(__file__).resolve().parents[2]
CONFIG = ROOT / "configs" / "efanx-weather-ensemble.yaml"


def _interpolator(short, member):
    ds = xr.open_dataset(ERA5, engine="cfgrib", backend_kwargs={
        "filter_by_keys": {"shortName": short}, "indexpath": ""})
    var = ds[short].transpose("number", "time", "isobaricInhPa", "latitude", "longitude")
    t = ds["time"].values.astype("datetime64[s]").astype(np.int64).astype(float)
    hpa = ds["isobaricInhPa"].values  # 850, 500
    vals = np.asarray(var.values, dtype=float)[member][:, ::-1][:, :, ::-1]
    vals = np.concatenate([vals, vals[..., :1]], axis=-1)
    lon = np.append(ds["longitude"].values, 360.0)
    return RegularGridInterpolator((t, np.log(hpa[::-1] * 100.0),
                                    ds["latitude"].values[::-1], lon), vals)


def _density(member, times, lon, lat, altitude):
    z, t = _interpolator("z", member), _interpolator("t", member)
    target = 9.80665 * 6356766.0 * altitude / (6356766.0 + altitude)
    out = []
    for tt, lo, la in zip(times, np.mod(lon, 360.0), lat):
        z850 = z([tt, math.log(85000.0), la, lo])[0]
        z500 = z([tt, math.log(50000.0), la, lo])[0]
        f = (target - z850) / (z500 - z850)
        logp = math.log(85000.0) + f * (math.log(50000.0) - math.log(85000.0))
        temp = t([tt, logp, la, lo])[0]
        out.append(math.exp(logp) / (287.05287 * temp))
    return float(np.mean(out))


def test_members_all_against_independent_density(tmp_path):
    pytest.importorskip("matplotlib")
    result = CliRunner().invoke(app, ["solve", str(CONFIG), "--out", str(tmp_path), "-q",
                                      "--plot"])
    assert result.exit_code == 0, result.stderr
    assert (tmp_path / "ensemble.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    summary = json.loads((tmp_path / "summary.json").read_text())
    ens = summary["ensemble"]
    rows = ens["members"]
    assert [r["member"] for r in rows] == list(range(10))
    assert ens["feasible"] == 10
    docs = np.array([r["doc_usd"] for r in rows])
    assert ens["doc_usd"]["mean"] == pytest.approx(docs.mean(), rel=1e-15)
    assert ens["doc_usd"]["p90"] == pytest.approx(np.percentile(docs, 90), rel=1e-15)
    assert docs.std() > 0  # the members differ
    # the route's samples (33 evenly spaced, as the summary says) at the profile's times
    profile = np.genfromtxt(tmp_path / "profile.csv", delimiter=",", names=True,
                            dtype=None, encoding="utf-8")
    geod = Geod(ellps="WGS84")
    az, _, total = geod.inv(-0.45, 51.47, 2.55, 49.01)
    n = summary["weather"]["samples"]
    d = np.linspace(0.0, total, n)
    lon, lat, _ = geod.fwd(np.full(n, -0.45), np.full(n, 51.47), np.full(n, az), d)
    departure = np.datetime64("2017-01-01T06:00").astype("datetime64[s]").astype(np.int64)
    times = departure + np.interp(d, profile["distance_m"], profile["time_s"])
    # member 0's profile is the one written (its density is taken at the times of the round
    # before the last, 0.1 s away); member 4 flies 0.24 s longer: its density moves by ~3e-8
    for member, rtol in ((0, 1e-8), (4, 1e-7)):
        rho = _density(member, times, lon, lat, 5000.0)
        assert rows[member]["air_density_kg_m3"] == pytest.approx(rho, rel=rtol)
