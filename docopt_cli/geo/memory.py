"""What reading a city's files will take in memory, estimated before they are read (issue 25:
``planner.memory_limit`` bounds the whole plan, the reading included).

A GeoJSON file is counted first, a megabyte at a time (its ``[`` characters, an upper bound
of its positions and rings; its ``"Feature"`` strings, of its features; whether its text
holds characters beyond Latin-1, which widen Python's text); an OpenStreetMap extract is
estimated from its size. The estimate is the larger of two peaks the files add to the
process: reading (the file's bytes and text, the rings and properties kept, the shapely
polygons and their names) and merging the footprints into the blocking polygons the planners
take (the city held, and the union's copies); see :func:`geojson_bytes` for the terms and
where their constants come from.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

#: Bytes counted at a time.
CHUNK = 1 << 20

# The constants: bench/bench_city_memory.py, the peak resident set (VmHWM) of a fresh process
# over its resident set before reading (Python, numpy, shapely, pyproj and scipy's sparse
# graphs imported: what every plan imports, 23 MB of them scipy's, is not the city's), for
# generated cities of 100 to 90,000 footprints of 4-6, 5-15, 30-60 and 80-120 corners,
# 2026-12-25 (docs/performance.md). Least squares on the counts: reading adds 7.1 MB + 2
# bytes a file byte (the bytes read, then the text) + 47.8 a "[" + 772 a feature (every city
# of 1,000 footprints or more within 4 %); the peak of merging the footprints into blocking
# polygons, the city held, is 10.1 MB + 190 a "[" + 577 a feature (within 9 % from 3,000
# footprints on) where 64 % of them block, 140 MB against 108 MB for 30,000 where all do. The
# constants below are those with margins: 1.25-1.3 for reading, 1.5 a feature and 1.75 a
# "[" for merging (which covers a city where every footprint blocks).
#: Reading a GeoJSON file: per byte of the file and byte of a character of its text.
GEOJSON_TEXT_BYTES = 1.0
#: Reading: per ``[`` (an upper bound of the positions) and per feature.
READ_BYTES_PER_BRACKET = 60.0
READ_BYTES_PER_FEATURE = 1000.0
#: Reading: fixed part [bytes].
READ_BASE_BYTES = 10e6
#: Merging (the city held, and the merge): per ``[`` and per feature.
MERGE_BYTES_PER_BRACKET = 330.0
MERGE_BYTES_PER_FEATURE = 870.0
#: Merging: fixed part [bytes].
MERGE_BASE_BYTES = 10e6
# OpenStreetMap extracts, from their size (the same city written as XML, 9.9 and 30 MB, and
# as PBF, 0.49 and 1.45 MB; osmium's node index, the areas, the rings): merging's peak was
# 52 MB + 3.2 bytes a byte of XML and 36 MB + 68 a byte of PBF, reading's below it (scipy's
# 23 MB included in these); with the margin of 1.5. A real extract, with roads and metadata
# besides its buildings, needs less a byte than a file of buildings only.
#: Reading and merging an OpenStreetMap extract: per byte of XML (``.osm``) and of PBF.
OSM_XML_BYTES_PER_FILE_BYTE = 4.8
OSM_PBF_BYTES_PER_FILE_BYTE = 100.0
#: Reading and merging an OpenStreetMap extract: fixed part [bytes].
OSM_BASE_BYTES = 35e6

_WIDE = re.compile(rb"[\xc4-\xef]")  # lead bytes of characters beyond Latin-1, in the BMP
_ASTRAL = re.compile(rb"[\xf0-\xf4]")  # lead bytes of characters beyond the BMP


class MemoryLimitError(Exception):
    """Reading a city's files would need more than ``planner.memory_limit``: refused before
    they are read (the CLI's exit 3). Not a ``ValueError``: it passes through pydantic's
    validation as itself, not as an invalid field."""

    status = "memory_limit"


@dataclass(frozen=True)
class Counted:
    """What a GeoJSON file holds, counted without parsing it."""

    size: int  # [bytes]
    brackets: int  # "[" characters: at least every position and ring
    features: int  # '"Feature"' strings: at least every feature
    width: int  # bytes a character of its text takes in Python (1, 2 or 4)


def count_geojson(path: Path) -> Counted:
    """Count a GeoJSON file a megabyte at a time (nothing of it is kept).

    Raises
    ------
    OSError
        When it cannot be read (the reader reports it).
    """
    size = brackets = features = 0
    width = 1
    tail = b""
    with open(path, "rb") as f:
        while True:
            chunk = f.read(CHUNK)
            if not chunk:
                break
            size += len(chunk)
            brackets += chunk.count(b"[")
            # A '"Feature"' cut by the chunk's start: counted in the joint of the two chunks.
            joint = tail + chunk[:8]
            features += chunk.count(b'"Feature"') + joint.count(b'"Feature"')
            tail = chunk[-8:]
            if width < 4 and _ASTRAL.search(chunk):
                width = 4
            elif width < 2 and _WIDE.search(chunk):
                width = 2
    return Counted(size, brackets, features, width)


def geojson_bytes(counted: Counted) -> tuple[float, float]:
    """``(reading, merging)``: what a GeoJSON file's reading adds at its peak, and the peak
    of merging its footprints with the city held [bytes], both without their fixed parts.
    Reading: its bytes and text (:data:`GEOJSON_TEXT_BYTES` times one byte read plus the
    text's width a byte), :data:`READ_BYTES_PER_BRACKET` a ``[`` and
    :data:`READ_BYTES_PER_FEATURE` a feature; merging: :data:`MERGE_BYTES_PER_BRACKET` and
    :data:`MERGE_BYTES_PER_FEATURE`."""
    read = (GEOJSON_TEXT_BYTES * (counted.width + 1) * counted.size
            + READ_BYTES_PER_BRACKET * counted.brackets
            + READ_BYTES_PER_FEATURE * counted.features)
    merge = MERGE_BYTES_PER_BRACKET * counted.brackets + \
        MERGE_BYTES_PER_FEATURE * counted.features
    return read, merge


def osm_bytes(path: Path) -> float:
    """The peak of reading and merging an OpenStreetMap extract [bytes], without its fixed
    part, from its size: PBF is compressed (about twenty times denser than XML), so it
    weighs more a byte."""
    size = Path(path).stat().st_size
    pbf = str(path).lower().endswith(".pbf")
    return size * (OSM_PBF_BYTES_PER_FILE_BYTE if pbf else OSM_XML_BYTES_PER_FILE_BYTE)


def reading_bytes(files: list[tuple[str, Path, str]]) -> tuple[float, list[tuple[float, str]]]:
    """``(bytes, parts)``: the peak memory of reading city files and merging their
    footprints into blocking polygons, all of them together (the city's parts are kept while
    the next is read and merged with it), and each file's estimate with what was counted.
    ``files`` lists ``(field, path, kind)``, kind ``"geojson"`` or ``"osm"``; a file that
    cannot be counted is left out (its reader says why)."""
    read = merge = osm = 0.0
    parts = []
    for field, path, kind in files:
        try:
            if kind == "osm":
                need = osm_bytes(path)
                osm += need
                parts.append((need, f"{field}: {Path(path).stat().st_size / 1e6:,.1f} MB of "
                                    "OpenStreetMap extract"))
            else:
                c = count_geojson(path)
                r, m = geojson_bytes(c)
                read, merge = read + r, merge + m
                parts.append((max(r, m), f"{field}: {c.size / 1e6:,.1f} MB of GeoJSON, up to "
                                         f"{c.features:,} features and {c.brackets:,} "
                                         "positions"))
        except OSError:
            continue
    if not parts:
        return 0.0, []
    base = OSM_BASE_BYTES if osm else 0.0
    return max(READ_BASE_BYTES + read, MERGE_BASE_BYTES + merge) + osm + base, parts


def _size(x: float) -> str:
    """As the mesh's estimate says it (``0.33 GB``, ``15 MB``)."""
    return f"{x / 1e9:.2f} GB" if x >= 1e8 else f"{x / 1e6:.3g} MB"


def check_reading(files: list[tuple[str, Path, str]], memory_limit: float,
                  estimate: tuple[float, list[tuple[float, str]]] | None = None
                  ) -> tuple[float, list[tuple[float, str]]]:
    """Refuse, before anything is read, to read city files whose reading and merging (see
    :func:`reading_bytes`, or ``estimate`` if given: that of a city read before) would need
    more memory than ``memory_limit`` [bytes]. Returns the estimate.

    Raises
    ------
    MemoryLimitError
        With the estimate, what it counted and the limit, in one line.
    """
    total, parts = reading_bytes(files) if estimate is None else estimate
    if total <= memory_limit:
        return total, parts
    parts = sorted(parts, key=lambda p: -p[0])
    raise MemoryLimitError(
        f"city: reading and merging its files would need about {_size(total)} "
        f"({'; '.join(p[1] for p in parts)}), more than planner.memory_limit "
        f"({_size(memory_limit)}): cut the files to the planning area, or raise the limit")
