"""The presentation layer: the typer commands (``app``), terminal rendering, figures and the
map (the reports they write are :mod:`docopt_cli.reports`)."""

from .app import app
from .sweep_cmd import sweep

# doc-aero sweep, registered here so that app.py does not import sweep_cmd.py (which imports
# app.py): its module imports only typer; the work is imported when it runs.
app.command(name="sweep")(sweep)

__all__ = ["app"]
