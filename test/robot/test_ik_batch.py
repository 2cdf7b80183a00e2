"""The compiled batch IK: its kinematics against Pinocchio's, reachability, limits, bad targets."""

import numpy as np
import pinocchio as pin
import pytest

from pushgrasp_ros.robot.ik import IKOptions, solve_ik_batch
from pushgrasp_ros.robot.ik_kernel import _fk_jacobian
from pushgrasp_ros.robot.model import RobotModel


@pytest.fixture(scope="module")
def robot():
    return RobotModel()


def test_kernel_kinematics_match_pinocchio(robot):
    joints, tool = robot.tool_chain()
    placements = np.array([j[0] for j in joints])
    axes = np.array([j[1] for j in joints])
    qidx = np.array([j[2] for j in joints], dtype=np.int64)
    p, R, J = np.empty(3), np.empty((3, 3)), np.empty((6, 7))
    scratch = np.empty((len(joints), 3)), np.empty((len(joints), 3))
    rng = np.random.default_rng(3)
    for _ in range(20):
        q = robot.random_arm_q(rng)
        _fk_jacobian(q, placements, axes, qidx, tool, p, R, J, *scratch)
        qf = robot.full_q(q, rng.uniform(0.0, 2.0, 4))  # the hand's joints do not move the tool
        J_ref = pin.computeFrameJacobian(robot.model, robot.data, qf, robot.tool_id, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)[:, robot.arm_q_idx]
        M = robot.data.oMf[robot.tool_id]
        np.testing.assert_allclose(p, M.translation, atol=1e-12)
        np.testing.assert_allclose(R, M.rotation, atol=1e-12)
        np.testing.assert_allclose(J, J_ref, atol=1e-12)


def test_batch_reaches_reachable_targets_within_limits(robot):
    rng = np.random.default_rng(11)
    targets = [robot.tool_pose(robot.full_q(robot.random_arm_q(rng), 0.1)) for _ in range(200)]
    home = np.array(robot.config.home_joints)
    res = solve_ik_batch(robot, targets, home, rng=np.random.default_rng(0))
    assert res.arm_q.shape == (200, 7) and res.reached.mean() >= 0.99
    opts = IKOptions()
    for X, q, ok in zip(targets, res.arm_q, res.reached, strict=True):
        assert robot.within_limits(q)
        if ok:
            M = robot.tool_pose(robot.full_q(q, 0.1))
            assert np.linalg.norm(M.translation - X.translation) < opts.pos_tol
            assert np.linalg.norm(pin.log3(M.rotation.T @ X.rotation)) < opts.rot_tol
    # Seeded: the same call gives the same answer; a seed per target is accepted.
    again = solve_ik_batch(robot, targets, np.tile(home, (200, 1)), rng=np.random.default_rng(0))
    np.testing.assert_array_equal(again.arm_q, res.arm_q)


def test_seed_at_the_solution_needs_one_attempt(robot):
    rng = np.random.default_rng(4)
    Q = np.array([robot.random_arm_q(rng) for _ in range(10)])
    targets = [robot.tool_pose(robot.full_q(q, 0.1)) for q in Q]
    res = solve_ik_batch(robot, targets, Q, options=IKOptions(restarts=0))
    assert res.reached.all() and (res.attempts == 1).all()
    np.testing.assert_allclose(res.arm_q, Q, atol=1e-9)


def test_unreachable_target_is_reported_not_raised(robot):
    far = pin.SE3(np.eye(3), np.array([3.0, 0.0, 1.0]))
    near = robot.tool_pose(robot.full_q(np.array(robot.config.home_joints), 0.1))
    res = solve_ik_batch(robot, [far, near], np.array(robot.config.home_joints), options=IKOptions(restarts=3))
    assert list(res.reached) == [False, True]
    assert res.attempts[0] == 4 and res.position_error[0] > 1.0 and np.isfinite(res.arm_q).all()
    assert robot.within_limits(res.arm_q[0])


def test_compiled_attempt_is_the_python_iteration(robot):
    # Same start, same target: the same outcome after the same number of iterations, the
    # same configuration to rounding, reached or not (random starts fail often).
    from pushgrasp_ros.robot.ik import _dls, _dls_python

    rng = np.random.default_rng(8)
    hq = robot.hand_q(0.2)
    opts = IKOptions()
    outcomes = []
    for _ in range(60):
        X = robot.X_BW * robot.tool_pose(robot.full_q(robot.random_arm_q(rng), hq))
        start = robot.random_arm_q(rng)
        qa, ea, ia, oka = _dls(robot, X, start, hq, opts)
        qb, eb, ib, okb = _dls_python(robot, X, start, hq, opts)
        assert (oka, ia) == (okb, ib)
        if oka:
            np.testing.assert_allclose(qa, qb, atol=1e-8)
        outcomes.append(oka)
    assert 0 < sum(outcomes) < len(outcomes)


def test_kernel_log6_and_jlog6_match_pinocchio(robot):
    from pushgrasp_ros.robot.ik_kernel import _jlog6, _log6

    rng = np.random.default_rng(9)
    for angle in (0.0, 1e-7, 1e-3, 0.0099, 0.0101, 0.3, 2.0, 3.1):
        w = rng.normal(size=3)
        M = pin.SE3(pin.exp3(angle * w / np.linalg.norm(w)), rng.normal(size=3))
        out, J = np.empty(6), np.empty((6, 6))
        _log6(M.rotation.copy(), M.translation.copy(), out)
        _jlog6(M.rotation.copy(), M.translation.copy(), J)
        np.testing.assert_allclose(out, pin.log6(M).vector, atol=1e-12)
        # Pinocchio's closed forms lose digits between about 1e-4 and 1e-2 rad (ours: Taylor there).
        np.testing.assert_allclose(J, pin.Jlog6(M), atol=1e-12 if not 1e-4 < angle < 1e-2 else 1e-6)


def test_the_kernel_takes_the_chains_length_from_the_model_a_6_dof_arm():
    """The Unitree Z1 (6 arm joints, example-robot-data): the compiled kinematics match Pinocchio's,
    and the batch IK reaches poses of random configurations with 6 joints."""
    import example_robot_data as erd

    from pushgrasp_ros.robot.ik_kernel import dls_batch
    from pushgrasp_ros.robot.model import revolute_chain

    z1 = erd.load("z1")
    m, d = z1.model, z1.model.createData()
    arm_q_idx = np.array([m.joints[m.getJointId(f"joint{k}")].idx_q for k in range(1, 7)])
    tool_id = m.getFrameId("gripperStator", pin.FrameType.BODY)
    joints, tool = revolute_chain(m, tool_id, arm_q_idx)
    assert len(joints) == 6
    placements = np.array([j[0] for j in joints])
    axes = np.array([j[1] for j in joints])
    qidx = np.array([j[2] for j in joints], dtype=np.int64)
    lo, hi = m.lowerPositionLimit[arm_q_idx], m.upperPositionLimit[arm_q_idx]
    rng = np.random.default_rng(5)
    p, R, J = np.empty(3), np.empty((3, 3)), np.empty((6, 6))
    scratch = np.empty((6, 3)), np.empty((6, 3))
    targets_p, targets_R = [], []
    for _ in range(30):
        q = rng.uniform(lo, hi)
        _fk_jacobian(q, placements, axes, qidx, tool, p, R, J, *scratch)
        qf = pin.neutral(m)
        qf[arm_q_idx] = q
        J_ref = pin.computeFrameJacobian(m, d, qf, tool_id, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)[:, arm_q_idx]
        np.testing.assert_allclose(p, d.oMf[tool_id].translation, atol=1e-12)
        np.testing.assert_allclose(R, d.oMf[tool_id].rotation, atol=1e-12)
        np.testing.assert_allclose(J, J_ref, atol=1e-12)
        targets_p.append(p.copy())
        targets_R.append(R.copy())
    n = len(targets_p)
    seeds = np.tile(0.5 * (lo + hi), (n, 1))
    restarts = rng.uniform(lo, hi, size=(n, 20, 6))
    q, reached, pe, re, _ = dls_batch(np.array(targets_p), np.array(targets_R), seeds, restarts, placements, axes, qidx, tool, lo, hi, 1e-4, 1e-3, 200, 1e-3, 0.2)
    assert q.shape == (n, 6)
    assert reached.mean() >= 0.9, f"reached {reached.sum()} of {n}"
    assert np.all(q >= lo - 1e-12) and np.all(q <= hi + 1e-12)
    for k in np.flatnonzero(reached):
        qf = pin.neutral(m)
        qf[arm_q_idx] = q[k]
        pin.framesForwardKinematics(m, d, qf)
        assert np.linalg.norm(d.oMf[tool_id].translation - targets_p[k]) < 1e-4
