"""``pushgrasp bench robot``: IK, collision checks, push-path IK and RRTConnect, with roboplan and VAMP beside it.

One seeded cluttered table scene (the table and eight boxes and cylinders);
approach problems go from the home configuration to a collision-free
pre-push configuration (hand at push height, palm normal horizontal) found
by IK.  roboplan (its RRT in RRTConnect mode plus its path shortcutter)
plans the same problems on the same URDF and obstacles, with robot
self-collision off in both, so that both solve the same problem.  For an arm
that VAMP models (``--robot panda``), VAMP's RRTConnect plans the same
problems too (:mod:`~pushgrasp_ros.robot.vamp_approach`): its environment made
from the same scene, each path counted only once our Coal scene passes it,
its whole call timed (the environment, the solve, its simplification and the
Coal check), as ours is.
"""

from __future__ import annotations

import statistics
import time

import numpy as np

from pushgrasp_ros.robot import vamp_approach
from pushgrasp_ros.robot.collision import CollisionScene, Obstacle
from pushgrasp_ros.robot.config import DEFAULT_ROBOT, load_robot_config
from pushgrasp_ros.robot.ik import IKOptions, cartesian_path_ik, solve_ik, solve_ik_batch
from pushgrasp_ros.robot.model import RobotModel, push_tool_pose
from pushgrasp_ros.robot.motion import ApproachOptions, edge_step, plan_approach
from pushgrasp_ros.shapes import Box

APERTURE = 0.2
#: The approach's target: this many times roboplan's speed (its median time over ours).
APPROACH_RATIO = 3.0


def cluttered_obstacles(rng: np.random.Generator, n: int = 8) -> list[Obstacle]:
    obs = []
    while len(obs) < n:
        x, y = rng.uniform(0.35, 1.05), rng.uniform(-0.35, 0.35)
        if any(np.hypot(x - o.pose[0], y - o.pose[1]) < 0.16 for o in obs):
            continue
        if rng.random() < 0.5:
            obs.append(Obstacle(f"box{len(obs)}", "box", {"x": rng.uniform(0.05, 0.12), "y": rng.uniform(0.05, 0.15), "z": rng.uniform(0.1, 0.3)}, (x, y, rng.uniform(-np.pi, np.pi))))
        else:
            obs.append(Obstacle(f"cyl{len(obs)}", "cylinder", {"radius": rng.uniform(0.03, 0.05), "height": rng.uniform(0.12, 0.3)}, (x, y, 0.0)))
    return obs


def _median_ms(xs) -> float:
    return 1e3 * statistics.median(xs) if xs else float("nan")


def run_robot_bench(problems: int = 100, seed: int = 0, compare_roboplan: bool = True, robot: str | None = None) -> dict:
    """``robot``: a name of ``config/robots`` (default: the WAM)."""
    rng = np.random.default_rng(seed)
    robot = RobotModel(load_robot_config(robot=robot)) if robot else RobotModel()
    obstacles = cluttered_obstacles(rng)
    scene = CollisionScene(robot, obstacles=obstacles)
    home = np.array(robot.config.home_joints)
    # The WAM's hand at 0.2 m, as the figures before; another hand at its widest search aperture.
    hq = robot.hand_q(APERTURE if robot.config.name == DEFAULT_ROBOT else robot.config.hand.apertures[0])
    rows: dict[str, str] = {}

    # IK on reachable targets: FK of random configurations, the same targets for every solver.
    targets = [robot.tool_pose(robot.full_q(robot.random_arm_q(rng), hq)) for _ in range(problems)]
    t_ik, ok = [], 0
    for target in targets:
        t = time.perf_counter()
        res = solve_ik(robot, target, home, hand_q=hq, rng=rng)
        t_ik.append(time.perf_counter() - t)
        ok += res.reached
    rows["IK (solve_ik: one target, compiled attempts): median time per pose"] = f"{_median_ms(t_ik):.3f} ms ({ok / problems:.1%} reached)"
    solve_ik_batch(robot, targets[:1], home)  # the compiled kernel loads (or compiles) once
    t_batch_ik = []
    for r in range(5):
        t = time.perf_counter()
        batch = solve_ik_batch(robot, targets, home, rng=np.random.default_rng(seed + r))
        t_batch_ik.append((time.perf_counter() - t) / problems)
    rows[f"IK (solve_ik_batch, {problems} targets a call): time per pose"] = f"{_median_ms(t_batch_ik):.3f} ms ({batch.reached.mean():.1%} reached)"
    t_one, one_ok = [], 0
    for k, target in enumerate(targets):
        t = time.perf_counter()
        one = solve_ik_batch(robot, [target], home, rng=np.random.default_rng(seed + k))
        t_one.append(time.perf_counter() - t)
        one_ok += bool(one.reached[0])
    rows["IK (solve_ik_batch, one target a call): median time per pose"] = f"{_median_ms(t_one):.3f} ms ({one_ok / problems:.1%} reached)"
    result = {"ik_batch_ms": _median_ms(t_batch_ik), "ik_batch_success": float(batch.reached.mean()), "ik_one_ms": _median_ms(t_one)}

    # Collision checks.
    Q = np.array([robot.full_q(robot.random_arm_q(rng), hq) for _ in range(1000)])
    t_single = []
    for q in Q[:300]:
        t = time.perf_counter()
        scene.in_collision(q)
        t_single.append(time.perf_counter() - t)
    t_batch = []
    for _ in range(5):
        t = time.perf_counter()
        scene.in_collision_batch(Q)
        t_batch.append((time.perf_counter() - t) / len(Q))
    rows["collision check, one configuration"] = f"{_median_ms(t_single) * 1e3:.1f} us"
    rows["collision check, batch of 1000 (per configuration)"] = f"{_median_ms(t_batch) * 1e3:.1f} us"

    # Approach problems: pre-push goals above the table, collision-free.
    accept = lambda q: not scene.in_collision(robot.full_q(q, hq))  # noqa: E731
    goals, push_t, push_ok = [], [], 0
    tries = 0
    while len(goals) < problems and tries < problems * 20:
        tries += 1
        x, y, yaw = rng.uniform(0.45, 0.8), rng.uniform(-0.3, 0.3), rng.uniform(-0.6, 0.6)
        X0 = push_tool_pose(x, y, yaw, robot.config.table.height + robot.config.push_height)
        res = solve_ik(robot, X0, home, hand_q=hq, rng=rng, accept=accept, options=IKOptions(restarts=10))
        if not res.reached:
            continue
        goals.append(res.arm_q)
        X1 = push_tool_pose(x + 0.2 * np.cos(yaw), y + 0.2 * np.sin(yaw), yaw, X0.translation[2])
        t = time.perf_counter()
        p = cartesian_path_ik(robot, X0, X1, res.arm_q, hand_q=hq)
        push_t.append(time.perf_counter() - t)
        push_ok += p.ok
    rows["push-path IK (0.2 m, 1 cm waypoints): median time"] = f"{_median_ms(push_t):.2f} ms ({push_ok}/{len(push_t)} smooth)"

    # The whole call is timed, as roboplan's plan() + shortcut() is: OMPL's set-up, the start and goal
    # checks, the solve and the simplification.
    t_rrt, t_simp, t_total, n_ok, lengths = [], [], [], 0, []
    for k, g in enumerate(goals):
        t = time.perf_counter()
        a = plan_approach(scene, home, g, hq, ApproachOptions(seed=seed + k))
        wall = time.perf_counter() - t
        if a.ok:
            n_ok += 1
            t_rrt.append(a.solve_time)
            t_simp.append(a.simplify_time)
            t_total.append(wall)
            lengths.append(_path_length(a.path))
    rows["approach problems (home -> pre-push)"] = f"{len(goals)}"
    rows["RRTConnect solve: median"] = f"{_median_ms(t_rrt):.2f} ms"
    rows["simplification: median"] = f"{_median_ms(t_simp):.2f} ms"
    rows["approach, whole call (set-up, checks, solve, simplification): median"] = f"{_median_ms(t_total):.2f} ms"
    rows["RRTConnect success rate"] = f"{n_ok / max(len(goals), 1):.1%}"
    rows["approach path length: median"] = f"{statistics.median(lengths):.3f} rad" if lengths else "-"
    result.update(ours_total_ms=_median_ms(t_total), ours_success=n_ok / max(len(goals), 1))

    vamp_mod = vamp_approach.module_for(robot)
    if vamp_mod is not None:
        vamp = _vamp_runs(scene, home, goals, hq, seed)
        rows["VAMP RRTConnect + simplification + our Coal check, whole call: median"] = f"{_median_ms(vamp['times']):.3f} ms"
        rows["VAMP success rate (paths our Coal scene passes)"] = f"{vamp['ok'] / max(len(goals), 1):.1%} ({vamp['rejected']} paths failed our check)"
        rows["VAMP path length: median"] = f"{statistics.median(vamp['lengths']):.3f} rad" if vamp["lengths"] else "-"
        ratio = _median_ms(t_total) / _median_ms(vamp["times"]) if vamp["times"] else float("nan")
        rows["ratio ours / VAMP (approach, median time)"] = f"{ratio:.2f}"
        t_opt = vamp["option_times"]
        rows["approach with planner: vamp (VAMP, else OMPL), whole call: median"] = f"{_median_ms(t_opt):.3f} ms ({vamp['option_ok']}/{len(goals)} planned, {vamp['option_vamp']} by VAMP)"
        result.update(vamp_total_ms=_median_ms(vamp["times"]), vamp_success=vamp["ok"] / max(len(goals), 1), vamp_option_ms=_median_ms(t_opt), vamp_option_success=vamp["option_ok"] / max(len(goals), 1))
        result["vamp_length"] = statistics.median(vamp["lengths"]) if vamp["lengths"] else float("nan")
    rp = _roboplan_runs(robot, obstacles, home, hq, goals, targets, seed) if compare_roboplan else None
    if compare_roboplan:
        if rp is None:
            rows["roboplan"] = "not installed (pip install roboplan): its comparisons are MISSED"
        else:
            rp_t, rp_ok, rp_len, rp_ik_t, rp_ik_ok = rp
            rows["roboplan SimpleIk, same targets and tolerances: median time per pose"] = f"{_median_ms(rp_ik_t):.3f} ms ({rp_ik_ok / problems:.1%} reached)"
            rows["ratio roboplan IK / ours (batch, per pose)"] = f"{_median_ms(rp_ik_t) / _median_ms(t_batch_ik):.2f}"
            rows["roboplan RRTConnect + shortcut: median"] = f"{_median_ms(rp_t):.2f} ms"
            rows["roboplan success rate"] = f"{rp_ok / max(len(goals), 1):.1%}"
            rows["roboplan path length: median"] = f"{statistics.median(rp_len):.3f} rad" if rp_len else "-"
            ratio = _median_ms(rp_t) / _median_ms(t_total) if t_total and rp_t else float("nan")
            rows["ratio roboplan / ours (approach, median time)"] = f"{ratio:.2f}"
            result.update(roboplan_total_ms=_median_ms(rp_t), roboplan_success=rp_ok / max(len(goals), 1), roboplan_ik_ms=_median_ms(rp_ik_t))
            result.update(approach_ratio=ratio, ours_length=statistics.median(lengths) if lengths else float("nan"))
            result["roboplan_length"] = statistics.median(rp_len) if rp_len else float("nan")

    width = max(map(len, rows))
    print(f"pushgrasp bench robot  ({problems} problems, seed {seed}, {len(obstacles)} obstacles)")
    for k, v in rows.items():
        print(f"  {k:<{width}}  {v}")
    checks = [
        ("IK (batch) <= 0.2 ms per pose with >= 99 % reached", result["ik_batch_ms"] <= 0.2 and result["ik_batch_success"] >= 0.99),
        ("approach (whole call) < 50 ms with >= 99 % success", _median_ms(t_total) < 50 and result["ours_success"] >= 0.99),
    ]
    if compare_roboplan:  # a comparison that could not run is MISSED, never left out
        have = "roboplan_total_ms" in result
        why = "" if have else " (roboplan not installed)"
        checks.append((f"approach at least {APPROACH_RATIO:g}x as fast as roboplan's, both whole calls (median ratio){why}", have and result["approach_ratio"] >= APPROACH_RATIO))
        checks.append((f"approach success >= roboplan's{why}", have and result["ours_success"] >= result["roboplan_success"]))
        checks.append((f"approach path no longer than roboplan's (medians){why}", have and result["ours_length"] <= result["roboplan_length"]))
    if vamp_approach.model_name(robot) is not None:
        have = "vamp_total_ms" in result
        why = "" if have else " (VAMP not installed: make vamp)"
        # VAMP is offered where it is faster and its paths pass: the option must plan as often as
        # OMPL alone, and faster.
        checks.append((f"approach with planner: vamp plans as often as OMPL alone{why}", have and result["vamp_option_success"] >= result["ours_success"]))
        checks.append((f"approach with planner: vamp faster than OMPL alone (medians){why}", have and result["vamp_option_ms"] < result["ours_total_ms"]))
    print("targets:")
    for text, ok in checks:
        print(f"  {'met' if ok else 'MISSED'}: {text}")
    if not compare_roboplan:
        print("  not checked (--no-roboplan): the three comparisons with roboplan")
    result["met"] = all(ok for _, ok in checks)
    return result


def _path_length(path: np.ndarray) -> float:
    """Joint-space length of a waypoint path (sum of Euclidean steps, rad)."""
    return float(np.sum(np.linalg.norm(np.diff(np.asarray(path), axis=0), axis=1)))


def _vamp_runs(scene: CollisionScene, home, goals, hq, seed: int) -> dict:
    """VAMP alone on each problem (its path counted once our Coal scene passes it), then the
    approach with ``planner="vamp"`` (VAMP, OMPL where VAMP's path fails), each whole call timed."""
    out = {"times": [], "ok": 0, "rejected": 0, "lengths": [], "option_times": [], "option_ok": 0, "option_vamp": 0}
    opts = ApproachOptions()
    step = edge_step(scene.robot, opts)
    vamp_approach.plan(scene, home, goals[0], hq, step=step, max_iterations=opts.max_iterations)  # VAMP's first call sets itself up
    for k, g in enumerate(goals):
        t = time.perf_counter()
        pts, msg, _, _ = vamp_approach.plan(scene, home, g, hq, step=step, max_iterations=opts.max_iterations, seed=seed + k)
        wall = time.perf_counter() - t
        if pts is not None:
            out["ok"] += 1
            out["times"].append(wall)
            out["lengths"].append(_path_length(pts))
        elif "Coal" in msg:
            out["rejected"] += 1
        t = time.perf_counter()
        a = plan_approach(scene, home, g, hq, ApproachOptions(seed=seed + k, planner="vamp"))
        wall = time.perf_counter() - t
        if a.ok:
            out["option_ok"] += 1
            out["option_times"].append(wall)
            out["option_vamp"] += a.planner == "vamp"
    return out


def _roboplan_runs(robot: RobotModel, obstacles, home, hq, goals, targets, seed):
    import pinocchio as pin

    try:
        import roboplan.core as rc
        import roboplan.rrt as rr
    except ImportError:
        return None
    sc = rc.Scene(robot.config.name, rc.loadUrdfSceneDescription(robot.urdf_path, robot.config.package_dirs))
    links = [f.name for f in robot.model.frames if f.type == pin.FrameType.BODY]
    pairs = [(a, b) for i, a in enumerate(links) for b in links[i + 1 :]]
    sc.setCollisions(pairs, False)
    X_BW = robot.X_BW
    t = robot.config.table
    color = np.array([0.5, 0.5, 0.5, 1.0])

    def add(name, geom, x, y, z, yaw, kind):
        X = (X_BW * pin.SE3(pin.utils.rpyToMatrix(0, 0, yaw), np.array([x, y, z]))).homogeneous
        (sc.addBoxGeometry if kind == "box" else sc.addCylinderGeometry)(name, "universe", geom, np.asfortranarray(X), color)

    add("table", rc.Box(t.size[0], t.size[1], t.thickness), t.center[0], t.center[1], t.height - t.thickness / 2, 0.0, "box")
    for o in obstacles:
        z = t.height + o.height / 2
        s = o.solid
        if isinstance(s, Box):
            add(o.name, rc.Box(s.x, s.y, s.z), *o.pose[:2], z, o.pose[2], "box")
        else:
            add(o.name, rc.Cylinder(s.radius, s.height), *o.pose[:2], z, 0.0, "cylinder")
    # Environment bodies touch each other (objects stand on the table): not a robot collision.
    env = ["table"] + [o.name for o in obstacles]
    sc.setCollisions([(a, b) for i, a in enumerate(env) for b in env[i + 1 :]], False)
    # Links fixed to the base stand where the arm is mounted (the Panda on the table top): never
    # checked against the table, as in our scene.
    sc.setCollisions([(f.name, "table") for f in robot.model.frames if f.type == pin.FrameType.BODY and f.parentJoint == 0 and f.name != robot.model.frames[0].name], False)
    sc.addGroup("arm", list(robot.arm_joints))
    opts = rr.RRTOptions()
    opts.group_name = "arm"
    opts.rrt_connect = True
    opts.max_planning_time = 1.0
    opts.collision_check_step_size = 0.025
    planner = rr.RRT(sc, opts)
    planner.setRngSeed(seed)
    shortcut = rc.PathShortcutter(sc, rc.PathShortcuttingOptions(group_name="arm", seed=seed))
    names = list(robot.arm_joints)
    sc.setJointPositions(robot.full_q(home, hq))
    times, ok, lengths = [], 0, []
    for g in goals:
        t0 = time.perf_counter()
        try:
            path = planner.plan(rc.JointConfiguration(names, home), rc.JointConfiguration(names, g))
            path = shortcut.shortcut(path)
            good = path is not None and len(path.positions) >= 2
        except Exception:  # noqa: BLE001 - a planner failure counts as a failure
            good = False
        dt = time.perf_counter() - t0
        if good:
            ok += 1
            times.append(dt)
            lengths.append(_path_length(np.array(path.positions)))
    # Its IK on the same targets: our tolerances and restarts, no collision checks (neither has any here).
    import roboplan.simple_ik as rik

    ik_opts = rik.SimpleIkOptions()
    ik_opts.group_name = "arm"
    ik_opts.check_collisions = False
    ik_opts.max_linear_error_norm = IKOptions().pos_tol
    ik_opts.max_angular_error_norm = IKOptions().rot_tol
    ik_opts.max_restarts = IKOptions().restarts
    ik_opts.max_time = 1.0
    solver = rik.SimpleIk(sc, ik_opts)
    solver.setRngSeed(seed)
    frame = robot.model.frames[robot.tool_id]
    tool, to_tool = frame.name, pin.SE3.Identity()
    if robot.config.tool_parent:
        # A tool frame of ours (the Panda's, on its hand's axis): roboplan reaches for its parent
        # frame, placed where it is when the tool is on the target.
        parent = robot.model.frames[frame.parentFrame]
        tool, to_tool = parent.name, frame.placement.inverse() * parent.placement
    root = robot.model.frames[0].name
    ik_times, ik_ok = [], 0
    for X in targets:
        goal = rc.CartesianConfiguration(root, tool, np.asfortranarray((X_BW * X * to_tool).homogeneous))
        sol = rc.JointConfiguration(names, home)
        t0 = time.perf_counter()
        reached = solver.solveIk(goal, rc.JointConfiguration(names, home), sol)
        ik_times.append(time.perf_counter() - t0)
        ik_ok += bool(reached)
    return times, ok, lengths, ik_times, ik_ok
