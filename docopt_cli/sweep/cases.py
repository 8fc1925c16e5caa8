"""A case as a config: the base's data with the case's fields set, validated by the models of
solve or plan, its identifier and its inputs in SI."""

from __future__ import annotations

import datetime
import hashlib
import json
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from ..config import resolved
from ..config.errors import ConfigError, format_errors
from .spec import EITHER_OR, Case, model_for

_PARTNERS = {p: [q for q in group if q != p] for group in EITHER_OR for p in group}


class CaseInvalid(Exception):
    """A case that does not validate: ``problems`` are lines naming the case and the field."""

    def __init__(self, problems: list[str]):
        super().__init__("; ".join(problems))
        self.problems = problems


def si_base(kind: str, base: dict, base_dirs: dict) -> dict:
    """The base's data with every field it sets in SI, as validated (so that a case does not
    parse the base's units again); the data as given when the base alone does not validate
    (a field that the sweep sets may be missing from it)."""
    model = model_for(kind)
    try:
        cfg = model.model_validate(base, context={"base_dirs": {
            name: Path(d) for name, d in base_dirs.items()}})
    except (ValidationError, ValueError, ConfigError):
        return base
    out = dict(base)
    for name, value in base.items():
        section: Any = getattr(cfg, name, None)
        if isinstance(value, dict) and section is not None and hasattr(section, "model_dump"):
            out[name] = section.model_dump(exclude_unset=True)
    return out


def case_data(base: dict, values: dict[str, Any]) -> dict:
    """The base config's data with the case's fields set (copying only what changes).

    A value ``None`` removes the field (its default applies); setting one field of an
    either/or pair removes the other.
    """
    data = dict(base)
    copied: set[tuple[str, ...]] = set()

    def parent(parts: tuple[str, ...], last: str) -> dict:
        """The section at ``parts`` (copied, made where missing), into which ``last`` goes."""
        node = data
        for depth in range(1, len(parts) + 1):
            key = parts[depth - 1]
            child = node.get(key)
            if child is None:
                child = {}
            elif not isinstance(child, dict):
                field = parts[depth] if depth < len(parts) else last
                raise CaseInvalid([f"{'.'.join(parts[:depth])}: is a value, not a section: "
                                   f"it has no field {field}"])
            if parts[:depth] not in copied:
                child = dict(child)
                copied.add(parts[:depth])
            node[key] = child
            node = child
        return node

    for path in values:
        for other in _PARTNERS.get(path, ()):
            *head, last = other.split(".")
            node = parent(tuple(head), last)
            node.pop(last, None)
    for path, value in values.items():
        *head, last = path.split(".")
        node = parent(tuple(head), last)
        if value is None:
            node.pop(last, None)
        else:
            node[last] = value
    return data


def validate_case(kind: str, base: dict, base_dirs: dict, case: Case):
    """The validated config of a case.

    Raises
    ------
    CaseInvalid
        With one line per problem, each starting with the case's label.
    """
    model = model_for(kind)
    label = case.label()
    try:
        data = case_data(base, case.values)
        dirs = {name: d if isinstance(d, Path) else Path(d) for name, d in base_dirs.items()}
        return model.model_validate(data, context={"base_dirs": dirs})
    except CaseInvalid as exc:
        raise CaseInvalid([f"{label}: {line}" for line in exc.problems]) from None
    except ValidationError as exc:
        raise CaseInvalid([f"{label}: {line}" for line in format_errors(exc, model, {})]) \
            from None
    except (ConfigError, ValueError) as exc:
        problems = exc.problems if isinstance(exc, ConfigError) else [str(exc)]
        raise CaseInvalid([f"{label}: {line}" for line in problems]) from None


def case_id(cfg, extra: str = "") -> str:
    """A hash of the case's resolved inputs (the config in SI, as ``doc-aero validate``
    prints it), 16 hex digits."""
    text = json.dumps(resolved(cfg), sort_keys=True, allow_nan=False, default=str)
    return hashlib.sha256((extra + text).encode()).hexdigest()[:16]


def case_inputs(cfg, case: Case) -> dict[str, Any]:
    """``input.<path>`` of each field the case sets, in SI as validated (lists as JSON)."""
    out: dict[str, Any] = {}
    for path in case.values:
        if case.origin is not None and path in ("mission.start", "mission.goal"):
            continue
        node: Any = cfg
        for part in path.split("."):
            node = getattr(node, part, None)
            if node is None:
                break
        if hasattr(node, "model_dump"):
            node = node.model_dump(mode="json")
        if isinstance(node, (datetime.datetime, datetime.date)):  # a weather departure
            node = node.isoformat().replace("+00:00", "Z")
        out[f"input.{path}"] = json.dumps(node) if isinstance(node, (list, dict)) else node
    return out
