"""Tests written for the second audit of round three (docs/mutation-audit.md, "Round three,
second audit"): each against a reference of its own, for a mutant of
bench/mutation_audit_round3b.py the suite missed."""

from __future__ import annotations

import json

import pytest

from docopt_cli.geo import memory


def _python_width(text: str) -> int:
    """The bytes a character of ``text`` takes in CPython (PEP 393), from its code points."""
    top = max(map(ord, text), default=0)
    return 1 if top < 256 else 2 if top < 65536 else 4


def _collection(name: str) -> str:
    ring = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 0.0]]
    return json.dumps({"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": {"name": name},
         "geometry": {"type": "Polygon", "coordinates": [ring]}}]}, ensure_ascii=False)


# --- mutant 29: reading holds the file's bytes and its text at once ---------------------------

@pytest.mark.parametrize("letter", ["a", "ö", "Ж", "東", "🏠"])
def test_the_reading_estimate_holds_the_bytes_and_the_text_together(tmp_path, letter):
    import sys

    text = _collection(letter * 200_000)  # one feature whose name is most of the file
    path = tmp_path / "city.geojson"
    path.write_text(text, encoding="utf-8")
    data = path.read_bytes()
    decoded = data.decode("utf-8")
    # the reference: what CPython holds while the text is decoded from the bytes read
    held = sys.getsizeof(data) + sys.getsizeof(decoded)
    assert _python_width(decoded) * len(decoded) > 0.99 * sys.getsizeof(decoded) - 100
    reading, _ = memory.geojson_bytes(memory.count_geojson(path))
    assert reading >= held
    if letter == "a":  # ASCII: one byte a character both ways, so the bound is tight
        assert reading <= held + 20_000


# --- mutant 33: a features member given twice: the last one counts, as in json.loads ---------

@pytest.mark.parametrize("last", ['{}', '"none"', '3', 'null', '{"a": [1]}'])
def test_a_later_features_member_that_is_not_a_list_wins_as_in_json_loads(tmp_path, last):
    from docopt_cli.geo.features import GeoError, read_geojson

    first = json.loads(_collection("a"))["features"]
    text = ('{"type": "FeatureCollection", "features": ' + json.dumps(first) +
            ', "features": ' + last + '}')
    assert not isinstance(json.loads(text)["features"], list)  # the reference's reading
    path = tmp_path / "twice.geojson"
    path.write_text(text)
    with pytest.raises(GeoError, match="its features member must be a list"):
        read_geojson(path)
