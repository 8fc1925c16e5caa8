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


#: Largest OpenStreetMap extract read [bytes] (a city's extract is a few tens of MB).
MAX_OSM_BYTES = 1_000_000_000


def read_osm_buildings(path: Path) -> Features:
    """Outer rings of every building area of an OpenStreetMap extract, in longitude/latitude.

    Buildings that osmium cannot assemble into an area (a way or multipolygon whose ring misses
    a node, as at the edge of an extract, or does not close) are counted and named in
    ``notes``. At most :data:`MAX_OSM_BYTES` bytes and
    :data:`~docopt_cli.geo.features.MAX_GEOJSON_POSITIONS` ring positions are read.

    Raises
    ------
    GeoError
        When osmium is missing, or the file cannot be read as an OSM extract.
    """
    from .features import MAX_GEOJSON_POSITIONS

    try:
        import osmium
    except ImportError:
        raise GeoError("reading OpenStreetMap extracts needs pyosmium: pip install "
                       "'doc-aero[osm]' (or pip install osmium)") from None
    p = Path(path)
    if not p.is_file():
        raise GeoError(f"{p}: {'not found' if not p.exists() else 'is not a regular file'}")
    if p.stat().st_size > MAX_OSM_BYTES:
        raise GeoError(f"{p}: is {p.stat().st_size / 1e6:,.0f} MB, more than the "
                       f"{MAX_OSM_BYTES / 1e6:,.0f} MB an extract may hold (cut it to the city, "
                       "e.g. with osmium extract)")
    out = Features(crs=parse_crs("EPSG:4326"), attribution=OSM_ATTRIBUTION)
    expected: dict[str, None] = {}  # every building way and multipolygon, in file order
    members: set[str] = set()  # ways whose geometry belongs to a multipolygon
    made: set[str] = set()
    positions = 0
    try:
        fp = osmium.FileProcessor(str(p)).with_areas().with_filter(
            osmium.filter.KeyFilter("building"))
        for item in fp:
            obj: Any = item
            if not obj.is_area():
                if isinstance(obj, osmium.osm.Way):
                    expected[f"way/{obj.id}"] = None
                elif isinstance(obj, osmium.osm.Relation) and \
                        obj.tags.get("type") == "multipolygon":
                    expected[f"relation/{obj.id}"] = None
                    members.update(f"way/{m.ref}" for m in obj.members if m.type == "w")
                continue
            kind = "way" if obj.from_way() else "relation"
            fid = f"{kind}/{obj.orig_id()}"
            made.add(fid)
            tags = {k: obj.tags.get(k) for k in _TAGS if k in obj.tags}
            feature = len(out.ids)
            rings = 0
            for outer in obj.outer_rings():
                ring = np.array([(n.lon, n.lat) for n in outer], dtype=float)
                positions += len(ring)
                if positions > MAX_GEOJSON_POSITIONS:
                    raise GeoError(f"{p}: holds more than {MAX_GEOJSON_POSITIONS:,} positions "
                                   "of buildings: cut the extract to the planning area")
                if len(ring) >= 4 and np.isfinite(ring).all():
                    out.rings.append(ring)
                    out.feature.append(feature)
                    rings += 1
            if rings:
                out.ids.append(fid)
                out.properties.append(tags)
    except GeoError:
        raise
    except Exception as exc:  # osmium raises RuntimeError, OSError, ValueError, KeyError...
        text = str(exc).strip().splitlines()[0][:120] if str(exc).strip() else \
            type(exc).__name__
        raise GeoError(f"{p}: cannot be read as an OpenStreetMap extract ({text})") from None
    if not out.ids:
        raise GeoError(f"{p}: holds no buildings (ways or multipolygons tagged building=*)")
    kept = set(out.ids)  # once: a set per building made this quadratic (172 s for 30,000)
    lost = [fid for fid in expected if fid not in made and fid not in members] + \
        [fid for fid in made if fid not in kept]
    if lost:
        head = ", ".join(lost[:5]) + (f", ... ({len(lost) - 5} more)" if len(lost) > 5 else "")
        out.notes.append(f"{len(lost)} building(s) of the extract could not be assembled into "
                         f"areas and were left out ({head}): a ring misses a node (an extract "
                         "cut at its edge?) or does not close")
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
