"""The fifth audit of round three (docs/mutation-audit.md, "Round three, fifth audit"): what the
geographic tests missed, each against a reference of its own (docs/configs.md's rule)."""

from __future__ import annotations

import pytest

from docopt_cli.geo.load import footprints
from docopt_cli.geo.projection import LocalFrame
from tests.geo.test_audit_round3 import LAT, LON, _geojson


@pytest.mark.parametrize("prop", ["h_m", "roof:height"])
def test_the_height_comes_from_the_height_property_named_not_from_height(tmp_path, prop):
    """docs/configs.md: the height is ``height_property`` (default ``height``), else
    ``building:levels`` times ``level_height``: a file whose heights are under another key
    (with a different ``height`` beside it, as OSM exports carry) reads that key's; a
    building without it falls back on its levels, even where it has a ``height``."""
    feats = _geojson(tmp_path, [{prop: 42.0, "height": 7.0}, {prop: "60 ft", "height": 1},
                                {"height": 99.0, "building:levels": 5}])
    _, heights, _, _ = footprints(feats, LocalFrame(LON, LAT), what="buildings",
                                  height_property=prop, level_height=3.0)
    assert list(heights) == pytest.approx([42.0, 60 * 0.3048, 15.0], rel=1e-12)
    _, default, _, _ = footprints(feats, LocalFrame(LON, LAT), what="buildings")
    assert list(default) == [7.0, 1.0, 99.0]
