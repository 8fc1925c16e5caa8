"""planner.memory_limit bounds the reading of a city's files (issue 25): the estimate is made
from counts before anything is parsed, a city over the limit is refused (exit 3, one line)
before its parser runs, a city under it is read, and the estimate follows what the reading
and merging really allocate.

References: bytes.count on the whole file (the chunked counts); Python's own str widths
(1, 2 or 4 bytes a character, PEP 393); tracemalloc's traced peak (an independent measure of
Python's and numpy's allocations; GEOS's are not traced, so the estimate must lie above it
by at most a stated factor)."""

from __future__ import annotations

import json
import sys
import threading
import tracemalloc
from pathlib import Path

import pytest

pytest.importorskip("shapely")
pytest.importorskip("pyproj")

from typer.testing import CliRunner

from docopt_cli.cli.app import app
from docopt_cli.config import load_config
from docopt_cli.geo import build, features, memory
from docopt_cli.geo.memory import MemoryLimitError, count_geojson, reading_bytes

ROOT = Path(__file__).resolve().parents[2]
runner = CliRunner()


def _bench():
    sys.path.insert(0, str(ROOT / "bench"))
    try:
        import bench_city_memory
    finally:
        sys.path.remove(str(ROOT / "bench"))
    return bench_city_memory


def _city(folder: Path, n: int, limit: str | None):
    """A generated city of ``n`` footprints (bench/bench_city_memory.py's) and its plan
    config, under ``limit``."""
    bench = _bench()
    bench.write_geojson(folder / "city.geojson", n)
    return bench.write_config(folder, {"buildings": "city.geojson"}, limit, buildings=n), \
        folder / "city.geojson"


def test_the_counts_do_not_depend_on_where_the_chunks_end(tmp_path, monkeypatch):
    # '"Feature"' cut by a chunk's end is counted once; the text's width is Python's.
    feats = [{"type": "Feature", "properties": {"name": name}, "geometry": None}
             for name in ("a", "Töölö", "b")]
    text = json.dumps({"type": "FeatureCollection", "features": feats}, ensure_ascii=False)
    for name, width in (("Töölö", 1), ("Łódź", 2), ("東京", 2), ("🏠", 4)):
        path = tmp_path / "c.geojson"
        data = text.replace("Töölö", name).encode()
        path.write_bytes(data)
        for chunk in (9, 10, 16, 1 << 20):
            monkeypatch.setattr(memory, "CHUNK", chunk)
            c = count_geojson(path)
            assert (c.size, c.brackets, c.features) == \
                (len(data), data.count(b"["), data.count(b'"Feature"')), chunk
            decoded = data.decode()
            # PEP 393: the width of the widest character (sys.getsizeof grows by it).
            assert c.width == width == \
                (sys.getsizeof(decoded + "a") - sys.getsizeof(decoded)), name


def test_a_city_over_the_limit_is_refused_before_it_is_read(tmp_path, monkeypatch):
    build._CITIES.clear()
    config, geo = _city(tmp_path, 3000, "20 MB")
    called = []

    def parser(*args, **kwargs):
        called.append(1)
        raise AssertionError("the city was read")

    monkeypatch.setattr(features, "read_geojson", parser)
    monkeypatch.setattr(features, "_stream_collection", parser)
    result = runner.invoke(app, ["plan", str(config), "--out", str(tmp_path / "o"), "--quiet"])
    assert result.exit_code == 3, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    line = lines[0]
    assert line.startswith("doc-aero: error: city: reading and merging its files would need "
                           "about "), line
    assert "more than planner.memory_limit (20 MB)" in line
    # What was counted: 3,000 features, and the file's "[" (bytes.count on the whole file).
    brackets = geo.read_bytes().count(b"[")
    assert f"city.buildings: {geo.stat().st_size / 1e6:,.1f} MB of GeoJSON, up to 3,000 " \
           f"features and {brackets:,} positions" in line
    assert not called
    # validate refuses it the same way (it reads the city as plan does).
    check = runner.invoke(app, ["validate", str(config), "--quiet"])
    assert check.exit_code == 3 and check.stderr == result.stderr


def test_the_refusal_comes_before_the_big_allocation(tmp_path):
    # In the process: what is traced while refusing stays far below the file's size (it is
    # counted a megabyte at a time, never held), where reading it takes about ten times it.
    build._CITIES.clear()
    config, geo = _city(tmp_path, 10_000, "20 MB")
    tracemalloc.start()
    try:
        with pytest.raises(MemoryLimitError, match=r"more than planner\.memory_limit"):
            load_config(config)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 0.5 * geo.stat().st_size, (peak, geo.stat().st_size)


def test_a_city_under_the_limit_is_read_and_planned(tmp_path):
    build._CITIES.clear()
    config, _ = _city(tmp_path, 3000, "200 MB")
    cfg = load_config(config)
    assert len(cfg.core_city().shapes) >= 3000  # (a few repaired footprints split in two)
    result = runner.invoke(app, ["plan", str(config), "--out", str(tmp_path / "o"), "--json"])
    assert result.exit_code == 0, result.stderr
    assert json.loads(result.stdout)["success"]


#: How far the estimate's part that grows with the city may lie above the traced peak of
#: reading and merging: tracemalloc sees Python's and numpy's allocations, not GEOS's
#: geometries nor the allocator's slack, which with the margins make up the rest (2.4-2.6
#: measured from 1,000 to 10,000 footprints, 2026-12-25).
TRACED_FACTOR = 4.0


@pytest.mark.parametrize("n", [1000, 4000])
def test_the_estimate_follows_the_traced_reading(tmp_path, n):
    build._CITIES.clear()
    config, geo = _city(tmp_path, n, None)
    estimate, _ = reading_bytes([("city.buildings", geo, "geojson")])
    # What any plan imports is not the city's (nor the estimate's): imported before tracing.
    import scipy.sparse.csgraph  # noqa: F401

    load_config(ROOT / "configs" / "helsinki.yaml").core_city().blocking(10.0)
    # tracemalloc traces every thread: an earlier plan's background load of the compiled
    # kernel (numba's import) must be over first.
    for thread in threading.enumerate():
        if thread.name == "doc-aero-kernel-load":
            thread.join()
    tracemalloc.start()
    try:
        cfg = load_config(config)
        cfg.core_city().blocking(float(cfg.mission.altitude))
        traced = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    grows = estimate - memory.MERGE_BASE_BYTES
    assert traced <= grows <= TRACED_FACTOR * traced, (n, grows / traced)


def test_a_cached_city_gets_the_verdict_it_was_read_with(tmp_path):
    # The cache keys on the city, not the planner: a config of the same city under a lower
    # limit is refused as it would have been had it read the city first.
    build._CITIES.clear()
    config, _ = _city(tmp_path, 1000, "200 MB")
    first = load_config(config)
    low = tmp_path / "low.yaml"
    low.write_text(config.read_text().replace("200 MB", "12 MB"))
    with pytest.raises(MemoryLimitError, match=r"more than planner\.memory_limit \(12 MB\)"):
        load_config(low)
    assert load_config(config).core_city() is first.core_city()  # still a hit
