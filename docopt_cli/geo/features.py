"""Reading polygon features: GeoJSON FeatureCollections (RFC 7946, or with a legacy ``crs``
member), checked with messages that name the feature."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..config.quantities import UnitError, parse_number
from .projection import GeoError, check_lonlat, parse_crs

#: Largest GeoJSON file read [bytes].
MAX_GEOJSON_BYTES = 500_000_000
#: Most positions of a GeoJSON file (an upper bound, its ``[`` characters, counted before it
#: is parsed: each position takes a few hundred bytes once parsed).
MAX_GEOJSON_POSITIONS = 10_000_000


@dataclass
class Features:
    """Polygon features in their source CRS: the outer ring of every polygon (holes are
    dropped: courtyards are not flyable), the feature each ring belongs to, and each feature's
    id and properties.

    Attributes
    ----------
    rings : list of ndarray, shape (k, 2)
        Outer rings, in the source CRS (longitude first for geographic CRSs).
    feature : list of int
        The feature of each ring.
    ids : list of str
        Each feature's id (its ``id`` member, else ``feature N``).
    properties : list of dict
        Each feature's properties.
    crs : pyproj.CRS
        The source CRS.
    attribution : str or None
        Attribution or licence text the file carries (shown on figures and maps).
    notes : list of str
        Warnings of the reading (features it could not assemble).
    """

    rings: list = field(default_factory=list)
    feature: list = field(default_factory=list)
    ids: list = field(default_factory=list)
    properties: list = field(default_factory=list)
    crs: object = None
    attribution: str | None = None
    notes: list = field(default_factory=list)


def _crs_of(doc: dict, default):
    crs = doc.get("crs")
    if crs is None:
        return default
    try:
        name = crs["properties"]["name"]
    except (KeyError, TypeError):
        raise GeoError("its crs member must be {type: name, properties: {name: ...}}") from None
    if not isinstance(name, str):
        raise GeoError("its crs name must be a string")
    if name.upper().endswith("CRS84"):
        return parse_crs("EPSG:4326")
    if name.lower().startswith("urn:ogc:def:crs:epsg:"):
        name = "EPSG:" + name.split(":")[-1]
    return parse_crs(name)


def _ring(coords, where: str) -> np.ndarray:
    """A linear ring's positions as an array: each position a list of two (or three) JSON
    numbers, finite (read by :func:`~docopt_cli.config.quantities.parse_number`; strings,
    booleans and integers too large for a float are refused)."""
    if not isinstance(coords, list) or len(coords) < 4:
        raise GeoError(f"{where}: a linear ring needs at least 4 positions (first = last)")
    arr = np.empty((len(coords), 2))
    for i, c in enumerate(coords):
        if not isinstance(c, list) or not 2 <= len(c) <= 3:
            raise GeoError(f"{where}: position {i} must be [x, y] (or [x, y, z]), not "
                           f"{str(c)[:40]}")
        for j, value in enumerate(c):
            if isinstance(value, str):
                raise GeoError(f"{where}: position {i}: {value[:30]!r} is a string; "
                               "coordinates must be JSON numbers")
            try:
                number = parse_number(value)
            except UnitError as exc:
                raise GeoError(f"{where}: position {i}: {exc}") from None
            if j < 2:
                arr[i, j] = number
    return arr


def parse_feature_collection(doc, *, default_crs="EPSG:4326", types=("Polygon", "MultiPolygon")
                             ) -> Features:
    """Check a parsed GeoJSON document and collect its polygons.

    Raises
    ------
    GeoError
        Not a FeatureCollection, a feature without a geometry of the given types, bad
        coordinates (out of range for a geographic CRS), an unknown CRS.
    """
    if not isinstance(doc, dict) or doc.get("type") != "FeatureCollection":
        kind = doc.get("type") if isinstance(doc, dict) else type(doc).__name__
        raise GeoError(f"is not a GeoJSON FeatureCollection (type: {str(kind)[:40]!r})")
    feats = doc.get("features")
    if not isinstance(feats, list):
        raise GeoError("its features member must be a list")
    crs = _crs_of(doc, parse_crs(default_crs) if isinstance(default_crs, str) else default_crs)
    out = Features(crs=crs)
    attribution = doc.get("attribution") or doc.get("license")
    out.attribution = str(attribution)[:500] if attribution else None
    for k, f in enumerate(feats):
        if not isinstance(f, dict) or f.get("type") != "Feature":
            raise GeoError(f"features[{k}] is not a GeoJSON Feature")
        fid = f.get("id")
        props = f.get("properties") or {}
        if not isinstance(props, dict):
            raise GeoError(f"features[{k}]: properties must be a mapping")
        if fid is None:
            fid = props.get("id", props.get("@id"))
        name = str(fid)[:80] if fid is not None else f"feature {k}"
        geom = f.get("geometry")
        gtype = geom.get("type") if isinstance(geom, dict) else None
        if gtype not in types:
            raise GeoError(f"{name} has a {gtype or 'missing'} geometry; expected "
                           f"{' or '.join(types)}")
        coords = geom.get("coordinates") if isinstance(geom, dict) else None
        polys = [coords] if gtype == "Polygon" else coords
        if not isinstance(polys, list) or not polys:
            raise GeoError(f"{name}: empty or malformed coordinates")
        feature = len(out.ids)
        for p in polys:
            if not isinstance(p, list) or not p:
                raise GeoError(f"{name}: a polygon needs at least an outer ring")
            ring = _ring(p[0], name)
            for inner in p[1:]:
                _ring(inner, name)  # checked; holes are filled (courtyards are not flyable)
            if crs.is_geographic:
                check_lonlat(ring[:, 0], ring[:, 1], name)
            out.rings.append(ring)
            out.feature.append(feature)
        out.ids.append(name)
        out.properties.append(props)
    return out


def read_geojson(path: Path, *, default_crs="EPSG:4326", limit: int = MAX_GEOJSON_BYTES
                 ) -> Features:
    """Read and check a GeoJSON file of Polygon / MultiPolygon features (see
    :func:`parse_feature_collection`); messages start with the path."""
    from ..config.files import FileProblem, read_limited

    try:
        data = read_limited(path, limit, "GeoJSON files")
    except FileProblem as exc:
        raise GeoError(f"{path}: {'not found' if str(exc) == 'no such file' else exc}") from None
    if data.count(b"[") > MAX_GEOJSON_POSITIONS:  # before the JSON is expanded
        raise GeoError(f"{path}: holds more than {MAX_GEOJSON_POSITIONS:,} positions (counted "
                       "before parsing): split the file or cut it to the planning area")
    try:
        doc = json.loads(data.decode("utf-8-sig"), parse_constant=_no_constant)
    except UnicodeDecodeError:
        raise GeoError(f"{path}: is not GeoJSON (not UTF-8 text)") from None
    except (json.JSONDecodeError, ValueError) as exc:
        msg = exc.msg if isinstance(exc, json.JSONDecodeError) else str(exc)
        raise GeoError(f"{path}: is not GeoJSON (invalid JSON: {msg[:80]})") from None
    except RecursionError:
        raise GeoError(f"{path}: is not GeoJSON (nested too deeply)") from None
    try:
        return parse_feature_collection(doc, default_crs=default_crs)
    except GeoError as exc:
        raise GeoError(f"{path}: {exc}") from None


def _no_constant(name):
    raise ValueError(f"{name} is not a number GeoJSON allows")


def finite(x) -> bool:
    """Whether ``x`` is a finite real number."""
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)
