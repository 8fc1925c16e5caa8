"""JSON Schemas (draft 2020-12) of the config files, for editors (``doc-aero schema``).

Pydantic's schemas are adjusted to what the files really accept: a section may be the path of
a YAML file that holds it (``aircraft: aircraft/efanx.yaml``), and the bounds of quantities
(which pydantic writes as its own ``gt``/``le`` keys where a field takes a number or a string
with units) become JSON Schema's ``exclusiveMinimum``/``maximum`` on the number (a string with
units is checked by doc-aero itself; the bound is named in the description).
"""

from __future__ import annotations

from typing import Any

#: Draft of the schemas.
DRAFT = "https://json-schema.org/draft/2020-12/schema"
_BOUNDS = {"gt": ("exclusiveMinimum", ">"), "ge": ("minimum", ">="),
           "lt": ("exclusiveMaximum", "<"), "le": ("maximum", "<=")}
#: The kinds of files ``doc-aero schema`` describes.
KINDS = ("solve", "plan", "sweep")


def json_schema(kind: str) -> dict[str, Any]:
    """The schema of ``solve``, ``plan`` or ``sweep`` files.

    Raises
    ------
    ValueError
        For another kind.
    """
    from ..sweep.spec import SweepFile
    from . import PlanConfig, SolveConfig
    from .solve import SECTIONS

    models: dict[str, Any] = {"solve": SolveConfig, "plan": PlanConfig, "sweep": SweepFile}
    if kind not in models:
        raise ValueError(f"unknown kind {kind!r}; use {', '.join(KINDS)}")
    model = models[kind]
    schema = model.model_json_schema(by_alias=True)
    _bounds(schema)
    _field_bounds(model, schema)
    if kind != "sweep":
        sections = SECTIONS + tuple(getattr(model, "EXTRA_SECTIONS", ()))
        for name, prop in schema.get("properties", {}).items():
            if name in sections:
                schema["properties"][name] = {
                    "anyOf": [prop, {"type": "string", "description": (
                        f"A YAML file holding the {name} section, relative to this file.")}],
                    "description": prop.get("description", ""),
                }
    return {"$schema": DRAFT, **schema}


def _bounds(node: Any) -> None:
    """Move pydantic's ``gt``/``ge``/``lt``/``le`` keys into the number branches (in place)."""
    if isinstance(node, list):
        for item in node:
            _bounds(item)
        return
    if not isinstance(node, dict):
        return
    found = {key: node.pop(key) for key in list(node) if key in _BOUNDS}
    if found:
        _apply(node, _number_branches(node), found)
    for value in node.values():
        _bounds(value)


def _number_branches(node: dict) -> list[dict]:
    """The ``{"type": "number"}`` (or integer) schemas a node accepts, itself included."""
    if node.get("type") in ("number", "integer"):
        return [node]
    out = []
    for key in ("anyOf", "oneOf"):
        for branch in node.get(key, []):
            if isinstance(branch, dict):
                out.extend(_number_branches(branch))
    return out


def _models(model, seen=None) -> dict[str, Any]:
    """``model`` and every pydantic model its fields may hold, by class name."""
    import typing

    from pydantic import BaseModel

    seen = {} if seen is None else seen
    if model.__name__ in seen:
        return seen
    seen[model.__name__] = model

    def visit(annotation):
        if isinstance(annotation, type) and issubclass(annotation, BaseModel):
            _models(annotation, seen)
        for arg in typing.get_args(annotation):
            visit(arg)

    for info in model.model_fields.values():
        visit(info.annotation)
    return seen


def _field_bounds(model, schema: dict) -> None:
    """The bounds of ``Field(gt=..., le=...)`` that pydantic leaves out of a field whose
    type has a schema of its own (a quantity: a number or a string with units), put on the
    field's number branches and named in its description."""
    import annotated_types as at

    kinds = {at.Gt: "gt", at.Ge: "ge", at.Lt: "lt", at.Le: "le"}
    defs = schema.get("$defs", {})
    for name, cls in _models(model).items():
        target = schema if cls is model else defs.get(name)
        if target is None:
            continue
        props = target.get("properties", {})
        for field_name, info in cls.model_fields.items():
            prop = props.get(info.alias or field_name)
            if prop is None:
                continue
            found = {}
            for item in info.metadata:
                for kind, key in kinds.items():
                    if isinstance(item, kind):
                        found[key] = float(getattr(item, key))
            branches = _number_branches(prop)
            if not found or not branches or any(
                    _BOUNDS[k][0] in b for b in branches for k in found):
                continue
            _apply(prop, branches, found)


def _apply(node: dict, branches: list[dict], found: dict[str, float]) -> None:
    """Put the bounds ``found`` (``gt``: value, ...) on the number ``branches`` of ``node``
    as JSON Schema's keywords, and name them in its description."""
    for branch in branches:
        for key, value in found.items():
            branch[_BOUNDS[key][0]] = value
    words = ", ".join(f"{_BOUNDS[k][1]} {v:g}" for k, v in found.items())
    node["description"] = (node.get("description", "") + f" ({words})").strip()
