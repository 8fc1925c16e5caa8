"""The one bracketed root search of the whole flight's outer loops (the price of a ground
metre without a cruise, the reserve's landing charge, the arrival's time price)."""

from __future__ import annotations


def illinois(fn, a: float, fa: float, b: float, fb: float, ftol: float, xtol: float,
             maxiter: int = 100):
    """A root of ``fn`` between ``a`` and ``b`` (``fa = fn(a)`` and ``fb = fn(b)`` of opposite
    signs) by the Illinois method: regula falsi that halves the kept end's value when the same
    end is kept twice running (superlinear, never slower than bisection by much).

    ``fn`` returns a float, or None where it cannot be evaluated (the search stops there).
    Stops where ``|fn| <= ftol`` or the bracket is within ``xtol``.

    Returns
    -------
    tuple or None
        ``(x, fn(x))`` of the last point evaluated (or of the better end, if it already
        meets ``ftol``); None where ``fn`` failed.
    """
    best, f_best = (a, fa) if abs(fa) < abs(fb) else (b, fb)
    side = 0
    for _ in range(maxiter):
        if abs(f_best) <= ftol or abs(b - a) <= xtol:
            break
        c = b - fb * (b - a) / (fb - fa) if fb != fa else 0.5 * (a + b)
        if not min(a, b) < c < max(a, b):
            c = 0.5 * (a + b)
        fc = fn(c)
        if fc is None:
            return None
        best, f_best = c, fc
        if (fc > 0) == (fb > 0):
            b, fb = c, fc
            if side == -1:
                fa *= 0.5
            side = -1
        else:
            a, fa, b, fb = b, fb, c, fc
            side = 1
    return best, f_best
