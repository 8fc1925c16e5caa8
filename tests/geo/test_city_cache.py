"""The geographic city is read once for configs that share it (a sweep's cases): the same
object back while the city section, the frame's origin and the files are the same; read
again when any of them changes."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("shapely")
pytest.importorskip("pyproj")

from docopt_cli.config import load_config
from docopt_cli.geo import build
from docopt_cli.runs import run_plan

CONFIGS = Path(__file__).resolve().parents[2] / "configs"


@pytest.fixture
def helsinki(tmp_path):
    """A copy of the Helsinki example (its files too) and a writer of variants of it."""
    for name in ("helsinki-buildings.geojson", "helsinki-zones.geojson"):
        shutil.copy(CONFIGS / name, tmp_path / name)
    text = (CONFIGS / "helsinki.yaml").read_text().replace(
        "aircraft/drone.yaml", str(CONFIGS / "aircraft" / "drone.yaml"))
    build._CITIES.clear()

    def variant(name, *edits):
        t = text
        for old, new in edits:
            assert old in t
            t = t.replace(old, new)
        path = tmp_path / name
        path.write_text(t)
        return load_config(path)

    return tmp_path, variant


def test_a_city_shared_by_configs_is_read_once(helsinki):
    folder, variant = helsinki
    origin = ("  clearance: 5 m", "  clearance: 5 m\n  origin: {lon: 24.9360, lat: 60.1655}")
    a = variant("a.yaml", origin)
    # Another goal, another clearance: the same city (clearance applies when planning).
    b = variant("b.yaml", origin, ("goal: {lon: 24.9525, lat: 60.1775}",
                                   "goal: {lon: 24.9500, lat: 60.1760}"))
    c = variant("c.yaml", origin, ("  clearance: 5 m\n", "  clearance: 8 m\n"))
    assert b.core_city() is a.core_city() and c.core_city() is a.core_city()
    assert not np.array_equal(b.endpoints()[1], a.endpoints()[1])
    # The plans still differ as their configs do: a wider clearance keeps farther out.
    pa, pc = run_plan(a), run_plan(c)
    assert pc.path.length > pa.path.length
    # Another origin (here the start, by default) is another frame: read again.
    d = variant("d.yaml")
    assert d.core_city() is not a.core_city()
    moved = variant("moved.yaml", ("start: {lon: 24.9360, lat: 60.1655}",
                                   "start: {lon: 24.9370, lat: 60.1660}"))
    assert moved.core_city() is not d.core_city()  # the same city section, another frame
    assert variant("d2.yaml").core_city() is d.core_city()
    # A file changed since: read again.
    zones = folder / "helsinki-zones.geojson"
    st = zones.stat()
    os.utime(zones, ns=(st.st_atime_ns, st.st_mtime_ns + 10**9))
    e = variant("e.yaml", origin)
    assert e.core_city() is not a.core_city()
    # Another building height option: read again.
    f = variant("f.yaml", origin, ("default_height: 18 m", "default_height: 30 m"))
    assert f.core_city() is not e.core_city()


def test_the_cache_is_bounded(helsinki):
    _, variant = helsinki
    cities = [variant(f"{k}.yaml", ("  clearance: 5 m", f"  clearance: 5 m\n  origin: "
                                    f"{{lon: {24.9360 + 0.001 * k:.4f}, lat: 60.1655}}"))
              for k in range(build.CITY_CACHE_SIZE + 2)]
    assert len(build._CITIES) == build.CITY_CACHE_SIZE
    again = variant("again.yaml", ("  clearance: 5 m", "  clearance: 5 m\n  origin: "
                                   "{lon: 24.9360, lat: 60.1655}"))
    assert again.core_city() is not cities[0].core_city()  # the oldest was let go
