"""Config errors, and pydantic's validation errors as one line per field with its dotted path."""

from __future__ import annotations

import difflib
import re

from pydantic import BaseModel, ValidationError


class ConfigError(Exception):
    """An invalid config: ``problems`` holds one line per problem, each naming its field."""

    def __init__(self, problems):
        if isinstance(problems, str):
            problems = [problems]
        self.problems = list(problems)
        super().__init__("; ".join(self.problems))


def field_names(model, loc):
    """Field names of the model reached by following ``loc`` from ``model``, if any."""
    import typing

    for part in loc:
        if not isinstance(part, str) or model is None:
            return []
        field = model.model_fields.get(part)
        if field is None:
            return []
        ann = field.annotation
        candidates = [ann, *typing.get_args(ann)]
        model = next((c for c in candidates
                      if isinstance(c, type) and issubclass(c, BaseModel)), None)
    return list(model.model_fields) if model is not None else []


def format_errors(exc: ValidationError, model, sources) -> list[str]:
    """One line per problem: ``dotted.path: message`` (with the source file of the section)."""
    lines = []
    for err in exc.errors(include_url=False):
        # Drop the tags of discriminated unions ("{full, empty}"): the path names fields only.
        # The key an unknown-key error names is the user's, whatever it looks like ("{").
        raw = tuple(err["loc"])
        keep = raw[-1:] if err["type"] == "extra_forbidden" else ()
        loc = tuple(p for p in raw[:len(raw) - len(keep)] if not (
            isinstance(p, str) and p.startswith("{") and p.endswith("}"))) + keep
        path = ".".join(str(p) for p in loc)
        msg = err["msg"]
        for prefix in ("Value error, ", "Assertion failed, "):
            if msg.startswith(prefix):
                msg = msg[len(prefix):]
        kind = err["type"]
        if kind == "extra_forbidden":
            names = field_names(model, loc[:-1])
            close = difflib.get_close_matches(str(loc[-1]), names, n=1)
            msg = "unknown key" + (f"; did you mean {close[0]!r}?" if close else
                                   (f"; valid keys: {', '.join(names)}" if names else ""))
        elif kind == "missing":
            msg = "required field is missing"
        elif kind == "model_type" or kind == "dict_type":
            msg = f"must be a mapping of fields, not {type(err.get('input')).__name__}"
        sub = re.match(r"^([a-z_][a-z0-9_]*): ", msg)
        if sub and sub.group(1) in field_names(model, loc):
            path = f"{path}.{sub.group(1)}" if path else sub.group(1)
            msg = msg[sub.end():]
        src = sources.get(str(loc[0])) if loc else None
        where = f" (in {src})" if src else ""
        for i, line in enumerate(msg.split("\n")):
            if i == 0:
                lines.append(f"{path}: {line}{where}" if path else f"{line}{where}")
            else:
                lines.append(line if ":" in line else f"{path}: {line}")
    return lines
