"""Reading polygon features: GeoJSON FeatureCollections (RFC 7946, or with a legacy ``crs``
member), checked with messages that name the feature."""

from __future__ import annotations

import json
import math
import re
import sys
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


def parse_feature_collection(doc, *, default_crs="EPSG:4326", types=("Polygon", "MultiPolygon"),
                             keep=None) -> Features:
    """Check a parsed GeoJSON document and collect its polygons. ``keep``, if given, names the
    properties kept of each feature (the others are dropped as it is read).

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
    reader = _Reader(types, keep)
    for k, f in enumerate(feats):
        reader.add(k, f)
        if reader.failed is not None:
            break
    return reader.finish(doc, default_crs)


class _Reader:
    """Features added one at a time (as parsed, or streamed), checked in the order
    :func:`parse_feature_collection` always checked them: the first malformed feature stops
    the collection, and its error is raised once the collection's own members (type, crs)
    have been checked and the rings before it have been checked against the CRS."""

    def __init__(self, types, keep):
        self.types, self.keep = types, keep
        self.out = Features()
        self.failed: tuple | None = None  # (rings of the feature so far, its name, GeoError)

    def begin(self) -> None:
        """A features array starts (a second one replaces the first, as in json.loads)."""
        self.out, self.failed = Features(), None

    def add(self, k: int, f) -> None:
        if self.failed is not None:
            return
        rings: list = []
        name = f"features[{k}]"
        try:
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
            if gtype not in self.types:
                raise GeoError(f"{name} has a {gtype or 'missing'} geometry; expected "
                               f"{' or '.join(self.types)}")
            coords = geom.get("coordinates") if isinstance(geom, dict) else None
            polys = [coords] if gtype == "Polygon" else coords
            if not isinstance(polys, list) or not polys:
                raise GeoError(f"{name}: empty or malformed coordinates")
            for p in polys:
                if not isinstance(p, list) or not p:
                    raise GeoError(f"{name}: a polygon needs at least an outer ring")
                ring = _ring(p[0], name)
                for inner in p[1:]:
                    _ring(inner, name)  # checked; holes are filled (courtyards are not flyable)
                rings.append(ring)
        except GeoError as exc:
            self.failed = (rings, name, exc)
            return
        out = self.out
        feature = len(out.ids)
        out.rings.extend(rings)
        out.feature.extend([feature] * len(rings))
        out.ids.append(name)
        if self.keep is not None:
            props = {key: props[key] for key in self.keep if key in props}
        out.properties.append(props)

    def finish(self, doc: dict, default_crs) -> Features:
        """The features, once the collection's ``doc`` members (all but its features) are
        known."""
        out = self.out
        crs = _crs_of(doc, parse_crs(default_crs) if isinstance(default_crs, str)
                      else default_crs)
        out.crs = crs
        attribution = doc.get("attribution") or doc.get("license")
        out.attribution = str(attribution)[:500] if attribution else None
        if crs.is_geographic:
            for ring, k in zip(out.rings, out.feature):
                check_lonlat(ring[:, 0], ring[:, 1], out.ids[k])
        if self.failed is not None:
            rings, name, exc = self.failed
            if crs.is_geographic:
                for ring in rings:
                    check_lonlat(ring[:, 0], ring[:, 1], name)
            raise exc
        return out


def read_geojson(path: Path, *, default_crs="EPSG:4326", limit: int = MAX_GEOJSON_BYTES,
                 keep=None) -> Features:
    """Read and check a GeoJSON file of Polygon / MultiPolygon features (see
    :func:`parse_feature_collection`); messages start with the path.

    The features are parsed one at a time from the file's text (:func:`_stream_collection`)
    and each is turned into its rings and properties (only those named by ``keep``, if
    given) before the next is parsed: the whole document is never held as Python objects,
    which took about six times the file's size (see :mod:`docopt_cli.geo.memory`)."""
    from ..config.files import FileProblem, read_limited

    try:
        data = read_limited(path, limit, "GeoJSON files")
    except FileProblem as exc:
        raise GeoError(f"{path}: {'not found' if str(exc) == 'no such file' else exc}") from None
    if data.count(b"[") > MAX_GEOJSON_POSITIONS:  # before the JSON is expanded
        raise GeoError(f"{path}: holds more than {MAX_GEOJSON_POSITIONS:,} positions (counted "
                       "before parsing): split the file or cut it to the planning area")
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise GeoError(f"{path}: is not GeoJSON (not UTF-8 text)") from None
    del data  # the text alone from here on
    reader = _Reader(("Polygon", "MultiPolygon"), keep)
    try:
        doc = _stream_collection(text, json.JSONDecoder(parse_constant=_no_constant),
                                 reader.begin, reader.add)
    except (json.JSONDecodeError, ValueError) as exc:
        msg = exc.msg if isinstance(exc, json.JSONDecodeError) else str(exc)
        raise GeoError(f"{path}: is not GeoJSON (invalid JSON: {msg[:80]})") from None
    except RecursionError:
        raise GeoError(f"{path}: is not GeoJSON (nested too deeply)") from None
    del text
    try:
        if not isinstance(doc, dict) or doc.get("type") != "FeatureCollection":
            kind = doc.get("type") if isinstance(doc, dict) else doc
            raise GeoError(f"is not a GeoJSON FeatureCollection (type: {str(kind)[:40]!r})")
        if doc.get("features") is not _A_LIST:
            raise GeoError("its features member must be a list")
        return reader.finish(doc, default_crs)
    except GeoError as exc:
        raise GeoError(f"{path}: {exc}") from None


#: What :func:`_stream_collection` leaves as the value of a ``features`` member that was a list
#: (its elements went to the callback).
_A_LIST = object()
#: The members of a collection :func:`_stream_collection` keeps (the others are checked as JSON
#: and dropped).
_KEPT = ("type", "crs", "attribution", "license")
_WHITESPACE = re.compile(r"[ \t\n\r]*")
#: Whether :mod:`json` names a trailing comma (Python 3.13 on) rather than what it expected.
TRAILING_COMMA_MESSAGE = sys.version_info >= (3, 13)


def _stream_collection(text: str, decoder: json.JSONDecoder, begin, feature):
    """Parse the JSON document ``text`` as :func:`json.loads` would (the same errors, raised
    as :class:`json.JSONDecodeError` with its messages) without building it whole: when its
    top level is an object, ``begin()`` is called where its ``features`` array starts and
    each element of it is decoded and handed to ``feature(k, value)`` in turn, and the
    object's other members are decoded, those of :data:`_KEPT` kept. Returns the object's
    kept members (``features`` as :data:`_A_LIST` when it was an array; its last value wins,
    as in ``json.loads``), or for another top level the name of its type (an array's
    elements are decoded one at a time and dropped).
    """
    decode = decoder.raw_decode

    def skip(i):
        return _WHITESPACE.match(text, i).end()  # type: ignore[union-attr]

    def fail(msg, i):
        raise json.JSONDecodeError(msg, text, i)

    def array(i, each):
        """The elements of the array at ``text[i] == "["``, each to ``each(k, value)``;
        returns the index after it."""
        i = skip(i + 1)
        if text.startswith("]", i):
            return i + 1
        k = 0
        while True:
            value, i = decode(text, i)
            each(k, value)
            del value
            k += 1
            i = skip(i)
            if text.startswith("]", i):
                return i + 1
            if not text.startswith(",", i):
                fail("Expecting ',' delimiter", i)
            i = after_comma(i, "]", "array")

    def after_comma(i, close, what):
        j = skip(i + 1)
        if TRAILING_COMMA_MESSAGE and text.startswith(close, j):
            fail(f"Illegal trailing comma before end of {what}", i)
        return j

    def ignore(k, value):
        pass

    i = skip(0)
    if text.startswith("[", i):
        end = array(i, ignore)
        result: object = "list"
    elif not text.startswith("{", i):
        value, end = decode(text, i)
        result = type(value).__name__
    else:
        members: dict = {}
        i = skip(i + 1)
        if text.startswith("}", i):
            end = i + 1
        else:
            while True:
                if not text.startswith('"', i):
                    fail("Expecting property name enclosed in double quotes", i)
                key, i = decode(text, i)
                i = skip(i)
                if not text.startswith(":", i):
                    fail("Expecting ':' delimiter", i)
                i = skip(i + 1)
                if key == "features" and text.startswith("[", i):
                    begin()
                    i = array(i, feature)
                    members["features"] = _A_LIST
                else:
                    value, i = decode(text, i)
                    if key in _KEPT or key == "features":
                        members[key] = value
                    del value
                i = skip(i)
                if text.startswith("}", i):
                    end = i + 1
                    break
                if not text.startswith(",", i):
                    fail("Expecting ',' delimiter", i)
                i = after_comma(i, "}", "object")
        result = members
    end = skip(end)
    if end != len(text):
        fail("Extra data", end)
    return result


def _no_constant(name):
    raise ValueError(f"{name} is not a number GeoJSON allows")


def finite(x) -> bool:
    """Whether ``x`` is a finite real number."""
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)
