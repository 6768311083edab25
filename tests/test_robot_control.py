"""The Jaco controller: mink IK (limits, obstacles), ruckig timing (speed, acceleration,
jerk), refusal before motion, no teleport, wrap-around, lines, guards, fingers."""
import math

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

from robot import control as C  # noqa: E402
from robot import ik as K  # noqa: E402
from robot import trajectory as T  # noqa: E402
from robot import world as W  # noqa: E402


@pytest.fixture
def arm():
    return C.Arm(W.build_world(objects=(), seed=0))


def tcp_at(arm, q):
    """The TCP pose at joints ``q``, computed on a scratch copy (test's own kinematics)."""
    scratch = mujoco.MjData(arm.model)
    scratch.qpos[:] = arm.data.qpos
    scratch.qpos[arm.qadr] = q
    mujoco.mj_kinematics(arm.model, scratch)
    return scratch.site_xpos[arm.tcp].copy(), scratch.site_xmat[arm.tcp].reshape(3, 3).copy()


def test_ik_solution_reaches_the_pose_within_the_mjcf_limits_without_moving(arm):
    before = arm.data.qpos.copy()
    target, rot = np.array([0.42, -0.1, 0.80]), C.top_down((0.0, 1.0))
    q = arm.solve_ik(target, rot)
    assert q is not None
    assert np.array_equal(arm.data.qpos, before)          # solved on the kinematic model
    pos, got = tcp_at(arm, q)
    assert np.linalg.norm(pos - target) < K.POS_TOL
    angle = math.acos(np.clip((np.trace(rot.T @ got) - 1) / 2, -1, 1))
    assert angle < K.ROT_TOL
    m = arm.model
    for j, qj in zip(arm.joint_ids, q):
        if m.jnt_limited[j]:
            assert m.jnt_range[j][0] - 1e-6 <= qj <= m.jnt_range[j][1] + 1e-6


def test_ik_keeps_the_hand_out_of_an_object_unless_it_may_touch_it():
    world = W.build_world(objects=("can",), seed=0, placements={"can": (0.40, 0.0, 0.0)})
    arm = C.Arm(world)
    can = world.object_pose("can")[0]
    # The TCP at mid-height of the can's axis: the fingers would stand inside its wall.
    target, rot = can + [0, 0, 0.05], C.top_down((1.0, 0.0))
    assert arm.solve_ik(target, rot) is None
    arm.allowed = frozenset(world.body_geoms("can"))
    q = arm.solve_ik(target, rot)
    assert q is not None
    assert arm.collisions(q) & set(world.body_geoms("can"))    # it does reach into it


def test_unreachable_target_is_refused_before_the_arm_moves(arm):
    q0, ctrl0 = arm.q, arm.data.ctrl.copy()
    motion = arm.move_to(np.array([1.6, 0.0, 0.75]), C.top_down((1.0, 0.0)), what="far cup")
    assert not motion.ok and motion.reason.startswith("far cup unreachable: (1.600")
    assert "\n" not in motion.reason
    assert arm.sim_time == 0.0 and np.array_equal(arm.q, q0)
    assert np.array_equal(arm.data.ctrl, ctrl0)          # no set-point was even changed
    line = arm.move_line(np.array([1.6, 0.0, 0.75]), C.top_down((1.0, 0.0)))
    assert not line.ok and "unreachable in a straight line" in line.reason
    assert arm.sim_time == 0.0


def test_ruckig_timing_keeps_every_joint_within_speed_acceleration_and_jerk():
    limits = T.Limits(np.asarray(C.JOINT_SPEED), np.asarray(C.JOINT_ACCEL),
                      np.asarray(C.JOINT_JERK))
    path = [np.zeros(6), np.array([1.2, -0.4, 0.3, 2.0, 0.0, -1.0]),
            np.array([1.3, -0.3, 0.3, 2.1, 0.1, -1.0])]
    timing = T.PathTiming(path, limits)
    dt = 0.002
    ts = np.arange(0.0, timing.duration + dt, dt)
    q = np.array([timing.sample(t)[0] for t in ts])
    v = np.diff(q, axis=0) / dt
    a = np.diff(v, axis=0) / dt
    assert np.allclose(q[0], path[0]) and np.allclose(q[-1], path[-1])
    assert np.all(np.abs(v) <= limits.velocity * 1.01 + 1e-9)
    # Inside segments (the corner at the middle way-point turns the direction) the
    # acceleration and jerk stay under their limits.
    corner = int(np.argmin(np.linalg.norm(q - path[1], axis=1)))
    inner = np.r_[0:corner - 3, corner + 3:len(a)]
    assert np.all(np.abs(a[inner]) <= limits.acceleration * 1.02)
    jerk = np.diff(a[inner[inner < corner - 4]], axis=0) / dt
    assert np.all(np.abs(jerk) <= limits.jerk * 1.05)
    # Time-optimal: no slower than the slowest joint at full speed plus its ramps.
    longest = np.max(np.abs(path[-1] - path[0]) / limits.velocity)
    assert timing.duration < longest + 2.0


def test_a_move_respects_the_datasheet_speeds_and_nothing_is_teleported(arm):
    q0 = arm.q
    target = arm.solve_ik(np.array([0.45, -0.2, 0.80]), C.top_down((1.0, 1.0)))
    assert np.max(np.abs(target - q0)) > 1.0            # a long move
    trace = []
    arm.step_hooks.append(lambda: trace.append((arm.q, arm.data.qvel[arm.vadr].copy())))
    assert arm.move_joints(target).ok
    qs = np.array([q for q, _ in trace])
    speeds = np.array([v for _, v in trace])
    dt = arm.model.opt.timestep
    # Continuous: no step moves a joint further than its speed limit allows (with margin for
    # the servo's tracking), so nothing jumped.
    steps = np.abs(np.diff(np.vstack([q0, qs]), axis=0))
    assert np.all(steps <= np.asarray(C.JOINT_SPEED) * dt * 1.2)
    assert np.all(np.abs(speeds) <= np.asarray(C.JOINT_SPEED) * 1.1)
    assert np.max(np.abs(arm.q - target)) < C.SETTLE_TOL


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
    deviation, speed = [], []

    def off_line():
        p = arm.data.site_xpos[arm.tcp]
        u = (end - start) / np.linalg.norm(end - start)
        rel = p - start
        deviation.append(np.linalg.norm(rel - (rel @ u) * u))
        speed.append(p.copy())
    arm.step_hooks.append(off_line)
    assert arm.move_line(end, rot, speed=0.1).ok
    assert max(deviation) < 0.01
    assert np.linalg.norm(arm.tcp_pose()[0] - end) < 0.005
    tcp_speed = np.linalg.norm(np.diff(np.array(speed), axis=0), axis=1) / arm.model.opt.timestep
    assert np.max(tcp_speed) < 0.1 * 1.15                # the commanded TCP speed


@pytest.mark.parametrize("xy", [(0.50, -0.03), (0.25, 0.10)])
def test_the_speed_a_line_will_reach_is_read_before_moving(arm, xy):
    """A blow's line far from the base and one near it (where the joints' limits cap the
    TCP's speed): the speed predicted at each point of the line is what the timed reference's
    own kinematics give there, and what the arm then moves at."""
    rot = C.top_down((1.0, 0.0))
    start, end = np.array([*xy, 0.90]), np.array([*xy, 0.76])
    assert arm.move_to(start, rot).ok
    line = arm.plan_line(end, rot)
    length = float(np.linalg.norm(end - start))
    timing = T.PathTiming(line, arm.limits, length, min(0.35, C.LINEAR_SPEED))
    dt = arm.model.opt.timestep
    ref = np.array([tcp_at(arm, timing.sample(t)[0])[0]
                    for t in np.arange(0, timing.duration, dt)])
    travelled = np.linalg.norm(ref - ref[0], axis=1)
    ref_speed = np.linalg.norm(np.gradient(ref, dt, axis=0), axis=1)
    fractions = (0.3, 0.5, 0.65, 0.8)
    for fraction, predicted in zip(fractions, arm.line_speeds(line, length, 0.35, fractions)):
        i = int(np.argmin(np.abs(travelled - fraction * length)))
        assert predicted == pytest.approx(ref_speed[i], rel=0.12), fraction
    seen = []
    arm.step_hooks.append(lambda: seen.append(arm.data.site_xpos[arm.tcp].copy()))
    assert arm.move_line(end, rot, speed=0.35).ok
    moved = np.linalg.norm(np.diff(np.array(seen), axis=0), axis=1) / dt
    gone = np.linalg.norm(np.array(seen) - start, axis=1)[1:]
    at = int(np.argmin(np.abs(gone - 0.65 * length)))
    assert moved[at] == pytest.approx(arm.line_speeds(line, length, 0.35, [0.65])[0],
                                      rel=0.12)


def test_guarded_move_stops_on_the_table(arm):
    rot = C.top_down((1.0, 0.0))
    assert arm.move_to(np.array([0.4, -0.2, 0.85]), rot).ok
    arm.allowed = frozenset({arm.world.table_geom})     # it is meant to reach the table
    motion = arm.move_line(np.array([0.4, -0.2, 0.65]), rot, guard=arm.hand_touches)
    assert motion.ok and motion.stopped_by_guard
    # The open fingertips reach 2 mm below the TCP: stopped at the surface, not through it.
    assert abs(arm.tcp_pose()[0][2] - (W.TABLE_TOP_Z - 0.002)) < 0.006


def test_fingers_close_until_they_stop(arm):
    closed = arm.close_hand()
    assert np.all(closed > 1.2)                              # nothing in between
    world = W.build_world(objects=("can",), seed=0)
    arm2 = C.Arm(world)
    arm2.allowed = frozenset(world.body_geoms("can"))
    can = world.data.xpos[world.object_body("can")]
    rot = C.top_down((1.0, 0.0))
    assert arm2.move_to(can + [0, 0, 0.22], rot).ok
    assert arm2.move_line(can + [0, 0, 0.09], rot).ok
    stopped = arm2.close_hand()
    assert np.all(stopped < 1.1)                             # blocked by the 6.6 cm can
    assert arm2.fingers_touching(world.part_geoms("can", "containingPart")) == 3


def test_a_joint_path_that_folds_the_arm_onto_itself_is_not_clear(arm):
    # A side grasp's wrist and the hand-over pose: the straight joint path between them
    # swings the hand's knuckle into the upper arm; by way of the home pose both legs are
    # clear (what robot.hand_over then takes).
    arm.data.qpos[arm.finger_qadr] = 1.1          # closed about a bottle, as when holding it
    side_grasp = np.array([2.526, 4.219, 0.734, 5.139, -1.831, 0.239])
    hand_over = np.array([-1.297, 3.988, 0.755, 4.039, 1.913, 2.617])
    home = np.array(W.HOME_QPOS)
    assert not arm.folds_onto_itself(side_grasp) and not arm.folds_onto_itself(hand_over)
    assert not arm.joint_path_clear(side_grasp, hand_over)
    delta = arm.nearest(side_grasp, hand_over) - side_grasp
    assert any(arm.folds_onto_itself(side_grasp + delta * k / 40) for k in range(41))
    assert arm.joint_path_clear(side_grasp, home) and arm.joint_path_clear(home, hand_over)
    # endless joints go the short way round
    assert np.all(np.abs(arm.nearest(side_grasp, hand_over) - side_grasp)[~arm.limited] <= math.pi)


def test_a_carried_move_that_turns_the_hand_goes_slower():
    # A held object in a friction grip is thrown by a fast turn: a carried joint move that
    # turns the hand by more than CARRIED_TURN goes at CARRIED_TURN_SPEED; one that moves
    # the hand 30 cm keeping its rotation, and any move with nothing carried, at full speed.
    def peak(turn: float, carry: bool) -> float:
        world = W.build_world(objects=("bottle",), seed=0)
        arm = C.Arm(world)
        pos, rot = arm.tcp_pose()
        target = arm.solve_ik(pos + np.array([0.2, 0.2, -0.1]), rot)
        target[5] += turn                                 # the wrist's last joint
        carried = arm.carried(world.object_body("bottle")) if carry else None
        fastest = []
        arm.step_hooks.append(lambda: fastest.append(
            float(np.max(np.abs(arm.data.qvel[arm.vadr]) / np.asarray(C.JOINT_SPEED)))))
        assert arm.move_joints_clear(target, ignore=world.object_geoms("bottle"),
                                     carried=carried).ok
        return max(fastest)

    assert peak(1.5, carry=True) <= C.CARRIED_TURN_SPEED * 1.1
    assert peak(1.5, carry=False) > 0.8
    assert peak(0.0, carry=True) > 0.8


def test_chained_lines_are_planned_from_where_the_line_before_ends():
    """plan_poses plans line (1, 2) from the end of line (0, 1), where the arm will stand,
    not from pose 1's own IK solution; an unchained line starts at its pose's solution."""
    from robot.planning import plan_poses

    class Arm:
        """IK gives pose i the joints (i, …); a line from q to a pose ends at q + 10."""
        def __init__(self):
            self.starts = []

        def solve_ik(self, pos, rot=None):
            return np.full(6, float(pos[0]))

        def collides(self, q, held=()):
            return False

        def plan_line(self, pos, rot=None, start_q=None):
            self.starts.append(float(start_q[0]))
            return [np.asarray(start_q), np.asarray(start_q) + 10.0]

    arm = Arm()
    poses = [(f"p{i}", np.array([float(i), 0.0, 0.0]), None) for i in range(4)]
    plan = plan_poses(arm, poses, "test", lines=((0, 1), (1, 2), (0, 3)))
    assert plan.ok
    assert arm.starts == [0.0, 10.0, 0.0]        # line (1, 2) from line (0, 1)'s end
    assert [float(path[-1][0]) for path in plan.lines] == [10.0, 20.0, 10.0]


@pytest.mark.parametrize("start, said", [("pre-grasp", "from the pre-grasp"),
                                         ("above the spot", "from above the spot")])
def test_an_infeasible_line_names_the_place_it_starts_from(start, said):
    from robot.planning import plan_poses

    class Arm:
        def solve_ik(self, pos, rot=None):
            return np.zeros(6)

        def collides(self, q, held=()):
            return False

        def plan_line(self, pos, rot=None, start_q=None):
            return None

    poses = [(start, np.zeros(3), None), ("grasp", np.array([0.0, 0.0, -0.1]), None)]
    plan = plan_poses(Arm(), poses, "grasp holdingPart(knife)", lines=((0, 1),))
    assert plan.reason == f"grasp holdingPart(knife): grasp unreachable in a straight line {said}"
