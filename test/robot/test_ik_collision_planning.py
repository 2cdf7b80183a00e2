import math
import threading
import time

import numpy as np
import pinocchio as pin
import pytest

from pushgrasp_ros.deadline import Deadline, DeadlinePassed
from pushgrasp_ros.robot.collision import CollisionScene, Obstacle
from pushgrasp_ros.robot.ik import IKOptions, cartesian_path_ik, solve_ik
from pushgrasp_ros.robot.model import RobotModel, push_tool_pose
from pushgrasp_ros.robot.motion import ApproachOptions, plan_approach
from pushgrasp_ros.robot.trajectory import build_trajectory

A = 0.2


@pytest.fixture(scope="module")
def robot():
    return RobotModel()


@pytest.fixture(scope="module")
def scene(robot):
    obs = [
        Obstacle("box", "box", {"x": 0.1, "y": 0.1, "z": 0.3}, (0.55, 0.25, 0.0)),
        Obstacle("can", "cylinder", {"radius": 0.04, "height": 0.25}, (0.6, -0.25, 0.0)),
    ]
    return CollisionScene(robot, obstacles=obs)


def test_ik_round_trip_on_seeded_targets(robot):
    rng = np.random.default_rng(5)
    home = np.array(robot.config.home_joints)
    reached = 0
    for _ in range(40):
        target = robot.tool_pose(robot.full_q(robot.random_arm_q(rng), A))
        res = solve_ik(robot, target, home, hand_q=A, rng=rng)
        if res.reached:
            reached += 1
            X = robot.tool_pose(robot.full_q(res.arm_q, A))
            assert np.linalg.norm(X.translation - target.translation) < 2e-4
            assert np.linalg.norm(pin.log3(X.rotation.T @ target.rotation)) < 2e-3
            assert robot.within_limits(res.arm_q)
    assert reached >= 38


def test_unreachable_target_is_not_reached_not_an_exception(robot):
    far = pin.SE3(np.eye(3), np.array([3.0, 0.0, 1.0]))
    res = solve_ik(robot, far, np.zeros(7), options=IKOptions(restarts=3))
    assert not res.reached and "not reached" in res.message and res.attempts == 4
    assert res.position_error > 1.0


def test_collision_hand_built_cases(robot):
    # The zero pose: the arm straight up through a tall box at the base; clear when moved away.
    through = CollisionScene(robot, obstacles=[Obstacle("pillar", "box", {"x": 0.1, "y": 0.1, "z": 2.0}, (-0.25, 0.0, 0.0))])
    q = robot.full_q(np.zeros(7), A)
    assert through.in_collision(q)
    assert ("wam_link3", "pillar") in through.collisions(q)
    clear = CollisionScene(robot, obstacles=[Obstacle("pillar", "box", {"x": 0.1, "y": 0.1, "z": 2.0}, (0.5, 0.35, 0.0))])
    assert not clear.in_collision(q)
    assert clear.collisions(q) == []
    # Batch agrees with single checks.
    rng = np.random.default_rng(2)
    Q = np.array([robot.full_q(robot.random_arm_q(rng), A) for _ in range(50)])
    np.testing.assert_array_equal(through.in_collision_batch(Q), [through.in_collision(x) for x in Q])


def test_every_broad_phase_and_batch_path_agrees(robot, monkeypatch):
    # The yes/no check picks its broad phase by object count and the batch its method by pair
    # count: each choice gives the same answer as the per-pair report, in collision or not.
    from pushgrasp_ros.bench.robot import cluttered_obstacles
    from pushgrasp_ros.robot import collision

    rng = np.random.default_rng(5)
    obstacles = cluttered_obstacles(rng, 12)
    Q = np.array([robot.full_q(robot.random_arm_q(rng), A) for _ in range(300)])
    answers = []
    for naive_max, pool_max in ((100, 10**6), (0, 0)):
        monkeypatch.setattr(collision, "NAIVE_MAX_OBJECTS", naive_max)
        monkeypatch.setattr(collision, "POOL_MAX_PAIRS", pool_max)
        scene = CollisionScene(robot, obstacles=obstacles)
        single = np.array([scene.in_collision(q) for q in Q])
        np.testing.assert_array_equal(single, [bool(scene.collisions(q)) for q in Q])
        np.testing.assert_array_equal(scene.in_collision_batch(Q), single)
        answers.append(single)
    np.testing.assert_array_equal(*answers)
    assert 0.05 < answers[0].mean() < 0.95  # both kinds of answer tested


def test_sweep_hits_what_both_end_poses_miss(robot):
    obst = Obstacle("can", "cylinder", {"radius": 0.03, "height": 0.2}, (0.64, 0.12, 0.0))
    scene = CollisionScene(robot, obstacles=[obst])
    home = np.array(robot.config.home_joints)
    accept = lambda q: not scene.in_collision(robot.full_q(q, A))  # noqa: E731
    z = robot.config.table.height + robot.config.push_height
    X0, X1 = push_tool_pose(0.45, 0.0, 0.0, z), push_tool_pose(0.72, 0.0, 0.0, z)
    r0 = solve_ik(robot, X0, home, hand_q=A, accept=accept)
    assert r0.reached
    # The can sits beside the push line, between the start and the end pose.
    q0 = robot.full_q(r0.arm_q, A)
    assert not scene.in_collision(q0)
    r1 = solve_ik(robot, X1, r0.arm_q, hand_q=A, accept=accept)
    assert r1.reached and not scene.in_collision(robot.full_q(r1.arm_q, A))
    push = X1.translation - X0.translation
    hits = scene.push_sweep_hits(q0, push, [(obst, np.array([obst.pose]))], include_table=True)
    assert hits and hits[0][1] == "can" and hits[0][0].startswith("bh_f3")
    # A shorter push that stops before the can is clear, and so is the table.
    assert scene.push_sweep_hits(q0, push * 0.1, [(obst, np.array([obst.pose]))]) == []
    # A scene told to stop (the request's deadline passed) stops its sweep checks.
    scene.deadline = Deadline(0.0, budget=1.0)
    with pytest.raises(DeadlinePassed, match="time budget 1 s spent in the push sweep check"):
        scene.push_sweep_hits(q0, push, [(obst, np.array([obst.pose]))])
    scene.deadline = None


def test_push_path_ik_is_smooth_and_straight(robot, scene):
    home = np.array(robot.config.home_joints)
    z = robot.config.table.height + robot.config.push_height
    X0, X1 = push_tool_pose(0.5, 0.0, 0.0, z), push_tool_pose(0.7, 0.0, 0.0, z)
    accept = lambda q: not scene.in_collision(robot.full_q(q, A))  # noqa: E731
    r0 = solve_ik(robot, X0, home, hand_q=A, accept=accept)
    res = cartesian_path_ik(robot, X0, X1, r0.arm_q, hand_q=A)
    assert res.ok, res.message
    assert res.max_joint_step <= 0.3
    for q, p in zip(res.path, res.waypoints, strict=True):
        X = robot.tool_pose(robot.full_q(q, A))
        np.testing.assert_allclose(X.translation, p, atol=2e-4)
        assert abs(X.translation[1]) < 2e-4  # on the line
    # A push out of reach is rejected with the reason.
    bad = cartesian_path_ik(robot, X0, push_tool_pose(1.6, 0.0, 0.0, z), r0.arm_q, hand_q=A)
    assert not bad.ok and "not reachable" in bad.message


def test_planned_approach_valid_and_trajectory_within_limits(robot, scene):
    home = np.array(robot.config.home_joints)
    z = robot.config.table.height + robot.config.push_height
    X0, X1 = push_tool_pose(0.5, 0.0, 0.3, z), push_tool_pose(0.5 + 0.15 * np.cos(0.3), 0.15 * np.sin(0.3), 0.3, z)
    accept = lambda q: not scene.in_collision(robot.full_q(q, A))  # noqa: E731
    goal = solve_ik(robot, X0, home, hand_q=A, accept=accept).arm_q
    res = plan_approach(scene, home, goal, A, ApproachOptions(seed=3))
    assert res.ok, res.message
    np.testing.assert_allclose(res.path[0], home, atol=1e-9)
    np.testing.assert_allclose(res.path[-1], goal, atol=1e-9)
    for a, b in zip(res.path[:-1], res.path[1:], strict=True):
        n = int(np.ceil(np.max(np.abs(b - a)) / 0.005)) + 1  # fine: 5 mrad
        for t in np.linspace(0, 1, n):
            q = a + t * (b - a)
            assert robot.within_limits(q)
            assert not scene.in_collision(robot.full_q(q, A))
    push = cartesian_path_ik(robot, X0, X1, goal, hand_q=A)
    assert push.ok, push.message
    traj = build_trajectory(robot, np.zeros(4), res.path, push.path, push.waypoints, A, robot.hand_q(0.05))
    assert [s[0] for s in traj.stages] == ["open", "approach", "push", "close"]
    assert np.all(np.diff(traj.times) > 0)
    assert traj.positions.shape == (len(traj.times), 11)
    vel = np.abs(traj.velocities[:, :7]).max(axis=0)
    assert np.all(vel <= robot.limits.velocity * 1.02)
    for q in traj.positions[:, :7]:
        assert robot.within_limits(q, tol=1e-6)
    np.testing.assert_allclose(traj.positions[-1, :7], push.path[-1], atol=1e-9)
    # Sampled trajectory stays collision-free (hand at its commanded state).
    for p in traj.positions[:: max(1, len(traj.times) // 200)]:
        assert not scene.in_collision(robot.full_q(p[:7], p[7:])) or p is traj.positions[-1]


def _length(path) -> float:
    return float(np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1)))


def test_the_farthest_shortcut_keeps_a_valid_path_no_longer_than_the_search_found(robot, scene):
    """Each kept motion is collision-free when checked finely, and the path is no longer than
    the RRT's own; where nothing is in the way the shortcut is one straight motion."""
    home = np.array(robot.config.home_joints)
    z = robot.config.table.height + robot.config.push_height
    accept = lambda q: not scene.in_collision(robot.full_q(q, A))  # noqa: E731
    for k, (x, y, yaw) in enumerate([(0.5, 0.0, 0.3), (0.62, 0.1, -0.4), (0.45, -0.12, 0.5)]):
        goal = solve_ik(robot, push_tool_pose(x, y, yaw, z), home, hand_q=A, accept=accept, rng=np.random.default_rng(k)).arm_q
        raw = plan_approach(scene, home, goal, A, ApproachOptions(seed=k, simplify=False))
        cut = plan_approach(scene, home, goal, A, ApproachOptions(seed=k))
        assert raw.ok and cut.ok
        assert cut.path.shape[0] <= raw.path.shape[0] and _length(cut.path) <= _length(raw.path) + 1e-9
        np.testing.assert_allclose(cut.path[[0, -1]], [home, goal], atol=1e-9)
        for a, b in zip(cut.path[:-1], cut.path[1:], strict=True):
            for t in np.linspace(0, 1, int(np.ceil(np.max(np.abs(b - a)) / 0.005)) + 1):
                assert not scene.in_collision(robot.full_q(a + t * (b - a), A))
    free = CollisionScene(robot, include_table=False)
    goal = solve_ik(robot, push_tool_pose(0.5, 0.0, 0.3, z), home, hand_q=A).arm_q
    assert plan_approach(free, home, goal, A, ApproachOptions(seed=0)).path.shape[0] == 2


def test_an_unknown_shortcut_is_named():
    with pytest.raises(ValueError, match="shortcut must be one of .*'bogus'"):
        ApproachOptions(shortcut="bogus")


def test_invalid_goal_is_reported_as_such(robot, scene):
    q_bad = np.array([0.0, 1.5, 0.0, 1.0, 0.0, 0.5, 0.0])  # forearm through the table
    res = plan_approach(scene, np.array(robot.config.home_joints), q_bad, A)
    assert res.status.value == "goal_invalid" and "table" in res.message


def test_a_cancelled_deadline_ends_the_rrt_search(robot, scene):
    """OMPL's termination condition asks the request's deadline (a node shutting down cancels it)."""
    home = np.array(robot.config.home_joints)
    z = robot.config.table.height + robot.config.push_height
    accept = lambda q: not scene.in_collision(robot.full_q(q, A))  # noqa: E731
    goal = solve_ik(robot, push_tool_pose(0.5, 0.0, 0.3, z), home, hand_q=A, accept=accept).arm_q
    cancel = threading.Event()
    cancel.set()
    t = time.perf_counter()
    res = plan_approach(scene, home, goal, A, ApproachOptions(seed=3, time_limit=600.0), deadline=Deadline(math.inf, cancel))
    assert not res.ok and res.status.value == "no_path" and time.perf_counter() - t < 60
    assert plan_approach(scene, home, goal, A, ApproachOptions(seed=3), deadline=Deadline(math.inf, threading.Event())).ok


def test_grouped_scene_gives_the_same_answers(robot):
    # Pose samples of two objects inside one bounding cylinder each: the grouped checks answer
    # exactly as the scene of every sample does, near the samples and away from them.
    rng = np.random.default_rng(6)
    obstacles, groups = [], []
    for k, (x, y) in enumerate(((0.55, 0.15), (0.6, -0.2))):
        idx = []
        for j in range(20):
            p = (x + rng.normal(0, 0.02), y + rng.normal(0, 0.02), rng.uniform(-3, 3))
            idx.append(len(obstacles))
            obstacles.append(Obstacle(f"o{k}#{j}", "box", {"x": 0.06, "y": 0.1, "z": 0.25}, p))
        r = max(np.hypot(o.pose[0] - x, o.pose[1] - y) for o in obstacles[idx[0] :]) + 0.5 * np.hypot(0.06, 0.1) + 0.005
        groups.append((Obstacle(f"hull{k}", "cylinder", {"radius": r, "height": 0.25}, (x, y, 0.0)), idx))
    plain = CollisionScene(robot, obstacles=obstacles)
    grouped = CollisionScene(robot, obstacles=obstacles, groups=groups)
    z = robot.config.table.height + robot.config.push_height
    near = solve_ik(robot, push_tool_pose(0.45, 0.0, 0.0, z), np.array(robot.config.home_joints), hand_q=A).arm_q
    Q = [robot.full_q(near + rng.normal(0, 0.25, 7), A) for _ in range(300)]
    answers = np.array([plain.in_collision(q) for q in Q])
    np.testing.assert_array_equal([grouped.in_collision(q) for q in Q], answers)
    np.testing.assert_array_equal(grouped.in_collision_batch(np.array(Q)), answers)
    assert 0.05 < answers.mean() < 0.95
    assert [bool(grouped.collisions(q)) for q in Q[:50]] == list(answers[:50])
    with pytest.raises(ValueError, match="cover every obstacle"):
        CollisionScene(robot, obstacles=obstacles, groups=groups[:1])
    # Two grouped scenes sharing the table's and each group's scenes (a request's with and without
    # the goal): each answers as the plain scene of its own obstacles, first hits included.
    table_only, parts = CollisionScene.group_scenes(robot, robot.config.table, [(hull, [obstacles[i] for i in idx]) for hull, idx in groups])
    second = [obstacles[i] for i in groups[1][1]]
    both = CollisionScene(robot, obstacles=obstacles, groups=groups, shared=(table_only, parts))
    one = CollisionScene(robot, obstacles=second, groups=[(groups[1][0], list(range(len(second))))], shared=(table_only, parts[1:]))
    plain_one = CollisionScene(robot, obstacles=second)
    np.testing.assert_array_equal(both.in_collision_batch(np.array(Q)), answers)
    one_answers = np.array([plain_one.in_collision(q) for q in Q])
    np.testing.assert_array_equal(one.in_collision_batch(np.array(Q)), one_answers)
    assert one_answers.any() and (answers & ~one_answers).any()
    assert [grouped.first_hit(q) is None for q in Q[:60]] == [not a for a in answers[:60]]
    assert [one.first_hit(q) for q in Q[:60]] == [plain_one.first_hit(q) for q in Q[:60]]
    # A group of one obstacle (an object whose pose is known) has no bound's scene of its own: the
    # same answers as the plain scene, beside groups of many.
    lone = Obstacle("lone", "cylinder", {"radius": 0.036, "height": 0.216}, (0.45, 0.0, 0.0))
    lone_hull = Obstacle("lone_hull", "cylinder", {"radius": 0.041, "height": 0.216}, lone.pose)
    mixed = CollisionScene(robot, obstacles=[*obstacles, lone], groups=[*groups, (lone_hull, [len(obstacles)])])
    plain_mixed = CollisionScene(robot, obstacles=[*obstacles, lone])
    mixed_answers = np.array([plain_mixed.in_collision(q) for q in Q])
    np.testing.assert_array_equal(mixed.in_collision_batch(np.array(Q)), mixed_answers)
    assert (mixed_answers & ~answers).any()  # the lone can is touched where nothing else is
    for q, a in zip(Q[:120], mixed_answers[:120], strict=True):  # a touched object named, none where none is
        hit = mixed.first_hit(q)
        assert (hit is None) == (not a) and (hit is None or hit in {obj for _, obj in plain_mixed.collisions(q)})
    # A shape subset's touch test is the full report filtered to those shapes' links.
    for links in ({f for f in plain._parent_frame_names if "f1" in f}, set(robot.hand_links)):
        touched = [plain.links_touch(q, links) for q in Q[:120]]
        assert touched == [any(link in links for link, _ in plain.collisions(q)) for q in Q[:120]]
    assert any(touched) and not all(touched)


def test_the_first_colliding_configuration_is_found_coarse_first_with_the_same_answer():
    """CollisionScene._first_colliding checks every 8th configuration first, then the ones before the
    first coarse hit: the index is the first colliding one in order, whatever the pattern of hits, and a
    segment that hits early costs fewer checks than it has configurations."""
    from pushgrasp_ros.robot.collision import CollisionScene

    class Flags(CollisionScene):  # the collision answers from a table: configuration k collides iff flags[k]
        def __init__(self, flags):
            self.flags, self.checked = np.asarray(flags, dtype=bool), 0

        def in_collision_batch(self, Q):
            self.checked += len(Q)
            return self.flags[Q[:, 0].astype(int)]

    rng = np.random.default_rng(3)
    for n in (1, 2, 7, 8, 9, 30, 77):
        for p in (0.0, 0.02, 0.1, 0.5, 1.0):
            for _ in range(40):
                flags = rng.random(n) < p
                scene = Flags(flags)
                want = int(np.flatnonzero(flags)[0]) if flags.any() else None
                assert scene._first_colliding(np.arange(n, dtype=float)[:, None]) == want, (n, flags)
    early = Flags(np.arange(80) >= 10)
    assert early._first_colliding(np.arange(80, dtype=float)[:, None]) == 10 and early.checked < 80 / 2
