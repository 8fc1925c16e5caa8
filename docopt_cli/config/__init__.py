"""The config edge: YAML files validated by pydantic models and converted to SI.

``quantities`` parses numbers with units (pint) into typed fields, ``files`` reads YAML safely,
``errors`` turns validation errors into one line per field, ``solve`` and ``plan`` hold the
models of the two commands. :func:`load_config` ties them together.
"""

from __future__ import annotations

import os
from pathlib import Path

from pydantic import ValidationError

from .errors import ConfigError, format_errors
from .files import load_document
from .solve import SECTIONS, SolveConfig

__all__ = ["ConfigError", "PlanConfig", "SolveConfig", "config_model_for", "load_config",
           "load_problem", "resolved"]


def _check_path(path) -> None:
    if not isinstance(path, (str, os.PathLike)):
        raise TypeError(f"path must be a str or os.PathLike, not {type(path).__name__}")


def load_config(path, model=None):
    """Load, resolve and validate a config file.

    Parameters
    ----------
    path : str or Path
        The YAML file.
    model : type, optional
        The pydantic model of the whole config (:class:`SolveConfig` for ``solve``); by
        default :class:`PlanConfig` when the file has a ``city`` section, else
        :class:`SolveConfig`.

    Returns
    -------
    pydantic.BaseModel
        The validated config.

    Raises
    ------
    ConfigError
        With one line per problem.
    """
    _check_path(path)
    path = Path(path)
    model = model or config_model_for(path)
    data, sources = load_document(path, SECTIONS + getattr(model, "EXTRA_SECTIONS", ()))
    has_city = "city" in data
    is_plan = model.__name__ == "PlanConfig"
    if model is SolveConfig and has_city:
        raise ConfigError(f"{path}: this is a plan config (it has a city section): run "
                          "doc-aero plan")
    if is_plan and not has_city:
        raise ConfigError(f"{path}: this is a solve config (it has no city section): run "
                          "doc-aero solve, or add a city and mission.start / mission.goal")
    base_dirs = {name: Path(sources.get(name, path)).parent for name in data}
    try:
        warnings: list[str] = []
        cfg = model.model_validate(data, context={"base_dirs": base_dirs,
                                                  "warnings": warnings})
        cfg._warnings = warnings
        return cfg
    except ValidationError as exc:
        raise ConfigError(format_errors(exc, model, sources)) from None


def config_model_for(path):
    """The model of a config file: :class:`PlanConfig` when it has a ``city`` section."""
    from .files import read_yaml

    data = read_yaml(Path(path))
    if isinstance(data, dict) and "city" in data:
        from .plan import PlanConfig

        return PlanConfig
    return SolveConfig


def __getattr__(name: str):
    # The plan models are imported when first used: ``doc-aero solve`` never builds them.
    if name == "PlanConfig":
        from .plan import PlanConfig

        return PlanConfig
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def resolved(cfg) -> dict:
    """The validated config as plain data in SI units (and USD), for ``doc-aero validate``."""
    data = cfg.model_dump(mode="json")
    mission = data["mission"]
    mission["initial_weight"] = cfg.mission.weight
    mission["air_density"] = cfg.mission.density
    mission["initial_charge"], mission["reserve_charge"] = cfg._charges(cfg.mission)
    for key in ("initial_mass", "initial_soc", "reserve_soc"):
        mission.pop(key, None)
    if mission.get("profile") == "cruise":  # the level cruise: no whole-flight keys to show
        from .flight import FlightFields

        for key in FlightFields.model_fields:
            mission.pop(key, None)
        for key in ("max_climb_rate", "max_descent_rate", "vtol"):
            if data["aircraft"].get(key) is None:
                data["aircraft"].pop(key, None)
    elif "profile" in mission:  # a whole flight: the ISA's density at each altitude
        mission.pop("air_density", None)
    if data["aircraft"].get("ceiling", 0) is None:  # as before the key existed
        data["aircraft"].pop("ceiling")
    return data


def load_problem(path):
    """The cruise problem of a solve config, in SI: ``load_config(path).problem()``.

    Raises
    ------
    ConfigError
        When the config is invalid, or is a plan config (use :func:`docopt_cli.run_plan`).
    """
    _check_path(path)
    if config_model_for(path) is not SolveConfig:
        raise ConfigError(f"{path}: a plan config (it has a city) has no single cruise problem; "
                          "use load_config and run_plan")
    return load_config(path, SolveConfig).problem()
