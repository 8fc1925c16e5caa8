"""From checked features to the core's :class:`~docopt_cli.planning.cities.PolygonCity`:
projection into the local frame, repair of invalid polygons, heights and vertical limits."""

from __future__ import annotations

import math

import numpy as np

from .features import Features
from .heights import Unreadable, parse_height, parse_levels
from .projection import GeoError, LocalFrame


def project(features: Features, frame: LocalFrame, what: str):
    """Shapely polygons in the frame [m], one per outer ring, with the feature of each; invalid
    ones repaired (``make_valid``, polygonal parts kept), degenerate ones dropped.

    Returns ``(polygons, feature, notes)``.
    """
    import shapely

    if not features.rings:
        return [], [], []
    counts = np.array([len(r) for r in features.rings])
    xy = np.concatenate(features.rings)
    try:
        x, y = frame.from_crs(features.crs)(xy[:, 0], xy[:, 1])
    except GeoError as exc:
        raise GeoError(f"{what}: {exc}") from None
    if np.abs(np.concatenate([x, y])).max() > 2e6:
        raise GeoError(f"{what}: coordinates lie more than 2,000 km from the origin (a wrong "
                       "CRS? a projected file needs city.input_crs or a crs member)")
    rings = shapely.linearrings(np.column_stack([x, y]),
                                indices=np.repeat(np.arange(len(counts)), counts))
    polys = shapely.polygons(rings)
    valid = shapely.is_valid(polys)
    out, feature = [], []
    repaired, dropped = [], []
    for k in range(len(polys)):
        fid = features.feature[k]
        if valid[k] and polys[k].area > 0:
            out.append(polys[k])
            feature.append(fid)
            continue
        fixed = shapely.make_valid(polys[k])
        parts = [shapely.Polygon(p.exterior) for p in _polygonal(fixed) if p.area > 1e-6]
        if parts:
            repaired.append(features.ids[fid])
            out.extend(parts)
            feature.extend([fid] * len(parts))
        else:
            dropped.append(features.ids[fid])
    notes = []
    if repaired:
        notes.append(f"{what}: repaired {len(repaired)} invalid polygon(s) "
                     f"({_some(repaired)})")
    if dropped:
        notes.append(f"{what}: dropped {len(dropped)} polygon(s) without area "
                     f"({_some(dropped)})")
    return out, feature, notes


def _polygonal(geom):
    import shapely

    if isinstance(geom, shapely.Polygon):
        return [geom]
    if hasattr(geom, "geoms"):
        return [p for g in geom.geoms for p in _polygonal(g)]
    return []


def _some(ids, n=5):
    head = ", ".join(str(i) for i in ids[:n])
    return head + (f", ... ({len(ids) - n} more)" if len(ids) > n else "")


def footprints(features: Features, frame: LocalFrame, *, what: str, height_property="height",
               level_height=3.0, default_height=None):
    """Building footprints: ``(polygons, heights [m], names, notes)``.

    The height is the ``height_property`` (a number of metres or a string with m or ft), else
    ``building:levels`` times ``level_height``, else ``default_height``.

    Raises
    ------
    GeoError
        When some footprints have no height and there is no default.
    """
    n = len(features.ids)
    height = np.full(n, np.nan)
    source = np.zeros(n, dtype=int)  # 0 property, 1 levels, 2 default
    unreadable = []  # (feature, what, value, reason): given but not a height
    for k, props in enumerate(features.properties):
        h = None
        try:
            h = parse_height(props.get(height_property))
        except Unreadable as exc:
            unreadable.append((k, height_property, props.get(height_property), str(exc)))
        if h is None:
            levels = None
            try:
                levels = parse_levels(props.get("building:levels"))
            except Unreadable as exc:
                unreadable.append((k, "building:levels", props.get("building:levels"),
                                   str(exc)))
            if levels is not None:
                h, source[k] = levels * level_height, 1
        if h is None:
            source[k] = 2
            if default_height is not None:
                h = default_height
        if h is not None:
            height[k] = h
    bad = sorted({k for k, *_ in unreadable if np.isnan(height[k])})
    if bad:
        k, key, value, reason = next(u for u in unreadable if u[0] == bad[0])
        raise GeoError(f"{what}: {len(bad)} of {n} footprints have a height that cannot be "
                       f"read and no default (e.g. {features.ids[k]}: {key} "
                       f"{str(value)[:30]!r}: {reason}): correct them, or set default_height")
    missing = np.nonzero(np.isnan(height))[0]
    if missing.size:
        raise GeoError(f"{what}: {missing.size} of {n} footprints have neither "
                       f"{height_property!r} nor 'building:levels' (e.g. "
                       f"{_some([features.ids[i] for i in missing], 3)}): set default_height")
    warned = sorted({k for k, *_ in unreadable})
    polys, feature, notes = project(features, frame, what)
    if warned:
        k, key, value, reason = unreadable[0]
        notes.append(f"{what}: {len(warned)} of {n} buildings have a height or level count "
                     f"that cannot be read ({_some([features.ids[i] for i in warned])}; e.g. "
                     f"{key} {str(value)[:30]!r}: {reason}): building:levels or default_height "
                     "used for them")
    used = int((source == 2).sum()) - sum(1 for k in warned if source[k] == 2)
    if used:
        notes.append(f"{what}: {used} of {n} buildings have neither {height_property!r} nor "
                     f"'building:levels': default_height {default_height:g} m used for them")
    names = []
    for k in feature:
        props = features.properties[k]
        label = props.get("name")
        extra = f"{label}, " if isinstance(label, str) and label else ""
        names.append(f"building {features.ids[k]} ({extra[:60]}{height[k]:.1f} m)")
    return polys, height[np.array(feature, dtype=int)] if feature else np.empty(0), names, notes


def zones(features: Features, frame: LocalFrame, *, what: str):
    """No-fly zones: ``(polygons, floors [m], ceilings [m], names, notes)`` from the properties
    ``floor`` and ``ceiling`` (metres or strings with m or ft; missing: the ground and no
    ceiling) and ``name``."""
    n = len(features.ids)
    floor = np.zeros(n)
    ceiling = np.full(n, np.inf)
    labels = []
    for k, props in enumerate(features.properties):
        for key, arr in (("floor", floor), ("ceiling", ceiling)):
            try:
                v = parse_height(props.get(key))
            except Unreadable as exc:
                raise GeoError(f"{what}: {features.ids[k]}: {key} {str(props[key])[:30]!r} "
                               f"is not a height (metres, or a string with m or ft): "
                               f"{exc}") from None
            if v is not None:
                arr[k] = v
        if floor[k] > ceiling[k]:
            raise GeoError(f"{what}: {features.ids[k]}: floor {floor[k]:g} m is above the "
                           f"ceiling {ceiling[k]:g} m")
        name = props.get("name")
        labels.append(str(name)[:80] if name else features.ids[k])
    polys, feature, notes = project(features, frame, what)
    idx = np.array(feature, dtype=int)
    names = []
    for k in feature:
        top = "unlimited" if math.isinf(ceiling[k]) else f"{ceiling[k]:g} m"
        names.append(f"no-fly zone {labels[k]!r} ({floor[k]:g} m to {top})")
    return (polys, floor[idx] if feature else np.empty(0), ceiling[idx] if feature else
            np.empty(0), names, notes)
