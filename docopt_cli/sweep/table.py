"""The results table of a sweep: its columns, ``results.csv`` and ``results.parquet``."""

from __future__ import annotations

import csv
import io
import json
from typing import Any

#: Columns that come first, in this order, when present.
LEADING = ("case", "case_id", "origin", "destination")
#: Columns right after the inputs.
STATUS = ("exit_class", "success", "status", "message")


def columns(rows: list[dict[str, Any]]) -> list[str]:
    """Every column of the rows: the case, its inputs, its class and status, then the summary
    fields in the order they first appear (rows sorted by case)."""
    seen: dict[str, None] = {}
    for row in rows:
        for key in row:
            seen.setdefault(key, None)
    names = list(seen)
    inputs = [n for n in names if n.startswith("input.")]
    head = [n for n in LEADING if n in seen] + inputs + [n for n in STATUS if n in seen]
    return head + [n for n in names if n not in head]


def _text(value) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, (list, dict)):
        return json.dumps(value)
    return str(value)


def to_csv(rows: list[dict[str, Any]], names: list[str]) -> str:
    """The rows as CSV text (floats as the shortest text that reads back the same)."""
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(names)
    for row in rows:
        writer.writerow([_text(row.get(n)) for n in names])
    return buf.getvalue()


def to_parquet(rows: list[dict[str, Any]], names: list[str]) -> bytes | None:
    """The rows as Parquet bytes, or None without pyarrow."""
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return None
    arrays = {}
    for n in names:
        values = [row.get(n) for row in rows]
        try:
            arrays[n] = pa.array(values)
        except (pa.ArrowInvalid, pa.ArrowTypeError):  # mixed kinds: keep the CSV's text
            arrays[n] = pa.array([None if v is None else _text(v) for v in values],
                                 type=pa.string())
    buf = io.BytesIO()
    pq.write_table(pa.table(arrays), buf)
    return buf.getvalue()
