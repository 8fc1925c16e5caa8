"""A local metric frame: x east and y north in metres from an origin, through a transverse
Mercator projection centred on the origin (pyproj).

Over a city (a few tens of kilometres) the transverse Mercator's scale error is below 1e-5 and
its grid north is true north within a fraction of a degree, so lengths and headings in the
frame are those on the ground.
"""

from __future__ import annotations

import math

import numpy as np


class GeoError(ValueError):
    """Geographic input that cannot be used (bad coordinates, unknown CRS, bad files)."""


def check_lonlat(lon, lat, what: str = "point") -> None:
    """Raise :class:`GeoError` unless every longitude is in [-180, 180] and latitude in
    [-90, 90] (degrees, finite)."""
    lon = np.asarray(lon, dtype=float)
    lat = np.asarray(lat, dtype=float)
    bad = ~(np.isfinite(lon) & np.isfinite(lat) & (np.abs(lon) <= 180) & (np.abs(lat) <= 90))
    if bad.any():
        k = int(np.argmax(bad.ravel()))
        raise GeoError(f"{what}: coordinates out of range: (lon, lat) = "
                       f"({lon.ravel()[k]:g}, {lat.ravel()[k]:g}); longitude must be in "
                       "[-180, 180] and latitude in [-90, 90] degrees")


def parse_crs(name: str):
    """A :class:`pyproj.CRS` from a name such as ``"EPSG:3067"``.

    Raises
    ------
    GeoError
        For a name pyproj does not know.
    """
    from pyproj import CRS, Transformer
    from pyproj.exceptions import CRSError, ProjError

    try:
        crs = CRS.from_user_input(str(name))
    except (CRSError, ProjError, ValueError, TypeError):
        raise GeoError(f"unknown CRS {str(name)[:80]!r} (give an EPSG code such as "
                       "'EPSG:4326' or 'EPSG:3067')") from None
    if not (crs.is_geographic or crs.is_projected):
        kind = str(getattr(crs, "type_name", "") or "other").split(" CRS")[0][:40].lower()
        article = "an" if kind[:1] in "aeiou" else "a"
        raise GeoError(f"CRS {str(name)[:80]!r} is {article} {kind} CRS: doc-aero reads geographic "
                       "(longitude/latitude) or projected coordinates on the Earth")
    try:  # a CRS of another celestial body, or one PROJ has no operation for
        Transformer.from_crs(crs, "EPSG:4326", always_xy=True)
    except (CRSError, ProjError) as exc:
        raise GeoError(f"CRS {str(name)[:80]!r} cannot be transformed to longitude/latitude "
                       f"on the Earth ({_proj_reason(exc)})") from None
    return crs


def _proj_reason(exc: Exception) -> str:
    """The useful part of a PROJ error message (after its "Internal Proj Error: ...")."""
    text = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
    text = text.split("proj_create_operations: ")[-1].split("You may override")[0].strip(" .")
    while text.count(")") > text.count("(") and text.endswith(")"):
        text = text[:-1].rstrip(" .")
    return text.split("(Internal Proj Error: ")[-1][:120]


class LocalFrame:
    """The planner's frame: x east, y north [m] from ``(lon, lat)`` [deg].

    Parameters
    ----------
    lon, lat : float
        Origin [deg] (WGS 84).
    """

    def __init__(self, lon: float, lat: float):
        check_lonlat(lon, lat, "origin")
        if abs(lat) > 85:
            raise GeoError(f"origin: latitude {lat:g} is too close to a pole for a local frame")
        from pyproj import CRS, Transformer

        self.lon, self.lat = float(lon), float(lat)
        self.crs = CRS.from_proj4(f"+proj=tmerc +lat_0={self.lat!r} +lon_0={self.lon!r} +k=1 "
                                  "+x_0=0 +y_0=0 +ellps=WGS84 +units=m +no_defs")
        self._fwd = Transformer.from_crs("EPSG:4326", self.crs, always_xy=True)
        self._inv = Transformer.from_crs(self.crs, "EPSG:4326", always_xy=True)

    def to_local(self, lon, lat):
        """``(x, y)`` [m] of longitudes and latitudes [deg]."""
        x, y = self._fwd.transform(np.asarray(lon, dtype=float), np.asarray(lat, dtype=float))
        return np.asarray(x, dtype=float), np.asarray(y, dtype=float)

    def to_lonlat(self, x, y):
        """``(lon, lat)`` [deg] of frame coordinates [m]."""
        lon, lat = self._inv.transform(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        return np.asarray(lon, dtype=float), np.asarray(lat, dtype=float)

    def from_crs(self, crs):
        """A function ``(x, y) -> (x_local, y_local)`` from coordinates in ``crs`` (a
        :class:`pyproj.CRS`; for geographic CRSs, longitude first)."""
        from pyproj import Transformer
        from pyproj.exceptions import CRSError, ProjError

        try:
            t = Transformer.from_crs(crs, self.crs, always_xy=True)
        except (CRSError, ProjError) as exc:
            raise GeoError(f"coordinates in {getattr(crs, 'name', crs)!s:.80} cannot be "
                           f"transformed to the local frame ({_proj_reason(exc)})") from None

        def transform(x, y):
            try:
                u, v = t.transform(np.asarray(x, dtype=float), np.asarray(y, dtype=float),
                                   errcheck=False)
            except (CRSError, ProjError) as exc:
                raise GeoError(f"coordinates that cannot be projected ({_proj_reason(exc)})"
                               ) from None
            u, v = np.asarray(u, dtype=float), np.asarray(v, dtype=float)
            if not (np.isfinite(u).all() and np.isfinite(v).all()):
                raise GeoError("coordinates that cannot be projected (outside the CRS's area "
                               "or far from the origin)")
            return u, v
        return transform

    def __repr__(self):
        return f"LocalFrame(lon={self.lon:.7f}, lat={self.lat:.7f})"


def is_geographic(crs) -> bool:
    """Whether a pyproj CRS has longitude/latitude coordinates."""
    return bool(crs.is_geographic)


def metres_per_degree(lat: float) -> float:
    """Approximate length of one degree of latitude [m] (for messages and padding)."""
    return 111_132.0 - 559.8 * math.cos(2 * math.radians(lat))
