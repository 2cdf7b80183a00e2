"""The numba kernels compiled ahead of time, so that a plan does not load numba.

The IK (:mod:`pushgrasp_ros.robot.ik_kernel`), the push integrator
(:mod:`pushgrasp_ros.mechanics.kernel`), TOPP-RA's passes
(:mod:`pushgrasp_ros.robot.topp_kernel`) and the candidate search's capture test and
obstacle checks (:mod:`pushgrasp_ros.capture.lookup_kernel`,
:mod:`pushgrasp_ros.planning.search_kernel`) are numba code.  Loaded as JIT code
they cost a process about 0.7-1.2 s before the first call (numba's import and
its CPU target's set-up, which imports scipy.linalg), more than the rest of a
``pushgrasp plan`` on a warm cache.  Numba's ahead-of-time compiler
(:mod:`numba.pycc`) builds the same functions, with the signatures the
callers use, into plain extension modules that import numpy only.

Each module's name carries the SHA-256 of its kernel's source
(``_<kernel>_aot_<16 hex digits>``, beside the kernel), so a kernel edited
after the build never runs from a stale binary: :func:`load` finds no module
of the new name and :func:`kernel` falls back to the JIT kernel (the same
results, bit for bit; the tests compare them).  ``make venv`` builds them
(``python -m pushgrasp_ros.compiled``, about a minute, a C compiler needed);
an install without them only starts slower.
"""

from __future__ import annotations

import argparse
import hashlib
import importlib
import importlib.util
import os
import sys
import time
from pathlib import Path
from types import ModuleType

IK = "pushgrasp_ros.robot.ik_kernel"
PUSH = "pushgrasp_ros.mechanics.kernel"
TOPP = "pushgrasp_ros.robot.topp_kernel"
LOOKUP = "pushgrasp_ros.capture.lookup_kernel"
SEARCH = "pushgrasp_ros.planning.search_kernel"
#: ``PUSHGRASP_JIT=1``: ignore the ahead-of-time modules (the JIT kernels run, as without them).
FORCE_JIT_ENV = "PUSHGRASP_JIT"

_V, _M, _T = "f8[:]", "f8[:,:]", "f8[:,:,:]"
_C1, _C2, _C3 = "f8[::1]", "f8[:,::1]", "f8[:,:,::1]"
#: The IK's chain (placements, axes, joint index, tool), limits and options (any layout: Pinocchio's
#: rotations are Fortran-ordered).
_IK = f"{_T}, {_M}, i8[:], {_M}, {_V}, {_V}, f8, f8, i8, f8, f8"
#: The push kernel's hand and footprint (``cap``, ``sides``, ``verts``, ``radius_disk``, ``ux``,
#: ``uy``, ``elen``), C-contiguous as :func:`pushgrasp_ros.capture.compute.kernel_arrays` makes them.
_HAND = f"{_C2}, i8[::1], {_C2}, f8, {_C1}, {_C1}, {_C1}"
SIGNATURES: dict[str, dict[str, str]] = {
    IK: {
        "dls_batch": f"Tuple((f8[:,:], b1[:], f8[:], f8[:], i8[:]))({_M}, {_T}, {_M}, {_T}, {_IK})",
        "dls_attempt": f"Tuple((i8, b1))({_V}, {_M}, {_V}, {_IK}, {_V})",
    },
    PUSH: {
        "push_paths": f"void({_C2}, f8, f8, f8, f8, f8, {_HAND}, f8, f8, f8, b1, b1, {_C2}, {_C3}, b1[:,::1], i8[::1], i8[::1])",
        "region_lines": f"void({_C1}, {_C1}, f8, {_C2}, f8, f8, {_HAND}, {_C2}, f8, f8, f8, f8, {_C1}, {_C2})",
    },
    #: TOPP-RA's passes: the bands (c, w), the intervals and the controllable sets, C-contiguous.
    TOPP: {
        "backward": f"i8({_C2}, {_C2}, {_C1}, {_C1}, {_C1}, {_C1})",
        "forward": f"void({_C2}, {_C2}, {_C1}, {_C1}, {_C1}, {_C1})",
    },
    #: The candidate search's capture test: samples per direction (any layout: transposed products),
    #: the offsets, the region's grid and cells, the answer per direction and offset.
    LOOKUP: {
        "captures": f"void({_M}, {_M}, b1[:,:], {_C1}, f8, f8, i8, i8, f8, b1[::1], b1[:,::1])",
    },
    #: The candidate search's obstacle checks on its captured rows (see the kernel's docstring).
    SEARCH: {
        "obstacle_rows": (
            f"void(i8[::1], {_C1}, {_C2}, {_C2}, i8[::1], i8[::1], i8[::1], {_C1}, {_C1}, {_C1}, i8[::1], i8, f8, "
            f"{_C1}, {_C1}, b1[::1], f8, {_C2}, {_C2}, f8, i8, b1, {_C1}, {_C1}, b1[::1], b1[::1], b1[::1], i8[::1])"
        ),
    },
}


def source_sha256(modules) -> str:
    """SHA-256 of the named modules' source files, read without importing them."""
    h = hashlib.sha256()
    for name in modules:
        spec = importlib.util.find_spec(name)
        if spec is None or not spec.origin:
            raise ImportError(f"module {name} has no source file to hash")
        h.update(name.encode() + b"\0" + Path(spec.origin).read_bytes())
    return h.hexdigest()


def module_name(kernel_module: str) -> str:
    """The ahead-of-time module of ``kernel_module``'s source as it is now (dotted, beside it)."""
    package, _, base = kernel_module.rpartition(".")
    return f"{package}._{base}_aot_{source_sha256((kernel_module,))[:16]}"


#: What :func:`load` and :func:`kernel` found, per kernel and ``PUSHGRASP_JIT`` reading: hashing the
#: source and looking for the module cost about 0.1 ms, more than an IK attempt, so once per process.
_loaded: dict[str, ModuleType | None] = {}
_resolved: dict[tuple[str, bool], ModuleType] = {}


#: Whether the JIT kernels run whatever is built: ``PUSHGRASP_JIT`` as the process started (the tests set this).
force_jit = os.environ.get(FORCE_JIT_ENV, "") not in ("", "0")


def forget() -> None:
    """Look again at the next call (a kernel's source changed under a running process: the tests)."""
    _loaded.clear()
    _resolved.clear()


def load(kernel_module: str) -> ModuleType | None:
    """The compiled module of the kernel's source, or None (not built, stale, or ``PUSHGRASP_JIT`` set);
    looked up once per process (:func:`forget`)."""
    if force_jit:
        return None
    if kernel_module not in _loaded:
        try:
            _loaded[kernel_module] = importlib.import_module(module_name(kernel_module))
        except ImportError:
            _loaded[kernel_module] = None
    return _loaded[kernel_module]


def kernel(kernel_module: str) -> ModuleType:
    """What runs the kernel's exported functions: its ahead-of-time module where that is built,
    else the JIT module itself (numba loaded, each function compiled or read from numba's cache)."""
    key = (kernel_module, force_jit)
    found = _resolved.get(key)
    if found is None:
        found = _resolved[key] = load(kernel_module) or importlib.import_module(kernel_module)
    return found


def ready(kernel_module: str, function: str) -> bool:
    """Whether calling ``function`` now costs no load or compilation: the ahead-of-time module is
    built, or the JIT kernel is loaded and has compiled it."""
    if load(kernel_module) is not None:
        return True
    jit = sys.modules.get(kernel_module)
    return jit is not None and bool(getattr(jit, function).signatures)


def build(kernel_module: str, output_dir: Path | None = None) -> Path:
    """Compile the kernel's exported functions (:data:`SIGNATURES`) into ``output_dir`` (default:
    beside the kernel) and remove the modules built from its other sources; returns the file."""
    from numba.pycc import CC

    source = importlib.import_module(kernel_module)
    out = Path(output_dir) if output_dir is not None else Path(source.__file__).parent
    name = module_name(kernel_module).rpartition(".")[2]
    cc = CC(name)
    cc.output_dir = str(out)
    cc.verbose = False
    for fn, signature in SIGNATURES[kernel_module].items():
        cc.export(fn, signature)(getattr(source, fn).py_func)
    # numba.pycc has no option for it, but its wrappers release the GIL as the JIT's ``nogil`` ones
    # do when the compile flags say so: threads run the kernels side by side (the regions' workers).
    from numba.pycc import compiler as pycc_compiler

    plain = pycc_compiler.Flags

    class _NoGil(plain):
        def __init__(self, *args, **kwargs):
            super().__init__(*args, **kwargs)
            self.release_gil = True

    pycc_compiler.Flags = _NoGil
    try:
        cc.compile()
    finally:
        pycc_compiler.Flags = plain
    built = next(p for p in out.glob(f"{name}.*") if p.suffix in (".so", ".pyd"))
    stem = name.rsplit("_", 1)[0] + "_"
    for old in out.glob(f"{stem}*"):
        if old.suffix in (".so", ".pyd") and old.name.split(".")[0] != name:
            old.unlink()
    return built


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m pushgrasp_ros.compiled",
        description="Compile the numba kernels (IK, push integrator, TOPP-RA passes, candidate search) ahead of time beside their sources, unless built already.",
    )
    parser.add_argument("--force", action="store_true", help="build even where the module of the current source exists")
    parser.add_argument("--check", action="store_true", help="only say whether each is built: exit 0 if all are, 1 if not")
    args = parser.parse_args(argv)
    status = 0
    for kernel_module in SIGNATURES:
        name = module_name(kernel_module)
        present = importlib.util.find_spec(name) is not None
        if args.check or (present and not args.force):
            print(f"{name}: {'built' if present else 'not built'}")
            status |= 0 if present else 1
            continue
        t = time.perf_counter()
        try:
            path = build(kernel_module)
        except Exception as exc:  # noqa: BLE001 - a missing compiler leaves the JIT kernel: slower to start, the same results
            print(f"{kernel_module} not compiled ahead of time ({type(exc).__name__}: {exc}); its JIT kernel runs instead", file=sys.stderr)
            status = 1
            continue
        print(f"{path.name}: compiled in {time.perf_counter() - t:.1f} s")
    return status


if __name__ == "__main__":
    sys.exit(main())
