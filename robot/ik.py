"""Inverse kinematics of the Jaco with mink: differential IK as a quadratic program.

mink (Zakka et al., https://github.com/kevinzakka/mink) solves, at each iteration, for a
joint step ``Δq`` that best reduces the TCP's pose error under linear constraints:

    min ½‖J Δq − e‖²_W + ½ λ‖Δq‖²
    s.t. joint limits (the MJCF's ranges), |Δq_j| ≤ v_j·dt (the datasheet's speeds),
         ḋ_ab ≥ −γ (d_ab − d_min)/dt for every arm/hand geom a and obstacle geom b
         within the detection distance, and for the upper arm against the forearm and
         hand, fingers frozen,

with ``e`` the TCP's SE(3) error (orientation weighted by ``ROT_WEIGHT`` metres per radian)
and ``d_ab`` the distance between two geoms (``mj_geomDistance``). Iterating it from a start
configuration converges on a pose solution that keeps the arm and hand at least ``d_min``
from every obstacle — every object but those the primitive may touch (the one it grasps,
pushes or presses, what the hand holds, the surface it sets down on) — and from the table.
A target that does not converge from the current joints is tried from seeded random
configurations inside the limits; of the restarts that converge (up to three) the one
nearest the current joints is kept, so the arm does not swing into a far branch.

The QP runs on the world's kinematic model (:meth:`robot.world.World.kinematic_model`):
the arm and hand with the objects as mocap obstacles moved to where the live objects are
before each solve, so solving never disturbs the simulation.
"""
from __future__ import annotations

import math

import mink
import mujoco
import numpy as np

from robot import world as W

POS_TOL = 0.004            # m: position tolerance of a solution
ROT_TOL = 0.03             # rad: orientation tolerance of a solution
ROT_WEIGHT = 0.3           # m per rad: orientation error weighted like a 30 cm lever
IK_ITERS = 60              # QP iterations per attempt
IK_RESTARTS = 12           # seeded random restarts when the first attempt fails
IK_DT = 0.4                # s per iteration: the datasheet speeds cap a step at 0.25–0.34 rad
DAMPING = 1e-3             # Levenberg–Marquardt damping of the QP
MIN_DISTANCE = 0.002       # m kept between the arm/hand and every obstacle
DETECTION = 0.03           # m: obstacle pairs closer than this enter the QP
SOLVER = "daqp"
# Self-collision: the arm's bodies up to the upper arm (names end so) against those past the
# elbow's own link (the bodies next to the elbow joint touch by design)
SELF_UPPER = ("b_base", "b_1", "b_2")
SELF_ELBOW = ("b_3",)
STALL_ITERS = 10           # iterations between checks that an attempt still converges
STALL_RATIO = 0.7          # it must cut its weighted error to this share in that time


def self_collision_groups(model, robot_geoms) -> tuple[list[int], list[int]]:
    """(upper, fore): the arm's geoms up to the upper arm (bodies named ``SELF_UPPER``) and
    those past the elbow's own link, the two sides of the arm that must not meet."""
    body = {g: model.body(model.geom_bodyid[g]).name for g in robot_geoms}
    upper = [g for g, b in body.items() if b.endswith(SELF_UPPER)]
    fore = [g for g, b in body.items() if not b.endswith(SELF_UPPER + SELF_ELBOW)]
    return upper, fore


class IK:
    """Collision-aware IK for one arm in one world (see the module's docstring)."""

    def __init__(self, world: W.World, arm_joints, joint_speed, rng: np.random.Generator):
        self.world = world
        self.model = world.kinematic_model()
        m = self.model
        self.rng = rng
        self.config = mink.Configuration(m)
        self.qadr = np.array([m.jnt_qposadr[m.joint(n).id] for n in arm_joints])
        jids = [m.joint(n).id for n in arm_joints]
        self.limited = np.array([bool(m.jnt_limited[j]) for j in jids])
        self.lower = np.where(self.limited, [m.jnt_range[j][0] for j in jids], -math.pi)
        self.upper = np.where(self.limited, [m.jnt_range[j][1] for j in jids], math.pi)
        self.finger_qadr = np.array([m.jnt_qposadr[m.joint(n).id] for n in W.FINGER_JOINTS])
        self.finger_range = np.array([m.jnt_range[m.joint(n).id] for n in W.FINGER_JOINTS])
        live = world.model
        self.live_fingers = np.array([live.jnt_qposadr[live.joint(n).id]
                                      for n in W.FINGER_JOINTS])
        self._fingers = self.finger_range[:, 0].copy()
        finger_dofs = [int(m.jnt_dofadr[m.joint(n).id]) for n in W.FINGER_JOINTS]
        self.frozen = [mink.DofFreezingTask(m, dof_indices=finger_dofs)]
        self.task = mink.FrameTask(W.TCP_SITE, "site", position_cost=1.0,
                                   orientation_cost=ROT_WEIGHT, lm_damping=1e-3)
        self.limits = [mink.ConfigurationLimit(m),
                       mink.VelocityLimit(m, dict(zip(arm_joints, joint_speed)))]
        self.tcp = m.site(W.TCP_SITE).id
        names = {m.geom(g).name: g for g in range(m.ngeom)}
        # World geom id → kinematic geom id, for the obstacles (objects and table).
        self.robot = [g for g in range(m.ngeom) if m.geom(g).name.startswith(W.ARM_PREFIX)]
        # The arm against itself: the forearm, wrist and hand folded back onto the upper arm
        # (an elbow near its stop pressed ring 4 into link 2, and the servo never settled).
        self.self_pairs = self_collision_groups(m, self.robot)
        self.obstacle_of = {}
        for g in range(live.ngeom):
            name = live.geom(g).name
            if name in names and not name.startswith(W.ARM_PREFIX) and "/" in name:
                self.obstacle_of[g] = names[name]
        # Mocap body of each movable object, with the live body it follows.
        self.follow = [(int(m.body_mocapid[m.body(name).id]), live.body(name).id)
                       for name in world.objects + tuple(
                           b for b in ("table",) if b not in world.objects)
                       if m.body_mocapid[m.body(name).id] >= 0]
        self._avoid: dict[frozenset, mink.CollisionAvoidanceLimit] = {}

    def sync(self, data: mujoco.MjData) -> None:
        """Move the obstacles to where the live objects are and the fingers as they are."""
        d = self.config.data
        for mocap, body in self.follow:
            d.mocap_pos[mocap] = data.xpos[body]
            d.mocap_quat[mocap] = data.xquat[body]
        # (clipped into their range: the live joints may sit a hair outside it)
        self._fingers = np.clip(data.qpos[self.live_fingers], self.finger_range[:, 0],
                                self.finger_range[:, 1])

    def _avoidance(self, allowed: frozenset) -> mink.CollisionAvoidanceLimit:
        limit = self._avoid.get(allowed)
        if limit is None:
            obstacles = [k for g, k in self.obstacle_of.items() if g not in allowed]
            limit = mink.CollisionAvoidanceLimit(
                self.model, [(self.robot, obstacles), self.self_pairs],
                minimum_distance_from_collisions=MIN_DISTANCE,
                collision_detection_distance=DETECTION)
            self._avoid[allowed] = limit
        return limit

    def solve(self, pos, rot, q_start, restarts: int = IK_RESTARTS,
              allowed: frozenset = frozenset()) -> np.ndarray | None:
        """Joint angles putting the TCP at ``pos`` (and ``rot``, 3×3, if given), or None.

        ``allowed``: world geom ids the arm may touch. The first attempt starts from
        ``q_start`` (consecutive way-points give continuous solutions); the restarts from
        seeded random configurations inside the limits. Each attempt is solved without the
        collision rows first (the QP is ten times cheaper) and again with them, from the
        same start, only if that solution puts the arm into an obstacle: with six joints and
        a six-dimensional pose the rows cannot trade accuracy for clearance, they steer the
        iteration onto a branch that stays clear, or there is none.
        """
        pos = np.asarray(pos, float)
        starts = [np.asarray(q_start, float)]
        for _ in range(restarts):
            starts.append(self.rng.uniform(self.lower, self.upper))
        allowed = frozenset(allowed)
        avoid = self.limits + [self._avoidance(allowed)]
        if rot is None:
            self.task.set_orientation_cost(0.0)
            target = mink.SE3.from_rotation_and_translation(mink.SO3.identity(), pos)
        else:
            self.task.set_orientation_cost(ROT_WEIGHT)
            target = mink.SE3.from_rotation_and_translation(
                mink.SO3.from_matrix(np.asarray(rot, float)), pos)
        self.task.set_target(target)

        def attempt(q0):
            q = self._attempt(q0, pos, rot, self.limits)
            if q is not None and self._clear(allowed):
                return q
            if q is None:
                return None
            q = self._attempt(q0, pos, rot, avoid)
            # The rows steer the iteration; the distance query has the last word.
            return q if q is not None and self._clear(allowed) else None
        q = attempt(starts[0])
        if q is not None:
            return q
        here = starts[0]
        found = []
        for q0 in starts[1:]:
            q = attempt(q0)
            if q is not None:
                found.append(q)
                if len(found) == 3:
                    break
        if not found:
            return None

        def distance(q):
            d = q - here
            d = np.where(self.limited, d, np.arctan2(np.sin(d), np.cos(d)))
            return float(np.sum(np.abs(d)))
        return min(found, key=distance)

    def _clear(self, allowed: frozenset) -> bool:
        """Whether the configuration just solved keeps the arm ``MIN_DISTANCE`` from every
        obstacle but ``allowed``: the collision rows' own distance query, on the pairs whose
        bounding spheres come that close."""
        pairs = self._pairs(allowed)
        if not len(pairs):
            return True
        d = self.config.data
        gap = np.linalg.norm(d.geom_xpos[pairs[:, 0]] - d.geom_xpos[pairs[:, 1]], axis=1) \
            - self.model.geom_rbound[pairs[:, 0]] - self.model.geom_rbound[pairs[:, 1]]
        fromto = np.empty(6)
        for g1, g2 in pairs[gap < MIN_DISTANCE]:
            if mujoco.mj_geomDistance(self.model, d, int(g1), int(g2), MIN_DISTANCE,
                                      fromto) < MIN_DISTANCE:
                return False
        return True

    def _pairs(self, allowed: frozenset) -> np.ndarray:
        return np.asarray(self._avoidance(allowed).geom_id_pairs, int).reshape(-1, 2)

    def _attempt(self, q0, pos, rot, limits) -> np.ndarray | None:
        qpos = self.config.data.qpos.copy()
        qpos[self.finger_qadr] = self._fingers
        qpos[self.qadr] = np.where(self.limited, np.clip(q0, self.lower, self.upper), q0)
        self.config.update(qpos)
        d = self.config.data
        checkpoint = np.inf
        for i in range(IK_ITERS):
            error = self._error(d, pos, rot)
            if error[0] < POS_TOL and error[1] < ROT_TOL:
                return self.config.q[self.qadr].copy()
            # An attempt that stalls far from the target (a pose out of reach, a local
            # minimum of the error) is given up early instead of running its iterations out.
            if i % STALL_ITERS == 0:
                weighted = error[0] + ROT_WEIGHT * error[1]
                if weighted > STALL_RATIO * checkpoint:
                    return None
                checkpoint = weighted
            try:
                v = mink.solve_ik(self.config, [self.task], IK_DT, SOLVER, damping=DAMPING,
                                  limits=limits, constraints=self.frozen)
            except mink.NoSolutionFound:
                return None
            self.config.integrate_inplace(v, IK_DT)
        error = self._error(d, pos, rot)
        return self.config.q[self.qadr].copy() if error[0] < POS_TOL and error[1] < ROT_TOL \
            else None

    def _error(self, d, pos, rot) -> tuple[float, float]:
        """(position error in m, orientation error in rad) of the TCP now."""
        pos_err = float(np.linalg.norm(pos - d.site_xpos[self.tcp]))
        if rot is None:
            return pos_err, 0.0
        return pos_err, float(np.linalg.norm(rotation_error(
            np.asarray(rot), d.site_xmat[self.tcp].reshape(3, 3))))


def rotation_error(target: np.ndarray, current: np.ndarray) -> np.ndarray:
    """Rotation vector of ``target · currentᵀ`` (world frame): axis × angle."""
    rel = target @ current.T
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, rel.flatten())
    vec = np.zeros(3)
    mujoco.mju_quat2Vel(vec, quat, 1.0)
    return vec
