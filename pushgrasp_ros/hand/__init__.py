import math


def metres(a: float) -> str:
    """An aperture (m) as messages write it: two decimals on whole centimetres (0.30), four otherwise (0.0950)."""
    return f"{a:.2f}" if abs(round(a, 2) - a) < 1e-12 else f"{a:.4f}"


def bracketed_root(f, lo: float, hi: float, xtol: float = 1e-12, rtol: float = 4 * 2.220446049250313e-16, maxiter: int = 100) -> float:
    """The root of ``f`` in [lo, hi], where ``f(lo)`` and ``f(hi)`` differ in sign: Brent's method.

    Step for step the method of scipy's ``brentq`` (with its default ``rtol`` and ``maxiter``), so
    the roots are the same to the last bit, without importing scipy.optimize (about 0.9 s) in every
    process that opens a hand: the hands' aperture-to-joint inversions are its only use."""
    xpre, xcur = float(lo), float(hi)
    fpre, fcur = f(xpre), f(xcur)
    if fpre == 0.0:
        return xpre
    if fcur == 0.0:
        return xcur
    if math.copysign(1.0, fpre) == math.copysign(1.0, fcur):
        raise ValueError(f"no sign change of the function over [{lo!r}, {hi!r}]")
    xblk = fblk = spre = scur = 0.0
    for _ in range(maxiter):
        if fpre != 0.0 and fcur != 0.0 and math.copysign(1.0, fpre) != math.copysign(1.0, fcur):
            xblk, fblk = xpre, fpre
            spre = scur = xcur - xpre
        if abs(fblk) < abs(fcur):
            xpre, xcur, xblk = xcur, xblk, xcur
            fpre, fcur, fblk = fcur, fblk, fcur
        delta = (xtol + rtol * abs(xcur)) / 2
        sbis = (xblk - xcur) / 2
        if fcur == 0.0 or abs(sbis) < delta:
            return xcur
        if abs(spre) > delta and abs(fcur) < abs(fpre):
            if xpre == xblk:  # interpolate
                stry = -fcur * (xcur - xpre) / (fcur - fpre)
            else:  # extrapolate
                dpre = (fpre - fcur) / (xpre - xcur)
                dblk = (fblk - fcur) / (xblk - xcur)
                stry = -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))
            if 2 * abs(stry) < min(abs(spre), 3 * abs(sbis) - delta):  # a good short step
                spre, scur = scur, stry
            else:
                spre = scur = sbis
        else:
            spre = scur = sbis
        xpre, fpre = xcur, fcur
        xcur += scur if abs(scur) > delta else (delta if sbis > 0 else -delta)
        fcur = f(xcur)
    raise ValueError(f"no root within {xtol!r} after {maxiter} iterations over [{lo!r}, {hi!r}]")
