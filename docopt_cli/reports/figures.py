"""matplotlib for the reports' figures (an optional extra): :func:`pyplot` (``--plot`` without
matplotlib is :class:`PlotUnavailable`) and :func:`png`, a figure as PNG bytes, so that
figures are written atomically with the other reports. The figures themselves are the CLI's
(``cli/plots.py``) and the sweep's (``sweep/plots.py``)."""

from __future__ import annotations

import io


class PlotUnavailable(Exception):
    """matplotlib is not installed."""


def pyplot():
    """``matplotlib.pyplot`` on the Agg backend.

    Raises
    ------
    PlotUnavailable
        When matplotlib is not installed.
    """
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise PlotUnavailable("--plot needs matplotlib: pip install 'doc-aero[plot]' "
                              "(or pip install matplotlib)") from None
    return plt


def png(fig) -> bytes:
    """The figure as PNG bytes (110 dpi, tight), then closed."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight")
    fig.clf()
    import matplotlib.pyplot as plt

    plt.close(fig)
    return buf.getvalue()
