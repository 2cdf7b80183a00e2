"""On-disk cache of precomputed capture regions.

Location: ``$PUSHGRASP_CACHE_DIR`` if set, else ``$XDG_CACHE_HOME/pushgrasp``
(``~/.cache/pushgrasp``); every command takes ``--cache-dir`` too.

Format: one NumPy ``.npz`` file per region, named
``capture-<shape>-a<aperture mm>-<key>.npz`` where ``key`` is the first 16 hex
digits of the SHA-256 of the canonical JSON of everything the region depends
on (model version, object, hand geometry, aperture, the parameter bounds:
friction bound ``mu_c`` and its levels, limit-surface ratios ``c``,
integration step; capture margin, ``D_max`` and grid).  It holds:

- ``meta``: that JSON document (a 0-d unicode array),
- ``ys`` [ny] (m), ``thetas`` [nt] (rad), ``period`` (rad, 0 = round),
- ``x_ref``, ``b`` [nt, ny] (m) and ``valid`` [nt, ny] (bool): see
  :mod:`pushgrasp_ros.capture.region`.

Files are written to a temporary name and renamed, so a crash never leaves a
half-written region under the final name; a file that fails to load or whose
``meta`` differs from the request is recomputed and replaced.
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
import tempfile
from dataclasses import asdict
from pathlib import Path

import numpy as np

from pushgrasp_ros.capture.compute import compute_capture_region
from pushgrasp_ros.capture.region import CAPTURE_MARGIN, MODEL_VERSION, CaptureRegion, GridOptions, ParameterBounds, region_grid
from pushgrasp_ros.hand.barrett import BarrettHandGeometry, planar_hand
from pushgrasp_ros.mechanics.push import conservative_limit_ratio
from pushgrasp_ros.objects import ObjectSpec

log = logging.getLogger(__name__)


def default_cache_dir() -> Path:
    env = os.environ.get("PUSHGRASP_CACHE_DIR")
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "pushgrasp"


def region_key(
    obj: ObjectSpec, aperture: float, bounds: ParameterBounds, grid: GridOptions, hand
) -> tuple[str, dict]:
    """Cache key and the canonical description it hashes."""
    meta = {
        "model_version": MODEL_VERSION,
        "object": obj.to_json(),
        "footprint": obj.footprint().to_json(),
        "aperture": round(float(aperture), 9),
        "bounds": bounds.to_json(),
        "c_max": conservative_limit_ratio(obj.footprint()),
        "capture_margin": float(getattr(hand, "capture_margin", CAPTURE_MARGIN)),
        "grid": {k: float(v) for k, v in asdict(grid).items()},
        "hand": hand.to_json(),
    }
    return cache_key(meta), meta


def region_path(cache_dir: Path, obj: ObjectSpec, aperture: float, key: str) -> Path:
    return Path(cache_dir) / f"capture-{obj.shape}-a{aperture * 1000:.1f}-{key}.npz"


def atomic_savez(path: Path, meta: dict, **arrays) -> None:
    """``arrays`` and ``meta`` (as canonical JSON) into ``path``: a temporary file renamed over it."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            np.savez(f, meta=np.array(json.dumps(meta, sort_keys=True)), **arrays)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def cache_key(meta: dict) -> str:
    """First 16 hex digits of the SHA-256 of ``meta``'s canonical JSON."""
    return hashlib.sha256(json.dumps(meta, sort_keys=True).encode()).hexdigest()[:16]


def load_matching(path: Path, meta: dict) -> dict[str, np.ndarray]:
    """The arrays of a cache file whose stored meta equals ``meta``; ValueError otherwise."""
    with np.load(path, allow_pickle=False) as z:
        if json.loads(str(z["meta"])) != json.loads(json.dumps(meta, sort_keys=True)):
            raise ValueError(f"{path} holds different contents")
        return {k: z[k] for k in z.files if k != "meta"}


#: Most region files a cache directory keeps (``PUSHGRASP_CACHE_MAX_FILES``); past it the least recently
#: used go.  A node that meets objects of ever new sizes (a peer may send any) keeps a bounded cache.
MAX_CACHE_FILES = 2000


def max_cache_files() -> int:
    try:
        return max(1, int(os.environ.get("PUSHGRASP_CACHE_MAX_FILES", MAX_CACHE_FILES)))
    except ValueError:
        return MAX_CACHE_FILES


def prune_cache(cache_dir: Path, keep: int, spare: Path | None = None) -> int:
    """Delete the least recently used region files of ``cache_dir`` beyond ``keep`` (never ``spare``); the count deleted."""
    files = [f for f in Path(cache_dir).glob("capture-*.npz") if f != spare]
    extra = len(files) + (spare is not None) - keep
    if extra <= 0:
        return 0

    def used(f: Path) -> float:
        try:
            return f.stat().st_mtime
        except OSError:
            return 0.0

    gone = 0
    for f in sorted(files, key=used)[:extra]:
        try:
            f.unlink()
            gone += 1
        except OSError:
            pass  # another process removed it, or may not: the bound is kept on the next write
    return gone


def save_region(region: CaptureRegion, path: Path, meta: dict) -> None:
    atomic_savez(path, meta, ys=region.ys, thetas=region.thetas, period=np.array(region.period), x_ref=region.x_ref, b=region.b, valid=region.valid)
    prune_cache(path.parent, max_cache_files(), spare=path)


def load_region(
    path: Path, meta: dict, obj: ObjectSpec, bounds: ParameterBounds, grid: GridOptions, hand
) -> CaptureRegion:
    """Load a cached region; raises ``ValueError`` if it is not the one asked for."""
    z = load_matching(path, meta)
    ys, thetas = z["ys"], z["thetas"]
    x_ref, b, valid = z["x_ref"], z["b"], z["valid"].astype(bool)
    period = float(z["period"])
    shape = (thetas.shape[0], ys.shape[0])
    if x_ref.shape != shape or b.shape != shape or valid.shape != shape:
        raise ValueError(f"{path} has arrays of inconsistent shapes")
    return CaptureRegion(
        object=obj,
        aperture=float(meta["aperture"]),
        bounds=bounds,
        c=float(meta["c_max"]),
        grid=grid,
        hand=hand,
        ys=ys,
        thetas=thetas,
        period=period,
        x_ref=x_ref,
        b=b,
        valid=valid,
    )


def get_capture_region(
    obj: ObjectSpec,
    aperture: float,
    *,
    bounds: ParameterBounds | None = None,
    grid: GridOptions | None = None,
    hand: BarrettHandGeometry | None = None,
    cache_dir: Path | str | None = None,
    use_cache: bool = True,
    workers: int | None = None,
    progress_factory=None,
    integrator: str = "compiled",
    niceness: int = 0,
) -> tuple[CaptureRegion, bool]:
    """Load the region from the cache or compute and store it.

    Returns ``(region, loaded_from_cache)``.  ``progress_factory(total)``, if
    given, returns an object with ``update(n)`` and ``close()`` (a tqdm bar).
    ``integrator``: see :func:`compute_capture_region`; the cache holds
    compiled regions only (the scalar reference is never read or written).
    """
    use_cache = use_cache and integrator == "compiled"
    bounds = bounds or ParameterBounds()
    grid = grid or GridOptions()
    hand = hand or BarrettHandGeometry()
    hand.check_aperture(aperture)  # validates the aperture with a clear error
    key, meta = region_key(obj, aperture, bounds, grid, hand)
    path = region_path(Path(cache_dir) if cache_dir else default_cache_dir(), obj, aperture, key)
    if use_cache and path.exists():
        try:
            region = load_region(path, meta, obj, bounds, grid, hand)
            try:
                os.utime(path)  # recently used: the last to be pruned
            except OSError:
                pass  # a read-only cache is read as it is
            return region, True
        except Exception as exc:  # noqa: BLE001 - any unreadable cache entry is recomputed
            log.warning("recomputing capture region: cache file %s unusable (%s)", path, exc)
    bar = None
    progress = None
    if progress_factory is not None:
        ys, thetas, _ = region_grid(planar_hand(aperture, hand), obj, grid)
        bar = progress_factory(ys.size * thetas.size)
        progress = bar.update
    try:
        region = compute_capture_region(obj, aperture, bounds=bounds, grid=grid, hand=hand, workers=workers, progress=progress, integrator=integrator, niceness=niceness)
    finally:
        if bar is not None:
            bar.close()
    if use_cache:
        save_region(region, path, meta)
    return region, False

