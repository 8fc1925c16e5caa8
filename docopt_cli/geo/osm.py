"""Buildings from an OpenStreetMap extract (``.osm.pbf`` or ``.osm``) through pyosmium (the
``osm`` extra): ways and multipolygon relations tagged ``building=*``, assembled into areas by
osmium, with their ``height``, ``building:levels`` and ``name`` tags."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from .features import Features
from .projection import GeoError, parse_crs

#: The attribution OpenStreetMap's licence (ODbL 1.0) asks for.
OSM_ATTRIBUTION = "© OpenStreetMap contributors, ODbL 1.0"

_TAGS = ("height", "building:levels", "name", "building")


def read_osm_buildings(path: Path) -> Features:
    """Outer rings of every building area of an OpenStreetMap extract, in longitude/latitude.

    Raises
    ------
    GeoError
        When osmium is missing, or the file cannot be read as an OSM extract.
    """
    try:
        import osmium
    except ImportError:
        raise GeoError("reading OpenStreetMap extracts needs pyosmium: pip install "
                       "'doc-aero[osm]' (or pip install osmium)") from None
    p = Path(path)
    if not p.is_file():
        raise GeoError(f"{p}: {'not found' if not p.exists() else 'is not a regular file'}")
    out = Features(crs=parse_crs("EPSG:4326"), attribution=OSM_ATTRIBUTION)
    try:
        fp = osmium.FileProcessor(str(p)).with_areas().with_filter(
            osmium.filter.KeyFilter("building"))
        for item in fp:
            obj: Any = item
            if not obj.is_area():
                continue
            kind = "way" if obj.from_way() else "relation"
            fid = f"{kind}/{obj.orig_id()}"
            tags = {k: obj.tags.get(k) for k in _TAGS if k in obj.tags}
            feature = len(out.ids)
            rings = 0
            for outer in obj.outer_rings():
                ring = np.array([(n.lon, n.lat) for n in outer], dtype=float)
                if len(ring) >= 4 and np.isfinite(ring).all():
                    out.rings.append(ring)
                    out.feature.append(feature)
                    rings += 1
            if rings:
                out.ids.append(fid)
                out.properties.append(tags)
    except (RuntimeError, OSError, ValueError) as exc:
        raise GeoError(f"{p}: cannot be read as an OpenStreetMap extract ({exc})") from None
    if not out.ids:
        raise GeoError(f"{p}: holds no buildings (ways or multipolygons tagged building=*)")
    return out


def osm_to_geojson(path: Path, *, digits: int = 7) -> dict:
    """The buildings of an OpenStreetMap extract as a GeoJSON FeatureCollection (for shipping a
    converted extract), with the OpenStreetMap attribution as a top-level member."""
    f = read_osm_buildings(path)
    polys: dict[int, list] = {}
    for ring, k in zip(f.rings, f.feature):
        polys.setdefault(k, []).append([[round(x, digits), round(y, digits)]
                                        for x, y in ring.tolist()])
    feats = []
    for k, fid in enumerate(f.ids):
        rings = polys[k]
        geom = {"type": "Polygon", "coordinates": [rings[0]]} if len(rings) == 1 else \
            {"type": "MultiPolygon", "coordinates": [[r] for r in rings]}
        feats.append({"type": "Feature", "id": fid, "properties": f.properties[k],
                      "geometry": geom})
    return {"type": "FeatureCollection", "attribution": OSM_ATTRIBUTION, "features": feats}
