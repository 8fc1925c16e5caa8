"""MkDocs hooks: the pages generated from the code at every build, so they cannot drift.

- ``config-reference.md``: the marker ``<!-- generated: config reference -->`` becomes the
  tables of every config model (``config_reference.markdown()``).
- ``api.md``: the marker ``<!-- generated: api -->`` becomes one mkdocstrings block per name of
  ``docopt_cli.__all__``, at the module that defines it.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

CONFIG_MARKER = "<!-- generated: config reference -->"
API_MARKER = "<!-- generated: api -->"


def api_markdown() -> str:
    """One ``::: module.name`` block per public name of ``docopt_cli`` (``__version__`` aside)."""
    import docopt_cli

    blocks = []
    for name in docopt_cli.__all__:
        if name == "__version__":
            continue
        module = docopt_cli._EXPORTS[name]
        blocks.append(f"::: {module}.{name}\n")
    return "\n".join(blocks)


def on_page_markdown(markdown, page, config, files, **kwargs):
    """Replace the markers of the generated pages by what the code says today."""
    if CONFIG_MARKER in markdown:
        spec = importlib.util.spec_from_file_location(
            "config_reference", Path(__file__).with_name("config_reference.py"))
        assert spec is not None and spec.loader is not None
        config_reference = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(config_reference)
        markdown = markdown.replace(CONFIG_MARKER, config_reference.markdown())
    if API_MARKER in markdown:
        markdown = markdown.replace(API_MARKER, api_markdown())
    return markdown
