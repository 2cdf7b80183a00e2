"""The kernels compiled ahead of time: the JIT kernels' results bit for bit, never stale, and the GIL released."""

import importlib
import importlib.util
import os
import shutil
import subprocess
import sys
import threading

import numpy as np
import pytest

from pushgrasp_ros import compiled
from pushgrasp_ros.compiled import IK, PUSH

BUILT = all(compiled.load(k) is not None for k in compiled.SIGNATURES)
needs_aot = pytest.mark.skipif(not BUILT and not os.environ.get("CI"), reason="the ahead-of-time kernels are not built here (make venv builds them)")


def test_ci_builds_the_ahead_of_time_kernels():
    """`make venv` (and so `make test` on a clean clone) builds every kernel's module of the current sources."""
    if not os.environ.get("CI"):
        pytest.skip("checked on CI, where `make test` has just run the build")
    assert BUILT, "make venv did not build the ahead-of-time kernels: python -m pushgrasp_ros.compiled says why"


@needs_aot
def test_the_ik_is_the_jit_kernels_bit_for_bit():
    from pushgrasp_ros.robot.ik import IKOptions, _chain_arrays
    from pushgrasp_ros.robot.model import RobotModel

    jit, aot = importlib.import_module(IK), compiled.load(IK)
    robot = RobotModel()
    chain = _chain_arrays(robot)
    rng = np.random.default_rng(7)
    n, o = 40, IKOptions()
    targets = [robot.tool_pose(robot.full_q(robot.random_arm_q(rng), 0.1)) for _ in range(n)]
    p = np.array([X.translation for X in targets])
    R = np.array([X.rotation for X in targets])
    seeds = np.tile(robot.config.home_joints, (n, 1))
    lo, hi = robot.limits.lower, robot.limits.upper
    restarts = rng.uniform(lo, hi, size=(n, 2, robot.n_arm))
    args = (p, R, seeds, restarts, *chain, lo, hi, o.pos_tol, o.rot_tol, o.max_iterations, o.damping, o.max_step)
    for a, b in zip(jit.dls_batch(*args), aot.dls_batch(*args), strict=True):
        np.testing.assert_array_equal(a, b)
    # One attempt, with Pinocchio's (Fortran-ordered) rotation as the target.
    X = targets[0]
    assert X.rotation.flags.f_contiguous
    out = []
    for kernel in (jit, aot):
        q, err = np.array(robot.config.home_joints, dtype=float), np.empty(6)
        out.append((kernel.dls_attempt(X.translation, X.rotation, q, *chain, lo, hi, o.pos_tol, o.rot_tol, 30, o.damping, o.max_step, err), q, err))
    assert out[0][0] == out[1][0]
    np.testing.assert_array_equal(out[0][1], out[1][1])
    np.testing.assert_array_equal(out[0][2], out[1][2])


@needs_aot
def test_regions_and_pushes_are_the_jit_kernels_bit_for_bit(monkeypatch):
    from pushgrasp_ros.capture.compute import compute_capture_region, planar_hand
    from pushgrasp_ros.capture.region import ParameterBounds
    from pushgrasp_ros.mechanics.push import Pusher
    from pushgrasp_ros.objects import parse_object_spec

    obj = parse_object_spec("box:x=0.05,y=0.07,z=0.1")
    fp = obj.footprint()
    opts = ParameterBounds(mu_levels=2, c_fractions=(1.0,)).push_options(fp)
    poses = np.column_stack([np.linspace(0.12, 0.3, 25), np.linspace(-0.08, 0.08, 25), np.linspace(-1.0, 1.0, 25)])
    results = []
    for force_jit in (False, True):
        monkeypatch.setattr(compiled, "force_jit", force_jit)
        region = compute_capture_region(obj, 0.18, workers=2)
        runs = Pusher(planar_hand(0.18), fp, opts[0]).simulate_many(poses, 0.3, compiled=True)
        results.append((region, runs))
    (ra, pa), (rb, pb) = results
    assert ra.valid.any() and not ra.valid.all()
    for name in ("x_ref", "b", "valid"):
        np.testing.assert_array_equal(getattr(ra, name), getattr(rb, name))
    for a, b in zip(pa, pb, strict=True):
        np.testing.assert_array_equal(a.poses, b.poses)
        assert a.stop == b.stop


@needs_aot
def test_the_topp_passes_are_the_jit_kernels_bit_for_bit(monkeypatch):
    from pushgrasp_ros.robot import topp, trajectory

    rng = np.random.default_rng(3)
    vlim, alim = np.full(7, 2.0), np.full(7, 5.0)
    paths = [np.cumsum(rng.normal(0.0, 0.4, (int(rng.integers(2, 7)), 7)), axis=0) for _ in range(12)]
    timed = []
    for force_jit in (False, True):
        monkeypatch.setattr(compiled, "force_jit", force_jit)
        assert compiled.kernel(compiled.TOPP).__name__.endswith("topp_kernel") == force_jit
        out = []
        for path in paths:
            spline = topp.ClampedCubicSpline(*trajectory.densified(path))
            out.append(topp.parameterize(spline, trajectory._gridpoints(spline), vlim, alim))
        timed.append(out)
    for a, b in zip(*timed, strict=True):
        np.testing.assert_array_equal(a.sd, b.sd)
        np.testing.assert_array_equal(a.t, b.t)
        assert a.duration > 0


@needs_aot
def test_the_candidate_search_is_the_jit_kernels_bit_for_bit(monkeypatch):
    """The capture test and the obstacle checks of the candidate search, ahead of time and JIT: the same
    candidates in the same order and the same reject counts, in a cluttered scene with every object
    uncertain (a bottle) and one with a box goal (its yaw slices)."""
    from pushgrasp_ros.bench.table1 import goal_from_catalog, make_scene, with_sigma
    from pushgrasp_ros.deadline import Deadline
    from pushgrasp_ros.planning.candidates import search_candidates
    from pushgrasp_ros.planning.clearance import ClearanceCache
    from pushgrasp_ros.planning.factory import build_planner
    from pushgrasp_ros.planning.options import PlannerKind
    from pushgrasp_ros.scene import parse_scene

    planner = build_planner()
    rng = np.random.default_rng(5)
    box = goal_from_catalog("juice_box")
    scenes = [with_sigma(make_scene(c, rng, **({"goal": g} if g else {})), "sigma2") for c in ("medium", "high") for g in (None, box) for _ in range(2)]
    totals = {"candidates": 0, "overlap": 0, "blockers": 0}
    for doc in scenes:
        ctx = planner.context(parse_scene(doc), None, PlannerKind.PUSHGRASP, 3, None, planner.options, Deadline.after(60.0), {"regions": 0.0, "sampling": 0.0})
        found = []
        for force_jit in (False, True):
            monkeypatch.setattr(compiled, "force_jit", force_jit)
            cands, counts = search_candidates(ctx, ClearanceCache(), pushes=True)
            found.append(([(c.v, c.a_idx, c.offset, c.backoff, c.distance, c.static) for c in cands], counts))
        assert found[0] == found[1]
        totals["candidates"] += len(found[0][0])
        totals["overlap"] += found[0][1]["overlap"]
        totals["blockers"] += len(found[0][1]["blockers"])
    assert all(totals.values()), totals


def test_an_edited_kernel_never_runs_from_the_module_built_before(tmp_path, monkeypatch):
    """The module's name is its source's hash: after an edit the JIT kernel runs, not the stale binary."""
    src = tmp_path / "edited_kernel.py"
    shutil.copy(importlib.util.find_spec(IK).origin, src)
    src.write_text(src.read_text().replace("max_step", "max_step_", 1))
    before = compiled.module_name(IK)
    real = importlib.util.find_spec

    def find_spec(name, *a, **k):
        return importlib.util.spec_from_file_location(name, src) if name == IK else real(name, *a, **k)

    monkeypatch.setattr(importlib.util, "find_spec", find_spec)
    assert compiled.module_name(IK) != before
    compiled.forget()  # a new process, in effect
    try:
        assert compiled.load(IK) is None
        assert compiled.kernel(IK) is importlib.import_module(IK)
    finally:
        monkeypatch.undo()
        compiled.forget()
    assert (compiled.load(IK) is not None) == BUILT


def test_forcing_the_jit_kernels(monkeypatch):
    monkeypatch.setattr(compiled, "force_jit", True)
    assert compiled.load(PUSH) is None and compiled.kernel(PUSH) is importlib.import_module(PUSH)
    code = "from pushgrasp_ros import compiled; print(compiled.kernel(compiled.PUSH).__name__)"
    env = dict(os.environ, **{compiled.FORCE_JIT_ENV: "1"})
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=300)
    assert res.stdout.strip() == PUSH, res.stderr[-2000:]


@needs_aot
def test_the_compiled_push_kernel_lets_other_threads_run():
    """The regions' worker threads run side by side only if the kernel releases the GIL (as the
    JIT's ``nogil`` does): while one thread is inside it, this one keeps counting."""
    from pushgrasp_ros.capture.compute import kernel_arrays, planar_hand
    from pushgrasp_ros.capture.region import ParameterBounds
    from pushgrasp_ros.objects import parse_object_spec

    fp = parse_object_spec("box:x=0.06,y=0.09,z=0.1").footprint()
    k = kernel_arrays(planar_hand(0.26), fp, ParameterBounds().push_options(fp))
    ys, ths = np.linspace(-0.12, 0.12, 600), np.linspace(-1.5, 1.5, 600)
    out = np.empty((len(ys), 3))
    aot = compiled.load(PUSH)
    inside, done = threading.Event(), threading.Event()

    def work():
        inside.set()
        aot.region_lines(
            ys, ths, 1.0, k["params"], k["step"], k["max_step_factor"], k["cap"], k["sides"], k["verts"], k["radius_disk"],
            k["ux"], k["uy"], k["elen"], k["poly"], k["y_span"], k["rb"], k["x_min"], k["x_max"], k["hold"], out,
        )  # fmt: skip
        done.set()

    t = threading.Thread(target=work)
    t.start()
    inside.wait()
    counted = 0
    while not done.is_set():
        counted += 1
    t.join()
    assert counted > 10_000, f"this thread counted {counted} while the kernel ran: it holds the GIL"


@needs_aot
def test_a_plan_loads_no_numba():
    code = "import sys; from pushgrasp_ros.cli.main import main; main(['plan']); print('NUMBA' if 'numba' in sys.modules else 'NO NUMBA', file=sys.stderr)"
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600)
    assert '"status": "success"' in res.stdout, res.stderr[-2000:]
    assert res.stderr.strip().endswith("NO NUMBA"), res.stderr[-2000:]
