"""The memory size parser (``planner.memory_limit``) reads its number with the quantities'
parser (:func:`~docopt_cli.config.quantities.split_number`) since issue 27; before, it had a
regex of its own. The old parser is kept here, verbatim, as the oracle: every input it
accepted gives the same number of bytes (to the last bit), every input it refused the same
message."""

from __future__ import annotations

import math
import re

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from docopt_cli.config.quantities import to_memory_size

#: The old parser's table (config/plan.py before issue 27's round two).
OLD_BYTE_UNITS = {"b": 1.0, "kb": 1e3, "mb": 1e6, "gb": 1e9, "tb": 1e12, "kib": 2.0 ** 10,
                  "mib": 2.0 ** 20, "gib": 2.0 ** 30, "tib": 2.0 ** 40}


def old_bytes(value):
    """``config.plan._bytes`` as it was, verbatim but for the table's name."""
    if value is None:
        return value
    if isinstance(value, bool):
        raise ValueError("expected a number of bytes or a string such as \"8 GB\", not a "
                         "boolean")
    if isinstance(value, (int, float)):
        if not math.isfinite(float(value)):
            raise ValueError("must be a finite number of bytes")
        return float(value)
    if isinstance(value, str):
        m = re.fullmatch(r"\s*(\d+(?:\.\d*)?|\.\d+)(?:[eE]([+-]?\d{1,2}))?\s*([A-Za-z]*)\s*",
                         value)
        unit = m.group(3).lower() if m else ""
        if m is None or (unit not in OLD_BYTE_UNITS and unit != ""):
            raise ValueError(f"cannot read {value[:40]!r} as a memory size (write e.g. "
                             "\"8 GB\" or \"512 MiB\")")
        number = float(m.group(1)) * (10.0 ** int(m.group(2)) if m.group(2) else 1.0)
        return number * OLD_BYTE_UNITS.get(unit, 1.0)
    raise ValueError(f"expected a number of bytes or a string such as \"8 GB\", got "
                     f"{type(value).__name__}")


def outcome(parse, value):
    """``("ok", bytes)`` or ``("refused", type, message)``."""
    try:
        return ("ok", parse(value))
    except Exception as exc:  # the type matters too: pydantic reports a ValueError's text
        return ("refused", type(exc), str(exc))


ACCEPTED = ["8 GB", "8GB", "8 gb", "8 Gb", "512 MiB", "512mib", "1.5 TiB", "1e9", "1E9",
            "1e+06 B", "1e-3 TB", "2.5e1 kB", ".5 GB", "5. GB", "  8 GB  ", "\t8\nGB\n",
            "8\xa0GB", "\u20038 MB\u2003", "1000000", "1.1e7", "1.1e7 B", "0.1e7", "3.3e14",
            "99e99 b", "7 kib", "9" * 400, "\u0663 GB", "1e05 GB", "0 GB", "1 b",
            8_000_000_000, 1e6, 0, 2 ** 60, None]
REFUSED = ["-1 GB", "+1 GB", "- 1 GB", "1e100 B", "1e123 GB", "1e1234", "1e GB", "1e",
           "1.2.3 GB", "1,5 GB", "1_000 MB", "1 000 MB", "8 G B", "8 GBs", "8 PB", "8 KB/s",
           "8 \u212aB", "8 GB!", "GB", "", "   ", "e9", ".", "..5", "0x10", "inf", "nan",
           "infinity GB", "1 e6", "8 GB 8", "1e+", "8 Γ", "x" * 60, "9" * 41 + " furlongs",
           True, False, float("inf"), float("nan"), -float("inf"), [8], {"gb": 8}, b"8 GB"]


@pytest.mark.parametrize("value", ACCEPTED, ids=repr)
def test_what_the_old_parser_accepted_gives_the_same_bytes(value):
    old = outcome(old_bytes, value)
    assert old[0] == "ok"  # the list is what the old parser accepted
    assert outcome(to_memory_size, value) == old


@pytest.mark.parametrize("value", REFUSED, ids=repr)
def test_what_the_old_parser_refused_is_refused_with_the_same_message(value):
    old = outcome(old_bytes, value)
    assert old[0] == "refused"  # the list is what the old parser refused
    assert outcome(to_memory_size, value) == old


@settings(max_examples=2000, deadline=None)
@given(st.text(alphabet="0123456789.eE+- \t\n\xa0\u0663kKmMgGtTiIbBx,_\u212a", max_size=14))
def test_any_string_gets_the_old_parsers_answer(text):
    assert outcome(to_memory_size, text) == outcome(old_bytes, text)


def test_the_planner_config_reads_memory_limit_so():
    # Through the model: the parser's number, then the range check of PlannerConfig.
    from pydantic import ValidationError

    from docopt_cli.config.plan import PlannerConfig

    assert PlannerConfig(memory_limit="512 MiB").memory_limit == 512 * 2.0 ** 20
    with pytest.raises(ValidationError, match="cannot read '-8 GB' as a memory size"):
        PlannerConfig(memory_limit="-8 GB")
    with pytest.raises(ValidationError, match="must be between 1 MB and 1 PB, not 1e\\+99"):
        PlannerConfig(memory_limit="1e99 B")
