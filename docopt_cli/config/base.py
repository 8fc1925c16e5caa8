"""The base of the config models: unknown keys are refused (a misspelt key is an error, not
a default), a validated model is frozen, and numbers must be finite."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict


class Model(BaseModel):
    """A config model: ``extra="forbid"``, frozen, no infinities or NaN."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)
