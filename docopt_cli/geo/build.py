"""A plan config's geographic city: the local frame, the footprints and zones read from their
files, the cylinders, the start and goal in metres (called while the config is validated, so
that ``validate`` and ``plan`` agree and every problem is an invalid config, exit 2)."""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass
from pathlib import Path

import numpy as np


@dataclass(frozen=True)
class GeoSetup:
    """What :func:`build_city` makes: the core's city and the mission's ends [m]."""

    city: object
    start: np.ndarray
    goal: np.ndarray


def _missing_extra(exc: ImportError) -> ValueError:
    return ValueError(f"city: geographic input needs shapely and pyproj ({exc.name} is "
                      "missing): pip install 'doc-aero[geo]'")


#: The properties kept of each footprint (besides its height property) and of each no-fly zone:
#: what :func:`~.load.footprints` and :func:`~.load.zones` read (the rest is dropped as the
#: file is read).
BUILDING_PROPERTIES = ("building:levels", "name")
ZONE_PROPERTIES = ("floor", "ceiling", "name")

#: The cities read last in this process (see :func:`_city_key`), each with the estimate of its
#: reading (:func:`~.memory.reading_bytes`): the cases of a sweep that share a city and a frame
#: read its files once per worker.
_CITIES: OrderedDict = OrderedDict()
#: How many cities :data:`_CITIES` keeps.
CITY_CACHE_SIZE = 2


#: Bytes read from each end of a file for its fingerprint in :func:`_city_key`.
FINGERPRINT_BYTES = 64 * 1024


def _file_key(path: Path, st=None) -> tuple:
    """What identifies a file's content without reading it all: its device and inode, size,
    modification and status-change times, and a hash of its first and last
    :data:`FINGERPRINT_BYTES` (the whole file when it is smaller than twice that).

    Why both. Size and mtime alone missed a same-size edit with the mtime put back (``cp -p``,
    ``touch -r``, ``rsync -t``): the stale city came back. On POSIX any write, ``cp -p`` and
    ``touch -r`` included, sets the status-change time (ctime) to now, and no user tool can
    set it back; a file replaced by a rename (editors, ``rsync``) also has another inode. So
    ``st_ino`` and ``st_ctime_ns`` catch every edit there, wherever in the file, at the cost
    of the stat already made. They are not enough everywhere: on Windows ``st_ctime`` is the
    creation time, and some network and FUSE filesystems report coarse or invented times.
    The fingerprint covers those for small files (the example cities, a test's files: hashed
    whole) and for edits near either end of large ones, at the cost of reading 128 KiB (from
    the page cache, well under a millisecond; see docs/performance.md) instead of hashing a
    500 MB file on every hit. An edit in the middle of a large file on such a filesystem with
    its times restored is the case left uncaught."""
    import hashlib

    st = path.stat() if st is None else st
    digest = hashlib.blake2b(digest_size=16)
    with open(path, "rb") as f:
        digest.update(f.read(FINGERPRINT_BYTES))
        if st.st_size > 2 * FINGERPRINT_BYTES:
            f.seek(-FINGERPRINT_BYTES, 2)
        digest.update(f.read(FINGERPRINT_BYTES))
    return (str(path), st.st_dev, st.st_ino, st.st_size, st.st_mtime_ns, st.st_ctime_ns,
            digest.hexdigest())


def _city_key(cfg, base: Path, origin) -> tuple | None:
    """What the city read from a config depends on: the frame's origin, the city section
    (but its clearance, applied later) and each file it names, by resolved path and
    :func:`_file_key`; None when a named file cannot be read (the reading reports it)."""
    c = cfg.city
    files = []
    for spec in (c.buildings, c.osm, c.no_fly_zones):
        if spec is None:
            continue
        path = (base / (spec if isinstance(spec, str) else spec.file)).resolve()
        try:
            files.append(_file_key(path))
        except OSError:
            return None
    cylinders = c._obstacles_from_file
    return (tuple(origin), c.model_dump_json(exclude={"clearance"}), tuple(files),
            None if cylinders is None else np.asarray(cylinders).tobytes())


def _city_files(c, base: Path) -> list[tuple[str, Path, str]]:
    """``(field, path, kind)`` of each file the city section names, in reading order."""
    out = []
    for name, kind in (("buildings", "geojson"), ("osm", "osm"), ("no_fly_zones", "geojson")):
        spec = getattr(c, name)
        if spec is not None:
            out.append((f"city.{name}", base / (spec if isinstance(spec, str) else spec.file),
                        kind))
    return out


def build_city(cfg, base: Path) -> GeoSetup:
    """Read and project everything geographic in a plan config. The city is read once for
    configs that differ only outside it (another start or goal with ``city.origin`` given,
    another aircraft or planner): the last :data:`CITY_CACHE_SIZE` cities are kept.

    Raises
    ------
    ValueError
        With a message naming the field (``city.buildings: ...``), for pydantic to report.
    MemoryLimitError
        When reading the files would need more than ``planner.memory_limit`` (estimated
        before they are read; :mod:`docopt_cli.geo.memory`).
    """
    try:
        import pyproj  # noqa: F401
        import shapely  # noqa: F401
    except ImportError as exc:
        raise _missing_extra(exc) from None
    from ..planning.cities import PolygonCity
    from ..planning.plan import default_memory_limit
    from .features import read_geojson
    from .load import footprints, zones
    from .memory import check_reading
    from .osm import read_osm_buildings
    from .projection import GeoError, LocalFrame, parse_crs

    m, c = cfg.mission, cfg.city
    field = "city.origin"
    try:
        if c.origin is not None:
            origin = (c.origin.lon, c.origin.lat)
        elif not isinstance(m.start, list):
            origin = (m.start.lon, m.start.lat)
        else:
            raise GeoError("required when mission.start is given in metres and the city has "
                           "geographic files (give {lon, lat})")
        frame = LocalFrame(*origin)
        field = "city.input_crs"
        default_crs = parse_crs(c.input_crs) if c.input_crs is not None else "EPSG:4326"

        ends = []
        for name, p in (("start", m.start), ("goal", m.goal)):
            field = f"mission.{name}"
            if isinstance(p, list):
                ends.append(np.asarray(p, dtype=float))
            else:
                x, y = frame.to_local(p.lon, p.lat)
                ends.append(np.array([float(x), float(y)]))

        # planner.memory_limit bounds the reading too: estimated from the files' sizes and
        # counts, refused before any is read (MemoryLimitError passes through pydantic). A
        # city from the cache is judged by the estimate it was read with, so that a case of a
        # sweep gets the same verdict whichever case read the city first.
        limit = default_memory_limit() if cfg.planner.memory_limit is None else \
            float(cfg.planner.memory_limit)
        key = _city_key(cfg, base, origin)
        if key is not None and key in _CITIES:
            _CITIES.move_to_end(key)
            city, estimate = _CITIES[key]
            check_reading([], limit, estimate)
            return GeoSetup(city, ends[0], ends[1])
        estimate = check_reading(_city_files(c, base), limit)

        shapes, floor, ceiling, names, kinds, notes = [], [], [], [], [], []
        attribution = []
        for field_name in ("buildings", "osm"):
            spec = getattr(c, field_name)
            if spec is None:
                continue
            field = f"city.{field_name}"
            file = spec if isinstance(spec, str) else spec.file
            path = base / file
            opts = {} if isinstance(spec, str) else dict(
                height_property=spec.height_property, level_height=spec.level_height,
                default_height=spec.default_height)
            feats = read_osm_buildings(path) if field_name == "osm" else \
                read_geojson(path, default_crs=default_crs, keep=BUILDING_PROPERTIES + (
                    opts.get("height_property", "height"),))
            notes += [f"{field}: {note}" for note in feats.notes]
            polys, heights, labels, more = footprints(feats, frame, what=field, **opts)
            shapes += polys
            floor += [0.0] * len(polys)
            ceiling += list(heights)
            names += labels
            kinds += ["building"] * len(polys)
            notes += more
            if feats.attribution:
                attribution.append(feats.attribution)
        if c.no_fly_zones is not None:
            field = "city.no_fly_zones"
            feats = read_geojson(base / c.no_fly_zones, default_crs=default_crs,
                                 keep=ZONE_PROPERTIES)
            polys, lo, hi, labels, more = zones(feats, frame, what=field)
            shapes += polys
            floor += list(lo)
            ceiling += list(hi)
            names += labels
            kinds += ["zone"] * len(polys)
            notes += more
            if feats.attribution:
                attribution.append(feats.attribution)
    except GeoError as exc:
        text = str(exc)
        raise ValueError(text if text.startswith(field) else f"{field}: {text}") from None

    extent = None
    if c.extent is not None:
        if isinstance(c.extent[0], list):
            (x0, y0), (x1, y1) = c.extent
        else:
            x0, y0, (x1, y1) = 0.0, 0.0, c.extent
        extent = (float(x0), float(y0), float(x1), float(y1))
    city = PolygonCity(np.array(shapes + [None], dtype=object)[:-1], np.array(floor, dtype=float),
                       np.array(ceiling, dtype=float), tuple(names), tuple(kinds), c.to_core(),
                       frame, extent, tuple(notes),
                       "; ".join(dict.fromkeys(attribution)) or None)
    if key is not None:
        _CITIES[key] = (city, estimate)
        while len(_CITIES) > CITY_CACHE_SIZE:
            _CITIES.popitem(last=False)
    return GeoSetup(city, ends[0], ends[1])
