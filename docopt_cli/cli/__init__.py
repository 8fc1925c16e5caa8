"""The presentation layer: the typer commands (``app``), reports, terminal rendering and
figures."""

from .app import app

__all__ = ["app"]
