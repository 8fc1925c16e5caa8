"""numba, optional (the ``fast`` extra, also in ``geo``, ``osm`` and ``test``), and the jit
options of the package's compiled kernels (:mod:`.exact._polyanya_numba`,
:mod:`.exact._tangent_numba`, :mod:`.obstacles._segments_numba`): compiled code cached on
disk, numpy's error model, the GIL released. Without numba,
:func:`jit` returns the function as it is and :data:`AVAILABLE` is False."""

from __future__ import annotations

try:
    import numba
except ImportError:  # pragma: no cover - exercised when numba is absent
    numba = None  # type: ignore[assignment]

#: Whether the compiled planners are compiled (numba is installed).
AVAILABLE = numba is not None


def jit(function, **options):
    """``numba.njit`` with the package's options (and ``options``, for instance
    ``inline="always"``), or ``function`` itself without numba."""
    if numba is None:  # pragma: no cover
        return function
    return numba.njit(cache=True, error_model="numpy", nogil=True, **options)(function)
