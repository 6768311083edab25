"""The Jaco controller: IK, reachability before motion, servo wrap-around, lines, guards."""
import math

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

from robot import control as C  # noqa: E402
from robot import world as W  # noqa: E402


@pytest.fixture
def arm():
    return C.Arm(W.build_world(objects=(), seed=0))


def test_ik_solution_reaches_the_pose_without_touching_the_simulation(arm):
    before = arm.data.qpos.copy()
    target, rot = np.array([0.42, -0.1, 0.80]), C.top_down((0.0, 1.0))
    q = arm.solve_ik(target, rot)
    assert q is not None
    assert np.array_equal(arm.data.qpos, before)          # solved on the scratch copy
    scratch = mujoco.MjData(arm.model)
    scratch.qpos[:] = before
    scratch.qpos[arm.qadr] = q
    mujoco.mj_kinematics(arm.model, scratch)
    assert np.linalg.norm(scratch.site_xpos[arm.tcp] - target) < C.POS_TOL
    got = scratch.site_xmat[arm.tcp].reshape(3, 3)
    assert np.linalg.norm(C._rotation_error(rot, got)) < C.ROT_TOL
    lim = arm.limited
    assert np.all(q[lim] >= arm.lower[lim]) and np.all(q[lim] <= arm.upper[lim])


def test_unreachable_target_is_reported_and_the_arm_does_not_move(arm):
    q0 = arm.q
    motion = arm.move_to(np.array([1.6, 0.0, 0.75]), C.top_down((1.0, 0.0)), what="far cup")
    assert not motion.ok and "far cup unreachable" in motion.reason
    assert arm.sim_time == 0.0 and np.array_equal(arm.q, q0)
    line = arm.move_line(np.array([1.6, 0.0, 0.75]), C.top_down((1.0, 0.0)))
    assert not line.ok and "unreachable" in line.reason and arm.sim_time == 0.0


def test_unlimited_joints_take_the_short_way_round(arm):
    q0 = arm.q
    target = q0.copy()
    target[0] += 2 * math.pi - 0.3                      # same as turning back by 0.3 rad
    swing = []
    arm.step_hooks.append(lambda: swing.append(abs(arm.q[0] - q0[0])))
    assert arm.move_joints(target).ok
    assert max(swing) < 0.4
    assert abs(C.wrap(arm.q[0] - target[0])) < 0.01


def test_straight_line_stays_on_the_line(arm):
    rot = C.top_down((1.0, 0.0))
    start, end = np.array([0.35, -0.15, 0.85]), np.array([0.35, 0.15, 0.85])
    assert arm.move_to(start, rot).ok
    deviation = []

    def off_line():
        p = arm.data.site_xpos[arm.tcp]
        u = (end - start) / np.linalg.norm(end - start)
        rel = p - start
        deviation.append(np.linalg.norm(rel - (rel @ u) * u))
    arm.step_hooks.append(off_line)
    assert arm.move_line(end, rot).ok
    assert max(deviation) < 0.01
    assert np.linalg.norm(arm.tcp_pose()[0] - end) < 0.005


def test_guarded_move_stops_on_the_table(arm):
    rot = C.top_down((1.0, 0.0))
    assert arm.move_to(np.array([0.4, -0.2, 0.85]), rot).ok
    motion = arm.move_line(np.array([0.4, -0.2, 0.65]), rot, guard=arm.hand_touches)
    assert motion.ok and motion.stopped_by_guard
    # The open fingertips reach 2 mm below the TCP: stopped at the surface, not through it.
    assert abs(arm.tcp_pose()[0][2] - (W.TABLE_TOP_Z - 0.002)) < 0.006


def test_fingers_close_until_they_stop(arm):
    closed = arm.close_hand()
    assert np.all(closed > 1.2)                              # nothing in between
    world = W.build_world(objects=("can",), seed=0)
    arm2 = C.Arm(world)
    can = world.data.xpos[world.object_body("can")]
    rot = C.top_down((1.0, 0.0))
    assert arm2.move_to(can + [0, 0, 0.22], rot).ok
    assert arm2.move_line(can + [0, 0, 0.09], rot).ok
    stopped = arm2.close_hand()
    assert np.all(stopped < 1.1)                             # blocked by the 6.6 cm can
    assert arm2.fingers_touching(world.part_geoms("can", "containingPart")) == 3
