"""``python -m docopt_cli``: the command line."""

from .cli.app import app

app(prog_name="doc-aero")
