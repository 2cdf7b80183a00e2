

def metres(a: float) -> str:
    """An aperture (m) as messages write it: two decimals on whole centimetres (0.30), four otherwise (0.0950)."""
    return f"{a:.2f}" if abs(round(a, 2) - a) < 1e-12 else f"{a:.4f}"
