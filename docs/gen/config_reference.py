"""The config reference (docs/config-reference.md), generated from the pydantic models.

Run by the MkDocs hook (``docs/gen/hooks.py``) at every build, so the page cannot drift from
the models: every field of every model a solve, plan or sweep file may hold, with its type
(a quantity's SI unit), description, default and bounds. ``python docs/gen/config_reference.py``
prints the Markdown.
"""

from __future__ import annotations

import re
import typing
from typing import Any

#: The top-level files and the models they are made of, in the order of the page.
TOP = (("solve", "docopt_cli.config:SolveConfig"), ("plan", "docopt_cli.config:PlanConfig"),
       ("sweep", "docopt_cli.sweep.spec:SweepFile"))
_BOUND_WORDS = {"gt": ">", "ge": ">=", "lt": "<", "le": "<=", "max_length": "length <=",
                "min_length": "length >="}


def _load(path: str) -> Any:
    from importlib import import_module

    module, name = path.split(":")
    return getattr(import_module(module), name)


def models() -> dict[str, Any]:
    """Every model of the three files by class name, each file's own models in order."""
    from docopt_cli.config.schema import _models

    out: dict[str, Any] = {}
    for _, path in TOP:
        for name, cls in _models(_load(path)).items():
            out.setdefault(name, cls)
    return out


def _anchor(name: str) -> str:
    return name.lower()


def _unit(metadata) -> str | None:
    """A quantity's SI unit, from the JSON schema the quantity types attach."""
    from pydantic import WithJsonSchema

    for item in metadata:
        if isinstance(item, WithJsonSchema) and item.json_schema:
            text = item.json_schema.get("description", "")
            found = re.match(r"number in (.+?), or a string", text)
            if found:
                unit = found.group(1)
                return "-" if unit == "1" else unit
            if text:
                return text
    return None


def type_text(annotation, metadata=()) -> str:
    """A readable type: ``quantity [m^2]``, ``int``, a link to a nested model, unions by ``|``."""
    from pydantic import BaseModel

    unit = _unit(metadata)
    if unit is not None and annotation is float:
        return f"quantity \\[{unit}\\]" if not unit.startswith(("energy", "an ", "a ")) else unit
    origin = typing.get_origin(annotation)
    if origin is typing.Annotated:
        base, *extra = typing.get_args(annotation)
        return type_text(base, tuple(extra) + tuple(metadata))
    if origin is typing.Union or str(origin) == "<class 'types.UnionType'>":
        parts = [type_text(arg) for arg in typing.get_args(annotation)]
        return " or ".join(dict.fromkeys(p for p in parts if p != "null")) + (
            " or null" if "null" in parts else "")
    if origin is typing.Literal:
        return " or ".join(f"`{arg!r}`" for arg in typing.get_args(annotation))
    if origin in (list, tuple):
        args = [a for a in typing.get_args(annotation) if a is not Ellipsis]
        inner = ", ".join(dict.fromkeys(type_text(a) for a in args)) or "any"
        return f"list of {inner}"
    if origin is dict:
        key, value = typing.get_args(annotation) or (Any, Any)
        return f"mapping of {type_text(key)} to {type_text(value)}"
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        if unit is not None:
            return f"{unit} ([{annotation.__name__}](#{_anchor(annotation.__name__)}))"
        return f"[{annotation.__name__}](#{_anchor(annotation.__name__)})"
    if annotation is type(None):
        return "null"
    if annotation is Any:
        return "any"
    if isinstance(annotation, type):
        return annotation.__name__
    return str(annotation).replace("typing.", "")


def bounds(info) -> str:
    """The field's bounds (``> 0, <= 1``), those of its members' types included."""
    found: list[str] = []

    def visit(metadata):
        for item in metadata:
            for key, word in _BOUND_WORDS.items():
                value = getattr(item, key, None)
                if value is not None and type(item).__name__ != "FieldInfo":
                    found.append(f"{word} {value:g}" if isinstance(value, float)
                                 else f"{word} {value}")
            if type(item).__name__ == "FieldInfo":
                visit(item.metadata)

    def walk(annotation):
        if typing.get_origin(annotation) is typing.Annotated:
            visit(typing.get_args(annotation)[1:])
        for arg in typing.get_args(annotation):
            if arg is not annotation:
                walk(arg)

    visit(info.metadata)
    walk(info.annotation)
    words = list(dict.fromkeys(found))
    for low, high in [(w, w.replace("length >=", "length <=")) for w in words
                      if w.startswith("length >=")]:
        if high in words:  # a fixed length: "length 2"
            words[words.index(low)] = low.replace(">= ", "")
            words.remove(high)
    return ", ".join(words)


def default_text(info) -> str:
    """``required``, or the default as YAML would write it."""
    from pydantic import BaseModel
    from pydantic_core import PydanticUndefined

    if info.is_required():
        return "required"
    value = info.default_factory() if info.default_factory is not None else info.default
    if value is PydanticUndefined:
        return "required"
    if value is None:
        return "none"
    if isinstance(value, BaseModel):
        return "its fields' defaults"
    if isinstance(value, bool):
        return "`true`" if value else "`false`"
    if isinstance(value, float):
        return f"`{value:g}`"
    return f"`{value}`"


def _cell(text: str, escape: bool = True) -> str:
    text = " ".join(str(text).split()).replace("|", "\\|")
    # Brackets in descriptions ("in [0, 1] [-]") would read as Markdown reference links.
    return text.replace("[", "\\[").replace("]", "\\]") if escape else text


def model_table(cls) -> str:
    """The Markdown section of one model: its docstring and a table of its fields."""
    doc = " ".join((cls.__doc__ or "").strip().split("\n\n")[0].split())
    lines = [f"### {cls.__name__}", "", doc, "",
             "| field | type [SI unit] | default | bounds | description |",
             "|---|---|---|---|---|"]
    for name, info in cls.model_fields.items():
        key = info.alias or name
        lines.append("| " + " | ".join((
            f"`{key}`", _cell(type_text(info.annotation, info.metadata), escape=False),
            _cell(default_text(info)), _cell(bounds(info)),
            _cell(info.description or ""))) + " |")
    return "\n".join(lines) + "\n"


def markdown() -> str:
    """The whole generated reference (without the page's hand-written introduction)."""
    from docopt_cli.config.schema import _models

    done: set[str] = set()
    parts = []
    for kind, path in TOP:
        parts.append(f"## Models of a {kind} file\n")
        for name, cls in _models(_load(path)).items():
            if name in done:
                continue
            done.add(name)
            parts.append(model_table(cls))
    return "\n".join(parts)


if __name__ == "__main__":
    print(markdown())
