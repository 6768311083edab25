"""Moving the Jaco: inverse kinematics, timed joint paths, Cartesian and guarded moves,
fingers.

Everything here acts only through the position actuators' set-points (``data.ctrl``) and
``mj_step``; nothing is teleported. The tool centre point (TCP) is the site
``jaco_hand_tcp`` that :mod:`robot.world` adds between the fingertips.

* **IK** is mink's differential IK as a quadratic program on the world's kinematic model
  (:mod:`robot.ik`): the MJCF's joint limits, the datasheet's joint speeds, and collision
  avoidance between the arm and hand and every object the current primitive does not act
  on (``Arm.allowed``), the table included. A target is *reachable* when the solve
  converges within tolerance; every motion checks that for all its way-points before the
  arm moves at all.
* **Timing**: every joint path — a free move's straight joint line or a Cartesian line's
  IK way-points — is timed by ruckig, time-optimal under the joint speed, acceleration and
  jerk limits (:mod:`robot.trajectory`), and followed with velocity feed-forward; the arm
  then settles with an anti-wind-up integral correction (see :meth:`Arm.follow`).
"""
from __future__ import annotations

import functools
import math
import time
from dataclasses import dataclass
from typing import Callable

import mujoco
import numpy as np

from robot.contacts import pairs, touched_by
from robot.errors import RobotError
from robot import ik as K
from robot import trajectory as T
from robot import world as W

# Kinova JACO² 6-DOF technical specifications (KG-3 user guide, "Specifications"): maximum
# joint speed 36 °/s for the large actuators (joints 1–3) and 48 °/s for the small ones
# (joints 4–6), maximum Cartesian speed of the hand 20 cm/s.
JOINT_SPEED = tuple(math.radians(v) for v in (36, 36, 36, 48, 48, 48))   # rad/s
LINEAR_SPEED = 0.20        # m/s along Cartesian lines, at most
# The datasheet gives no joint acceleration: 2 rad/s² is what the simulated wrist (7 N·m
# force limit on its armature) follows without lagging its set-point; the jerk limit
# reaches that acceleration in 0.1 s.
JOINT_ACCEL = (2.0,) * 6   # rad/s²
JOINT_JERK = (20.0,) * 6   # rad/s³
WAYPOINT_SPACING = 0.01    # m between IK way-points of a line
# A held object sits in a friction grip: a joint move that turns it fast throws it (a hammer
# held by its handle and turned head up slid out at full speed and held, sliding 9 mm, at
# 0.4; e2e world 7109). Carried moves that turn the hand more than CARRIED_TURN go at
# CARRIED_TURN_SPEED of the joints' speeds.
CARRIED_TURN = 0.5         # rad of the TCP's rotation along the move
CARRIED_TURN_SPEED = 0.4   # fraction of JOINT_SPEED
SETTLE_TOL = 0.003         # rad: servo considers the arm arrived
SETTLE_TIME = 1.5          # s: longest wait for the arm to settle after a trajectory
INTEGRAL_GAIN = 0.05       # per 10 ms of settling
FRICTION_BAND = 0.01       # rad/s: below this reference speed the friction offset fades
POS_TOL, ROT_TOL = K.POS_TOL, K.ROT_TOL
IK_RESTARTS = K.IK_RESTARTS

TCP_SITE = W.TCP_SITE


def wrap(angle: float) -> float:
    """Angle folded into (−π, π]."""
    return math.atan2(math.sin(angle), math.cos(angle))


def rotation_angle(rot: np.ndarray) -> float:
    """The angle (rad) of the 3×3 rotation ``rot``: arccos((tr R − 1) / 2)."""
    return math.acos(float(np.clip((np.trace(rot) - 1.0) / 2.0, -1.0, 1.0)))


@dataclass
class Motion:
    """What a move did: ``ok`` False means it stopped short (``reason`` says why);
    ``unplanned``: it did not start (no straight line from here), the arm has not moved."""
    ok: bool
    reason: str = ""
    stopped_by_guard: bool = False
    unplanned: bool = False


@dataclass(frozen=True, eq=False)
class Carried:
    """A free body held rigidly in the hand: its pose against the TCP's, to move it along
    when a joint path is checked in the scratch state."""
    mine: np.ndarray                # ngeom booleans: which geoms are its own
    qposadr: int                    # its free joint's (x, y, z, qw, qx, qy, qz)
    offset: np.ndarray              # body origin in the TCP frame
    turn: np.ndarray                # 3×3 body rotation in the TCP frame

    @classmethod
    def of(cls, model, data, body: int, tcp_pos, tcp_rot) -> "Carried":
        joint = int(model.body_jntadr[body])
        if joint < 0 or model.jnt_type[joint] != mujoco.mjtJoint.mjJNT_FREE:
            raise RobotError(f"body {model.body(body).name!r} has no free joint to carry")
        mine = model.geom_bodyid == body
        pos, rot = data.xpos[body], data.xmat[body].reshape(3, 3)
        return cls(mine, int(model.jnt_qposadr[joint]), tcp_rot.T @ (pos - tcp_pos),
                   tcp_rot.T @ rot)

    def place(self, d, tcp_pos, tcp_rot) -> None:
        """Set the body's free joint in ``d`` to where it is with the TCP at this pose."""
        quat = np.empty(4)
        mujoco.mju_mat2Quat(quat, (tcp_rot @ self.turn).ravel())
        d.qpos[self.qposadr:self.qposadr + 3] = tcp_pos + tcp_rot @ self.offset
        d.qpos[self.qposadr + 3:self.qposadr + 7] = quat

    def hits(self, g, hit, is_robot, ignore=()) -> bool:
        """Whether the body penetrates any geom but the robot's, its own and ``ignore``."""
        if not len(g):
            return False
        mine = self.mine[g]
        one = mine[:, 0] ^ mine[:, 1]
        other = np.where(mine[:, 0], g[:, 1], g[:, 0])
        free = ~is_robot[other] & ~np.isin(other, list(ignore))
        return bool(np.any(hit & one & free))


class Arm:
    """Controller of the Jaco in one :class:`robot.world.World`.

    ``sim_time`` and ``wall_time`` accumulate over every physics step this controller takes,
    so that the real-time factor of a whole evaluation is ``sim_time / wall_time``.
    """

    def __init__(self, world: W.World, seed: int = 0):
        if not world.arm:
            raise RobotError("this world was built without the arm (arm=False)")
        self.world = world
        self.model, self.data = world.model, world.data
        m = self.model
        self.joint_ids = [m.joint(n).id for n in W.ARM_JOINTS]
        self.qadr = np.array([m.jnt_qposadr[j] for j in self.joint_ids])
        self.vadr = np.array([m.jnt_dofadr[j] for j in self.joint_ids])
        self.limited = np.array([bool(m.jnt_limited[j]) for j in self.joint_ids])
        self.lower = np.array([m.jnt_range[j][0] if l else -np.inf
                               for j, l in zip(self.joint_ids, self.limited)])
        self.upper = np.array([m.jnt_range[j][1] if l else np.inf
                               for j, l in zip(self.joint_ids, self.limited)])
        self.act = np.array([m.actuator(n).id for n in W.ARM_JOINTS])
        gain = m.actuator_gainprm[self.act, 0]
        self._lead = -m.actuator_biasprm[self.act, 2] / gain     # kv / kp per joint (s)
        # armature / kp per joint (s²): the set-point offset that accelerates the joint's
        # (armature-dominated) inertia along the reference
        self._lead_acc = m.dof_armature[self.vadr] / gain
        # frictionloss / kp per joint (rad): the set-point offset that overcomes the joints'
        # dry friction, which would otherwise hold each joint that far short of its goal
        self._friction = m.dof_frictionloss[self.vadr] / gain
        self.finger_act = np.array([m.actuator(n).id for n in W.FINGER_JOINTS])
        self.finger_qadr = np.array([m.jnt_qposadr[m.joint(n).id] for n in W.FINGER_JOINTS])
        self.finger_vadr = np.array([m.jnt_dofadr[m.joint(n).id] for n in W.FINGER_JOINTS])
        self.tcp = m.site(TCP_SITE).id
        self.hand_body = m.body(W.HAND_BODY).id
        self.robot_geoms = frozenset(g for g in range(m.ngeom)
                                     if m.geom(g).name.startswith(W.ARM_PREFIX))
        self.finger_geoms = tuple(
            frozenset(g for g in range(m.ngeom)
                      if m.geom_bodyid[g] in (m.body(a).id, m.body(b).id))
            for a, b in W.FINGER_BODIES)
        self.is_robot = np.zeros(m.ngeom, bool)
        self.is_robot[list(self.robot_geoms)] = True
        self.finger_masks = []
        for fg in self.finger_geoms:
            mask = np.zeros(m.ngeom, bool)
            mask[list(fg)] = True
            self.finger_masks.append(mask)
        self._scratch = mujoco.MjData(m)
        # Geom pairs that are the arm folded onto itself: the bodies up to the upper arm
        # against those past the elbow's link (as the IK's self-collision rows).
        upper, fore = K.self_collision_groups(m, self.robot_geoms)
        self._folded = np.zeros((m.ngeom, m.ngeom), bool)
        self._folded[np.ix_(upper, fore)] = True
        self._folded[np.ix_(fore, upper)] = True
        self.ik = K.IK(world, W.ARM_JOINTS, JOINT_SPEED, np.random.default_rng(seed))
        self.limits = T.Limits(np.asarray(JOINT_SPEED), np.asarray(JOINT_ACCEL),
                               np.asarray(JOINT_JERK))
        # World geoms the arm and hand may touch: what the current primitive acts on and
        # what the hand holds (set by the primitives); the IK keeps clear of all others.
        self.allowed: frozenset = frozenset()
        self.sim_time = 0.0
        self.wall_time = 0.0
        self.step_hooks: list[Callable[[], None]] = []

    # --- state -----------------------------------------------------------------------------
    @property
    def q(self) -> np.ndarray:
        return self.data.qpos[self.qadr].copy()

    def tcp_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """(position, 3×3 rotation) of the TCP site in the world."""
        return (self.data.site_xpos[self.tcp].copy(),
                self.data.site_xmat[self.tcp].reshape(3, 3).copy())

    def tcp_at(self, q) -> tuple[np.ndarray, np.ndarray]:
        """(position, 3×3 rotation) the TCP would have at joint angles ``q`` (scratch state;
        the arm does not move)."""
        d = self._scratch
        d.qpos[:] = self.data.qpos
        d.qpos[self.qadr] = q
        mujoco.mj_kinematics(self.model, d)
        return d.site_xpos[self.tcp].copy(), d.site_xmat[self.tcp].reshape(3, 3).copy()

    def step(self, n: int = 1) -> None:
        """Advance the physics ``n`` steps (the only place the simulation moves)."""
        start = time.perf_counter()
        for _ in range(n):
            mujoco.mj_step(self.model, self.data)
            for hook in self.step_hooks:
                hook()
        self.wall_time += time.perf_counter() - start
        self.sim_time += n * self.model.opt.timestep

    def wait(self, seconds: float) -> None:
        self.step(max(1, int(round(seconds / self.model.opt.timestep))))

    # --- inverse kinematics ----------------------------------------------------------------
    def solve_ik(self, pos, rot=None, q_start=None, restarts: int = IK_RESTARTS):
        """Joint angles putting the TCP at ``pos`` (and ``rot``, 3×3, if given) clear of
        every obstacle but ``self.allowed``, or None (:meth:`robot.ik.IK.solve`). The first
        attempt starts from ``q_start`` (default: the current joints)."""
        self.ik.sync(self.data)
        return self.ik.solve(pos, rot, self.q if q_start is None else q_start, restarts,
                             self.allowed)

    def _contacts_at(self, q, carried: "Carried | None" = None,
                     fingers: float | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(geom pairs, penetrating?) of the contacts at joint angles ``q`` (scratch state),
        with the ``carried`` object moved along with the TCP and the finger joints at
        ``fingers`` (rad; None: as they are)."""
        d = self._scratch
        d.qpos[:] = self.data.qpos
        d.qpos[self.qadr] = q
        if fingers is not None:
            d.qpos[self.finger_qadr] = fingers
        if carried is not None:
            mujoco.mj_kinematics(self.model, d)
            carried.place(d, d.site_xpos[self.tcp], d.site_xmat[self.tcp].reshape(3, 3))
        mujoco.mj_fwdPosition(self.model, d)
        return pairs(d), np.asarray(d.contact.dist)[: d.ncon] <= 0

    def carried(self, body: int) -> "Carried":
        """The free body ``body`` (held in the hand) as it sits against the TCP now."""
        return Carried.of(self.model, self.data, body, *self.tcp_pose())

    def collisions(self, q, ignore=()) -> set[int]:
        """Non-robot geoms the arm would touch at joint angles ``q`` (scratch state), other
        than those in ``ignore`` (a held object, which moves with the hand)."""
        return self._collisions_in(*self._contacts_at(q), ignore)

    def _collisions_in(self, g, hit, ignore) -> set[int]:
        if not len(g):
            return set()
        robot = self.is_robot[g]
        mixed = hit & (robot[:, 0] ^ robot[:, 1])
        others = np.where(robot[mixed, 0], g[mixed, 1], g[mixed, 0])
        return {int(o) for o in others if int(o) not in ignore}

    def nearest(self, q_from, q_to) -> np.ndarray:
        """``q_to`` with each endless joint the short way round from ``q_from``."""
        q_from = np.asarray(q_from, float)
        delta = np.asarray(q_to, float) - q_from
        return q_from + np.where(self.limited, delta, [wrap(a) for a in delta])

    def folds_onto_itself(self, q) -> bool:
        """Whether at joint angles ``q`` the forearm, wrist or hand touch the upper arm, the
        shoulder or the base (the pairs the IK keeps apart,
        :func:`robot.ik.self_collision_groups`)."""
        return self._folded_in(self._contacts_at(q)[0])

    def _folded_in(self, g) -> bool:
        return bool(np.any(self._folded[g[:, 0], g[:, 1]])) if len(g) else False

    def joint_path_clear(self, q_from, q_to, ignore=(), step: float = 0.05,
                         carried: "Carried | None" = None,
                         fingers: float | None = None) -> bool:
        """Whether the straight joint path :meth:`move_joints` takes from ``q_from`` to
        ``q_to`` (the short way round the endless joints) keeps the arm off itself and off
        every world geom but ``ignore``, sampled every ``step`` rad of the largest joint;
        with ``carried``, the held object moved along keeps off them too."""
        q_from = np.asarray(q_from, float)
        delta = self.nearest(q_from, q_to) - q_from
        n = max(1, int(math.ceil(np.max(np.abs(delta)) / step)))
        for k in range(1, n + 1):
            g, hit = self._contacts_at(q_from + delta * k / n, carried, fingers)
            if self._folded_in(g) or self._collisions_in(g, hit, ignore) or \
                    (carried is not None and carried.hits(g, hit, self.is_robot, ignore)):
                return False
        return True

    def move_joints_clear(self, q_target, ignore=(), speed_scale: float = 1.0,
                          carried: "Carried | None" = None,
                          tolerance: float | None = None) -> Motion:
        """:meth:`move_joints` to ``q_target``, by way of the home pose when the straight
        joint path would touch the world (other than ``ignore``) or fold the arm and both
        legs by home are clear; straight otherwise. ``carried``: the held object is checked
        along the paths too (:meth:`joint_path_clear`), and a path that turns the hand more
        than ``CARRIED_TURN`` goes at ``CARRIED_TURN_SPEED`` at most; ``tolerance`` as for
        :meth:`move_joints`."""
        q_now = self.q
        points = self.clear_route(q_target, ignore, carried) or \
            [q_now, self.nearest(q_now, q_target)]
        if carried is not None and self._turn_along(points) > CARRIED_TURN:
            speed_scale = min(speed_scale, CARRIED_TURN_SPEED)
        return self.follow(points, None, tolerance, speed_scale)

    def clear_route(self, q_target, ignore=(), carried: "Carried | None" = None,
                    fingers: float | None = None) -> list | None:
        """The joint way-points from here to ``q_target`` that keep off the world (other
        than ``ignore``) and off the arm itself — the straight joint path, else by way of
        the home pose — or None when neither is clear (:meth:`joint_path_clear`;
        ``fingers``: the finger joints the move will be made with, rad)."""
        q_now = self.q
        home = self.nearest(q_now, W.HOME_QPOS)
        clear = functools.partial(self.joint_path_clear, ignore=ignore, carried=carried,
                                  fingers=fingers)
        if clear(q_now, q_target):
            return [q_now, self.nearest(q_now, q_target)]
        if clear(q_now, home) and clear(home, q_target):
            return [q_now, home, self.nearest(home, q_target)]
        return None

    def _turn_along(self, points) -> float:
        """The largest rotation (rad) of the TCP from the first of ``points`` to any other."""
        rots = [self.tcp_at(q)[1] for q in points]
        return max(rotation_angle(rots[0].T @ r) for r in rots[1:])

    def collides(self, q, ignore=()) -> bool:
        return bool(self.collisions(q, ignore))

    def reachable(self, pos, rot=None) -> bool:
        return self.solve_ik(pos, rot) is not None

    # --- timed joint paths -----------------------------------------------------------------
    def move_joints(self, q_target, guard: Callable[[], bool] | None = None,
                    speed_scale: float = 1.0, tolerance: float | None = None) -> Motion:
        """Straight joint path to ``q_target``, ruckig-timed, then settle.

        Unlimited joints take the short way round (wrap-around), limited ones go straight.
        ``guard`` is polled every step; when it returns True the arm stops where it is.
        ``tolerance`` (rad) accepts a residual joint error after settling (default: only
        SETTLE_TOL), for moves that do not need millimetres.
        """
        q_now = self.q
        return self.follow([q_now, self.nearest(q_now, q_target)], guard, tolerance,
                           speed_scale)

    def follow(self, points, guard=None, tolerance: float | None = None,
               speed_scale: float = 1.0, tcp_speed: float | None = None,
               tcp_length: float | None = None, settle: bool = True) -> Motion:
        """Follow the joint path through ``points``, stepping physics, then settle on the
        last point.

        The path is timed by ruckig (:class:`robot.trajectory.PathTiming`) under the joint
        limits, their speeds scaled by ``speed_scale``, and on a Cartesian line the TCP
        speed ``tcp_speed`` over its length ``tcp_length``; ``settle=False`` ends with the
        trajectory (a servo loop that measures and corrects next). The set-point leads the reference
        by the actuators' own damping and the joints' inertia: their damping acts on the
        absolute joint velocity and the armature (the rotor's inertia behind the gear)
        dominates the link's, so ``ctrl = q_ref + (kv/kp)·q̇_ref + (I_a/kp)·q̈_ref`` turns the
        position servo into a PD on the tracking error with the reference's acceleration fed
        forward, and the arm does not lag the reference.
        """
        dt = self.model.opt.timestep
        timing = T.PathTiming(points, self.limits.scaled(speed_scale), tcp_length, tcp_speed)
        t = 0.0
        while t < timing.duration:
            t += dt
            q_ref, qd_ref, qdd_ref = timing.sample(t)
            self.data.ctrl[self.act] = (q_ref + self._lead * qd_ref + self._lead_acc * qdd_ref
                                        + self._friction * np.tanh(qd_ref / FRICTION_BAND))
            self.step()
            if guard is not None and guard():
                self.hold()
                return Motion(True, "stopped on contact", stopped_by_guard=True)
        if not settle:
            self.data.ctrl[self.act] = timing.goal
            return Motion(True)
        return self._settle(timing.goal, guard, tolerance,
                            np.sign(timing.goal - timing.start) * self._friction)

    def _settle(self, goal, guard, tolerance, correction) -> Motion:
        """Settle on ``goal`` with an integral correction of the set-point, starting from
        ``correction`` (the friction offset of the way the joints arrived): dry friction
        and a held load leave a steady-state error of a position servo (~0.005 rad, half a
        centimetre at the hand) that only an integrator removes."""
        dt = self.model.opt.timestep
        correction = np.array(correction, float)
        self.data.ctrl[self.act] = goal
        waited = 0.0
        while waited < SETTLE_TIME:
            err = goal - self.q
            if np.max(np.abs(err)) < SETTLE_TOL:
                return Motion(True)
            # Integrate only once the arm is nearly still and near (no wind-up in overshoot).
            still = np.abs(self.data.qvel[self.vadr]) < 0.05
            near = np.abs(err) < 0.03
            correction = np.clip(correction + INTEGRAL_GAIN * err * (still & near), -0.1, 0.1)
            self.data.ctrl[self.act] = goal + correction
            self.step(5)
            waited += 5 * dt
            if guard is not None and guard():
                self.hold()
                return Motion(True, "stopped on contact", stopped_by_guard=True)
        err = float(np.max(np.abs(self.q - goal)))
        if tolerance is not None and err < tolerance:
            return Motion(True, f"settled within {err:.3f} rad")
        return Motion(False, f"arm did not settle (joint error {err:.3f} rad)")

    def sweep(self, qs, scale: float = 1.0, settle: bool = True) -> Motion:
        """Follow joint way-points ``qs`` from here in one motion (no stop at each), at the
        joint speed limits times ``scale``."""
        return self.follow([self.q] + [np.asarray(q, float) for q in qs], speed_scale=scale,
                           settle=settle)

    def hold(self) -> None:
        """Freeze the set-points at the current joint angles."""
        self.data.ctrl[self.act] = self.q

    # --- Cartesian moves -------------------------------------------------------------------
    def plan_line(self, pos, rot=None, start_q=None):
        """IK way-points of a straight TCP line from here to ``pos``; None if unreachable."""
        start_q = self.q if start_q is None else np.asarray(start_q, float)
        p0 = self.tcp_at(start_q)[0]
        pos = np.asarray(pos, float)
        n = max(1, int(math.ceil(np.linalg.norm(pos - p0) / WAYPOINT_SPACING)))
        qs, q = [start_q], start_q
        for i in range(1, n + 1):
            q = self.solve_ik(p0 + (pos - p0) * i / n, rot, q_start=q, restarts=0)
            if q is None or np.max(np.abs(q - qs[-1])) > 0.5:   # a branch jump is no line
                return None
            qs.append(q)
        return qs

    def line_speeds(self, points, tcp_length: float, speed: float, fractions) -> np.ndarray:
        """The TCP's speed (m/s) at each of ``fractions`` of a straight line planned as
        ``points`` (from :meth:`plan_line`, ``tcp_length`` long) and followed at up to
        ``speed``: what :meth:`move_line` will reach there, read before moving. The n
        way-points are evenly spaced along the line, so on the joint segment k that holds
        a point the TCP moves L/n while the path moves |Δq_k|: its speed is
        ṡ · (L/n) / |Δq_k| (near the base a centimetre of the line takes more joint travel
        than the line's average)."""
        qs = np.asarray(points, float)
        steps = np.linalg.norm(np.diff(qs, axis=0), axis=1)
        fractions = np.atleast_1d(np.asarray(fractions, float))
        if not len(steps) or steps.sum() <= 0.0:
            return np.zeros(len(fractions))
        timing = T.PathTiming(qs, self.limits, tcp_length, min(speed, LINEAR_SPEED))
        cum = np.concatenate([[0.0], np.cumsum(steps)])
        n, out = len(steps), []
        for fraction in fractions:
            k = min(max(int(fraction * n), 0), n - 1)
            s = float(cum[k] + (fraction * n - k) * steps[k])
            out.append(timing.speed_at(s) * (tcp_length / n) / max(float(steps[k]), 1e-12))
        return np.array(out)

    def move_line(self, pos, rot=None, speed: float = LINEAR_SPEED,
                  guard: Callable[[], bool] | None = None, what: str = "target",
                  tolerance: float | None = None, path=None) -> Motion:
        """Straight TCP line to ``pos`` at up to ``speed`` m/s; planned end to end before the
        arm moves, or along ``path``, its joint way-points planned before (followed from
        here: the first way-point is the arm's joints now)."""
        qs = self.plan_line(pos, rot) if path is None else [self.q] + list(path[1:])
        if qs is None:
            return Motion(False, f"{what} unreachable in a straight line: "
                                 f"({pos[0]:.3f}, {pos[1]:.3f}, {pos[2]:.3f})", unplanned=True)
        length = float(np.linalg.norm(np.asarray(pos) - self.tcp_pose()[0]))
        return self.follow(qs, guard, tolerance, tcp_speed=min(speed, LINEAR_SPEED),
                           tcp_length=max(length, 1e-6))

    def move_to(self, pos, rot=None, guard=None, what: str = "target") -> Motion:
        """Free (joint-space) move to a TCP pose; reachability checked first."""
        q = self.solve_ik(pos, rot)
        if q is None:
            return Motion(False, f"{what} unreachable: ({pos[0]:.3f}, {pos[1]:.3f}, {pos[2]:.3f})")
        return self.move_joints(q, guard)

    # --- fingers ---------------------------------------------------------------------------
    @property
    def fingers(self) -> np.ndarray:
        return self.data.qpos[self.finger_qadr].copy()

    def open_hand(self, seconds: float = 0.6) -> None:
        self.data.ctrl[self.finger_act] = W.FINGER_OPEN
        self.wait(seconds)

    def close_hand(self, timeout: float = 1.5) -> np.ndarray:
        """Close the fingers until they stop (blocked by an object or fully closed).

        The set-point goes to fully closed and the force limit caps the squeeze; "stopped"
        is every finger slower than 0.05 rad/s for 0.1 s.
        """
        self.data.ctrl[self.finger_act] = W.FINGER_CLOSED
        dt = self.model.opt.timestep
        still, waited = 0.0, 0.0
        self.wait(0.1)
        while waited < timeout and still < 0.1:
            self.step(5)
            waited += 5 * dt
            moving = np.max(np.abs(self.data.qvel[self.finger_vadr])) > 0.05
            still = 0.0 if moving else still + 5 * dt
        return self.fingers

    # --- contacts --------------------------------------------------------------------------
    def fingers_touching(self, geoms) -> int:
        """How many of the three fingers touch any geom in ``geoms``."""
        g = pairs(self.data)
        if not len(g):
            return 0
        other = np.zeros(self.model.ngeom, bool)
        other[list(geoms)] = True
        count = 0
        for finger in self.finger_masks:
            if np.any((finger[g[:, 0]] & other[g[:, 1]]) | (finger[g[:, 1]] & other[g[:, 0]])):
                count += 1
        return count

    def touched(self) -> set[int]:
        """The non-robot geoms the robot touches now."""
        return touched_by(self.data, self.robot_geoms)

    def hand_touches(self, geoms=None) -> bool:
        """Whether any robot geom touches ``geoms`` (None: anything not the robot)."""
        g = pairs(self.data)
        if not len(g):
            return False
        robot = self.is_robot[g]
        mixed = robot[:, 0] ^ robot[:, 1]
        if geoms is None:
            return bool(np.any(mixed))
        others = np.where(robot[mixed, 0], g[mixed, 1], g[mixed, 0])
        if not len(others):
            return False
        wanted = np.zeros(self.model.ngeom, bool)
        wanted[list(geoms)] = True
        return bool(np.any(wanted[others]))

    def go_home(self) -> Motion:
        return self.move_joints(np.asarray(W.HOME_QPOS))


def top_down(axis_xy) -> np.ndarray:
    """TCP rotation for a grasp from above: fingers close across ``axis_xy`` (horizontal).

    In the Jaco hand's frame the fingers approach along −z and close along ±y (finger 1
    against fingers 2 and 3), so the TCP frame is x = the part's long axis, z = world up.
    """
    x = np.array([axis_xy[0], axis_xy[1], 0.0], float)
    x /= np.linalg.norm(x)
    z = np.array([0.0, 0.0, 1.0])
    return np.column_stack([x, np.cross(z, x), z])
