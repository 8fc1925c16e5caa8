"""GeoJSON and heights: what is read, what is refused and how it is said."""

from __future__ import annotations

import json

import numpy as np
import pytest

pytest.importorskip("shapely")

from docopt_cli.geo.features import parse_feature_collection, read_geojson
from docopt_cli.geo.heights import Unreadable, parse_height, parse_levels
from docopt_cli.geo.load import footprints
from docopt_cli.geo.projection import GeoError, LocalFrame


def _square(lon, lat, d=0.0005):
    return [[lon, lat], [lon + d, lat], [lon + d, lat + d], [lon, lat + d], [lon, lat]]


def _fc(*features):
    return {"type": "FeatureCollection", "features": list(features)}


def _feature(coords, props=None, kind="Polygon", fid=None):
    f = {"type": "Feature", "properties": props or {}, "geometry": {"type": kind,
                                                                     "coordinates": coords}}
    if fid is not None:
        f["id"] = fid
    return f


def test_heights_parse_osm_conventions():
    assert parse_height("18 m") == 18.0
    assert parse_height("18") == 18.0
    assert parse_height(12) == 12.0
    assert parse_height("60 ft") == pytest.approx(18.288)
    assert parse_height("60'") == pytest.approx(18.288)
    assert parse_height(None) is None and parse_height(" ") is None and parse_levels(None) is None
    # A height that is given but cannot be read is not a missing one (issue 25): "30,5 m" fell
    # back to the default height.
    for bad in ("tall", -3, True, "1e400", "30,5 m", "1_000", "inf", "18 kg"):
        with pytest.raises(Unreadable):
            parse_height(bad)
    assert parse_levels("4") == 4.0
    for bad in ("four", "4,5", -1, 501, "nan"):
        with pytest.raises(Unreadable):
            parse_levels(bad)


def test_heights_from_property_levels_and_default():
    frame = LocalFrame(24.94, 60.17)
    doc = _fc(_feature([_square(24.94, 60.17)], {"height": "30 m"}, fid="a"),
              _feature([_square(24.941, 60.17)], {"building:levels": "5"}, fid="b"),
              _feature([_square(24.942, 60.17)], {}, fid="c"))
    feats = parse_feature_collection(doc)
    polys, heights, names, notes = footprints(feats, frame, what="city.buildings",
                                              level_height=3.5, default_height=12.0)
    assert heights.tolist() == [30.0, 17.5, 12.0]
    assert "1 of 3 buildings" in notes[0] and "default_height 12 m" in notes[0]
    assert "building a" in names[0]
    # A square of 0.0005 deg: about 55.6 m north-south at 60.17 N (1 deg = 111.2 km there).
    b = polys[0].bounds
    assert b[3] - b[1] == pytest.approx(0.0005 * 111_400, rel=0.01)
    with pytest.raises(GeoError, match=r"1 of 3 footprints have neither 'height' nor "
                                       r"'building:levels' .*c.*set default_height"):
        footprints(feats, frame, what="city.buildings")


def test_invalid_polygons_are_repaired_and_reported():
    frame = LocalFrame(24.94, 60.17)
    bowtie = [[24.94, 60.17], [24.941, 60.171], [24.941, 60.17], [24.94, 60.171], [24.94, 60.17]]
    feats = parse_feature_collection(_fc(_feature([bowtie], {"height": 20}, fid="way/7")))
    polys, _heights, _names, notes = footprints(feats, frame, what="city.buildings")
    assert len(polys) == 2 and all(p.is_valid for p in polys)
    assert any("repaired 1 invalid polygon" in n and "way/7" in n for n in notes)


def test_holes_are_filled_and_multipolygons_split():
    outer = _square(24.94, 60.17, 0.002)
    hole = _square(24.9405, 60.1705, 0.001)
    feats = parse_feature_collection(_fc(
        _feature([outer, hole], {"height": 5}),
        _feature([[_square(24.95, 60.17)], [_square(24.96, 60.17)]], {"height": 5},
                 kind="MultiPolygon")))
    assert len(feats.rings) == 3 and feats.feature == [0, 1, 1]
    polys, *_ = footprints(feats, LocalFrame(24.94, 60.17), what="b")
    assert all(len(p.interiors) == 0 for p in polys)


@pytest.mark.parametrize("doc, message", [
    ({"type": "Feature"}, "not a GeoJSON FeatureCollection"),
    (_fc(_feature([1.0, 2.0], kind="Point")), "has a Point geometry; expected Polygon or "
                                              "MultiPolygon"),
    (_fc(_feature([_square(200.0, 60.0)])), "coordinates out of range"),
    (_fc(_feature([[[0, 0], [1, 1]]])), "at least 4 positions"),
    ({**_fc(), "crs": {"type": "name", "properties": {"name": "EPSG:999999"}}}, "unknown CRS"),
])
def test_bad_documents(doc, message):
    with pytest.raises(GeoError, match=message):
        parse_feature_collection(doc)


def test_projected_file_with_a_crs_member(tmp_path):
    # ETRS-TM35FIN (EPSG:3067) metres, as Finnish cadastres publish them.
    from pyproj import Transformer

    t = Transformer.from_crs("EPSG:4326", "EPSG:3067", always_xy=True)
    x, y = t.transform(24.94, 60.17)
    ring = [[x, y], [x + 50, y], [x + 50, y + 50], [x, y + 50], [x, y]]
    doc = {**_fc(_feature([ring], {"height": 40})),
           "crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::3067"}}}
    path = tmp_path / "b.geojson"
    path.write_text(json.dumps(doc))
    feats = read_geojson(path)
    polys, *_ = footprints(feats, LocalFrame(24.94, 60.17), what="b")
    # A 50 m square of TM35FIN (scale 0.9996 on its meridian 27 E, grid turned by about
    # 1.8 degrees at 24.94 E against true north): 2,500 m^2 within 0.2 %, first corner at the
    # origin.
    assert polys[0].area == pytest.approx(2500.0, rel=2e-3)
    assert np.allclose(np.asarray(polys[0].exterior.coords)[0], 0.0, atol=1e-3)


def test_not_json(tmp_path):
    path = tmp_path / "x.geojson"
    path.write_text("x,y\n1,2\n")
    with pytest.raises(GeoError, match="is not GeoJSON"):
        read_geojson(path)


# ------------------------------------------------- the streamed reader against json.loads

SEED = json.dumps({
    "type": "FeatureCollection", "name": "seed", "attribution": "test data",
    "features": [
        _feature([_square(24.94, 60.17)], {"height": "30 m", "name": "A", "x": [1, 2]},
                 fid="way/1"),
        _feature([[_square(24.941, 60.17)], [_square(24.943, 60.17), _square(24.9431, 60.1701,
                                                                            0.0001)]],
                 {"building:levels": "5"}, kind="MultiPolygon"),
        _feature([_square(24.945, 60.17)], {"@id": "relation/9", "ceiling": "120 m"}),
    ],
    "crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:OGC:1.3:CRS84"}},
}, indent=1).encode()


def _reference(path, keep):
    """The reading as it was before it streamed: the whole document by ``json.loads``, then
    :func:`parse_feature_collection` (an independent path through the standard parser)."""
    from docopt_cli.geo.features import _no_constant

    try:
        text = path.read_bytes().decode("utf-8-sig")
    except UnicodeDecodeError:
        return "not UTF-8"
    try:
        doc = json.loads(text, parse_constant=_no_constant)
    except (json.JSONDecodeError, ValueError) as exc:
        msg = exc.msg if isinstance(exc, json.JSONDecodeError) else str(exc)
        return f"{path}: is not GeoJSON (invalid JSON: {msg[:80]})"
    except RecursionError:
        return f"{path}: is not GeoJSON (nested too deeply)"
    try:
        return parse_feature_collection(doc, keep=keep)
    except GeoError as exc:
        return f"{path}: {exc}"


def _same(got, expected):
    if isinstance(expected, str):
        assert isinstance(got, str) and (got == expected or expected == "not UTF-8"), \
            (got, expected)
        return
    assert not isinstance(got, str), got
    assert got.ids == expected.ids and got.feature == expected.feature
    assert got.properties == expected.properties and got.attribution == expected.attribution
    assert got.crs == expected.crs
    assert len(got.rings) == len(expected.rings)
    for a, b in zip(got.rings, expected.rings):
        np.testing.assert_array_equal(a, b)


def _streamed(path, keep):
    try:
        return read_geojson(path, keep=keep)
    except GeoError as exc:
        return str(exc)


def test_the_streamed_reader_reads_what_json_loads_reads(tmp_path):
    # Documents built to exercise the scanner's own paths: the members around the features,
    # an empty object and array, whitespace everywhere, a second features array (the last
    # wins, as in json.loads), top levels that are not objects, broken punctuation.
    fc = json.loads(SEED)
    cases = [SEED, b" \n" + SEED + b"\r\n\t", b"\xef\xbb\xbf" + SEED,
             json.dumps(fc, separators=(",", ":")).encode(),
             b'{"features": [], "type": "FeatureCollection"}', b"{}", b"[]", b"[1, {}]",
             b'"FeatureCollection"', b"3", b"null", b"", b"  ", b"{", b"[", b'{"a"}',
             b'{"a": 1,}', b'{"a": 1 "b": 2}', b'{"features": [1 2]}', b'{"features": [1,]}',
             b'{"features": [}', b'{"type": "FeatureCollection", "features": []} x',
             b'{"type": "FeatureCollection", "features": {}}', b'{1: 2}',
             b'{"type": "FeatureCollection", "features": [' + json.dumps(
                 fc["features"][0]).encode() + b'], "features": [' + json.dumps(
                 fc["features"][2]).encode() + b"]}",
             b'{"type": "FeatureCollection", "features": [{"type": "Feature"}], '
             b'"features": []}',
             b'{"type": "FeatureCollection", "features": [NaN]}',
             b'{"features": [' + b"[" * 100_000 + b"]" * 100_000 + b"]}"]
    for k, data in enumerate(cases):
        path = tmp_path / f"c{k}.geojson"
        path.write_bytes(data)
        for keep in (None, ("height", "name")):
            _same(_streamed(path, keep), _reference(path, keep))


def test_the_streamed_reader_agrees_with_json_loads_on_mutations(tmp_path):
    # Random mutations of a valid file (tests/cli/test_reader_properties.py's), each read both
    # ways: the same features, or the same message.
    from hypothesis import given, settings
    from hypothesis import strategies as st

    from tests.cli.test_reader_properties import mutated

    count = []

    @settings(max_examples=300, deadline=None, derandomize=True)
    @given(data=st.one_of(mutated(SEED), mutated(json.dumps(json.loads(SEED)).encode())))
    def check(data):
        path = tmp_path / "m.geojson"
        path.write_bytes(data)
        expected = _reference(path, None)
        _same(_streamed(path, None), expected)
        count.append(isinstance(expected, str))

    check()
    assert 0 < sum(count) < len(count)  # both outcomes were drawn
