"""The forecast sample's wind computed independently of the package: scipy's
RegularGridInterpolator on the values cfgrib reads from the raw GRIB."""

from __future__ import annotations

import math

import numpy as np
import xarray as xr
from scipy.interpolate import RegularGridInterpolator

from .conftest import UV


def raw_wind(lon, lat, pressure, times):
    """u and v by scipy's RegularGridInterpolator on the raw GRIB (cfgrib directly), linear in
    time, log pressure, latitude and longitude, held at the lowest level below it."""
    out = {}
    for short in ("u", "v"):
        ds = xr.open_dataset(UV, engine="cfgrib", backend_kwargs={
            "filter_by_keys": {"shortName": short}, "indexpath": ""})
        var = ds[short].transpose("step", "isobaricInhPa", "latitude", "longitude")
        vt = ds["valid_time"].values.astype("datetime64[s]").astype(np.int64).astype(float)
        hpa = ds["isobaricInhPa"].values
        la_, lo_ = ds["latitude"].values[::-1], ds["longitude"].values
        vals = np.asarray(var.values, dtype=float)[:, ::-1][:, :, ::-1]
        vals = np.concatenate([vals, vals[..., :1]], axis=-1)
        f = RegularGridInterpolator((vt, np.log(hpa[::-1] * 100), la_,
                                     np.append(lo_, 360.0)), vals)
        logp = np.minimum(np.log(pressure), math.log(hpa.max() * 100))  # held below 1000 hPa
        out[short] = f(np.column_stack([times, logp, lat, np.mod(lon, 360.0)]))
    return out["u"], out["v"]


def reordered_netcdf(path) -> None:
    """The forecast sample's u and v written to NetCDF at ``path`` by xarray, latitudes south
    first and longitudes -180..180, each on its own level coordinate (``plev_u``, ``plev_v``):
    the same data in another file's order and spelling."""
    out = {}
    for short in ("u", "v"):
        ds = xr.open_dataset(UV, engine="cfgrib", backend_kwargs={
            "filter_by_keys": {"shortName": short}, "indexpath": ""})
        var = ds[short].swap_dims({"step": "valid_time"}).drop_vars(
            ["step", "time", "number"]).rename({"isobaricInhPa": f"plev_{short}"})
        var = var.assign_coords(longitude=((var.longitude + 180) % 360) - 180)
        var = var.sortby("longitude").sortby("latitude")
        var[f"plev_{short}"].attrs["units"] = "hPa"
        out[short] = var
    xr.Dataset(out).to_netcdf(path, engine="netcdf4")
