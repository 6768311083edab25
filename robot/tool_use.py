"""The tool-use actions: pourWith, cutWith, poundWith, brushWith, scoopWith, insertInTo.

Each acts with the object the hand already holds (the sequence's ``grasp`` step before it,
:meth:`robot.primitives.Primitives.grasp`), fails with a reason when the hand holds nothing
or something else, checks every pose for reachability before the arm moves, and judges its
success from the simulation state only (SPEC §10):

* ``pourWith`` — the held container tilts past ``POUR_ANGLE`` with its mouth over the
  target's containing part, and ≥ ``POUR_FRACTION`` of its drops (:mod:`robot.liquid`) end
  inside the target's cavity; without drops, the tilt over the mouth is all that is checked
  and the reason says so;
* ``cutWith`` — the cutting part touches the target's surface and strokes
  ≥ ``CUT_STROKE`` along it while touching (the longest stroke in continuous contact);
* ``poundWith`` — the pounding part hits the target at a closing speed
  ≥ ``IMPACT_SPEED`` (the part's velocity along the contact normal at first touch), on
  every one of ``BLOWS`` blows;
* ``brushWith`` — the brushing part is in contact with the target over ≥ ``BRUSH_STROKES``
  strokes, each sweeping ≥ ``BRUSH_LENGTH`` while touching;
* ``scoopWith`` — the scooping part goes below the target container's rim, inside its
  cavity, moves ≥ ``SCOOP_PASS`` through it, and comes out with ≥ 1 drop when the container
  had drops (on a surface with no cavity: it slides ≥ ``SCOOP_PASS`` along it touching);
* ``insertInTo`` — the lowest point of the held object (its tip) ends inside the target's
  cavity, ≥ ``INSERT_DEPTH`` below the rim.

Geometry of the move, common to all: while held, object and hand move rigidly together,
so a wanted pose of a point ``r`` of the object (the mouth, the blade's middle) and a
rotation ``R`` about the TCP give the TCP's pose: with ``p₀, R₀`` the TCP now and ``w₀`` the
point now, ``R' = R·R₀`` and ``p' = w* − R·(w₀ − p₀)``.
"""
from __future__ import annotations

import math

import mujoco
import numpy as np

from intent.errors import RobotError
from robot import control as C
from robot import liquid as L
from robot import parts as P
from robot import world as W
from robot.primitives import Primitives, Result

POUR_ANGLE = math.radians(95)     # past horizontal: a narrow-necked bottle empties
# The tilts the pour goes to, deepest first (the Jaco's wrist does not reach every one at
# every place on the table).
POUR_TILTS = tuple(math.radians(a) for a in (120, 110, 102))
POUR_FRACTION = 0.6
POUR_HEIGHT = 0.09                # m from the mouth down to the target's rim
POUR_HOLD = 4.0                   # s at most at full tilt, until the drops have run out
CUT_STROKE = 0.05                 # m
CUT_LENGTH = 0.08                 # m commanded stroke
CUT_TILT = math.radians(8)        # blade end down: the edge, not the handle, meets the surface
CUT_PRESS = 0.004                 # m commanded below first touch
IMPACT_SPEED = 0.15               # m/s: a tap, not a placement (a set-down closes < 0.05 m/s)
BLOWS = 2
POUND_RAISE = 0.10                # m above the surface a blow starts
POUND_SPEED = 0.35                # m/s commanded
BRUSH_STROKES = 2
BRUSH_LENGTH = 0.03               # m in contact per stroke
BRUSH_SWEEP = 0.06                # m commanded per stroke
SCOOP_PASS = 0.03                 # m
SCOOP_TILT = math.radians(25)     # scoop's front down: the handle clears the rim
INSERT_DEPTH = 0.01               # m below the rim
CONTACT_STEP = 0.003              # m: guarded approach overshoot per call


def _rot(axis, angle) -> np.ndarray:
    """Rotation matrix about a unit ``axis`` by ``angle`` (Rodrigues)."""
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k


class ToolUse:
    """The tool-use actions of one arm, on top of its :class:`Primitives`.

    ``liquids`` maps a container to its :class:`robot.liquid.Liquid` (from
    :func:`robot.liquid.build_world`); a pour from a container without drops checks the
    motion only.
    """

    ACTIONS = {"pourWith": "pour_with", "cutWith": "cut_with", "poundWith": "pound_with",
               "brushWith": "brush_with", "scoopWith": "scoop_with",
               "insertInTo": "insert_in_to"}

    def __init__(self, primitives: Primitives, liquids: dict[str, L.Liquid] | None = None):
        self.prim = primitives
        self.arm = primitives.arm
        self.world = primitives.world
        self.model, self.data = primitives.model, primitives.data
        self.liquids = dict(liquids or {})

    # --- dispatch --------------------------------------------------------------------------
    def run(self, action: str, obj: str, part: str | None, target) -> Result:
        """One step ``action part(obj) → target``; ``target`` (object, part), ``None`` or
        ``("default", None)`` (the robot's own free place on the table)."""
        if action not in self.ACTIONS:
            raise RobotError(f"{action}: not a tool-use action ({', '.join(self.ACTIONS)})")
        if target is not None and target[0] == "default":
            target = None
        return getattr(self, self.ACTIONS[action])(obj, part, target)

    # --- helpers ---------------------------------------------------------------------------
    def _not_held(self, action: str, label: str, obj: str) -> Result | None:
        held = self.prim.held
        if held is None:
            return Result(action, False, f"{label}: {obj} is not in the hand (grasp it first)")
        if held[0] != obj:
            return Result(action, False, f"{label}: the hand holds {held[0]}, not {obj}")
        if self.arm.fingers_touching(self.world.part_geoms(*held)) < 2:
            return Result(action, False, f"{label}: {obj} slipped out of the hand")
        return None

    def _points(self, geoms) -> np.ndarray:
        return P.points_of(self.model, self.data, geoms)

    def _object_geoms(self, obj: str) -> tuple[int, ...]:
        return self.prim._body_geoms(obj)

    def _target_geoms(self, target) -> tuple[int, ...]:
        if target is None:
            return (self.prim._table_geom,)
        return self.world.part_geoms(*target)

    def _target_name(self, target) -> str:
        return "the table" if target is None else f"{target[1]}({target[0]})"

    def _touching(self, a, b) -> bool:
        return self.prim._touching(a, b)

    def _tcp_for(self, point_now, point_goal, rotation) -> tuple[np.ndarray, np.ndarray]:
        """TCP pose that puts a held point now at ``point_now`` at ``point_goal`` after the
        held object turns by ``rotation`` about the TCP (see the module's docstring)."""
        p0, r0 = self.arm.tcp_pose()
        rel = np.asarray(point_now, float) - p0
        return np.asarray(point_goal, float) - rotation @ rel, rotation @ r0

    def _plan_joints(self, poses, label: str):
        """IK for a chain of TCP poses, each started from the previous solution (a smooth
        path); the first unreachable pose as a reason string, else the joint list."""
        qs, q = [], self.arm.q
        for name, pos, rot in poses:
            nxt = self.arm.solve_ik(pos, rot, q_start=q, restarts=0)
            if nxt is None or np.max(np.abs(nxt - q)) > 1.2:
                nxt = self.arm.solve_ik(pos, rot, q_start=q)
            if nxt is None:
                return (f"{label}: {name} unreachable at "
                        f"({pos[0]:.3f}, {pos[1]:.3f}, {pos[2]:.3f})")
            qs.append(nxt)
            q = nxt
        return qs

    def _sweep(self, qs, scale: float = 1.0):
        """Follow joint way-points ``qs`` in one motion (no stop at each), each leg timed by
        the joint speed limits (:meth:`robot.control.Arm._follow` does the timing)."""
        qs = [self.arm.q] + [np.asarray(q, float) for q in qs]
        times = [0.0]
        speed = np.asarray(C.JOINT_SPEED) * scale
        for a, b in zip(qs[:-1], qs[1:]):
            times.append(times[-1] + max(float(np.max(np.abs(b - a) / speed)), 1e-3))
        return self.arm._follow(qs, times, None)

    def _surface_spot(self, obj: str, target) -> np.ndarray | None:
        """A free point on the target's top (the table's free place when ``target`` is None)."""
        return self.prim._free_spot(obj, target)

    def _lift_away(self, height: float = 0.08) -> None:
        pos, rot = self.arm.tcp_pose()
        self.arm.move_line(pos + [0, 0, height], rot, speed=0.08, what="lift away")

    def _velocity(self, body: int) -> np.ndarray:
        """Linear velocity of a body's frame in the world (6-vector's last three)."""
        vel = np.zeros(6)
        mujoco.mj_objectVelocity(self.model, self.data, mujoco.mjtObj.mjOBJ_BODY, body, vel, 0)
        return vel[3:]

    def _round(self, obj: str) -> bool:
        """Whether the object looks the same turned about its vertical axis (a bottle):
        its geoms' centres all lie on the body's z axis."""
        body = self.world.object_body(obj)
        rot = self.data.xmat[body].reshape(3, 3)
        for g in self._object_geoms(obj):
            local = rot.T @ (self.data.geom_xpos[g] - self.data.xpos[body])
            if math.hypot(local[0], local[1]) > 2e-3:
                return False
        return True

    # --- pourWith --------------------------------------------------------------------------
    def pour_with(self, obj: str, part: str | None, target) -> Result:
        """Pour from the held container ``obj`` into ``target`` = (object, containingPart)."""
        label = f"pourWith {part or 'containingPart'}({obj}) → {self._target_name(target)}"
        failed = self._not_held("pourWith", label, obj)
        if failed:
            return failed
        if target is None:
            return Result("pourWith", False, f"{label}: nothing to pour into (no target "
                                             f"container: the task needs a second object)")
        tobj, tpart = target
        try:
            t_cav = L.container_cavity(self.world, tobj)
            s_cav = L.container_cavity(self.world, obj)
        except RobotError as exc:
            return Result("pourWith", False, f"{label}: {exc}")
        t_body = self.world.object_body(tobj)
        t_pos = self.data.xpos[t_body].copy()
        t_rot = self.data.xmat[t_body].reshape(3, 3)
        rim_z = float((t_pos + t_rot @ [0, 0, t_cav.rim])[2])
        goal = np.array([t_pos[0], t_pos[1], rim_z + POUR_HEIGHT])
        s_body = self.world.object_body(obj)
        s_pos = self.data.xpos[s_body].copy()
        s_rot = self.data.xmat[s_body].reshape(3, 3).copy()
        mouth = s_pos + s_rot @ [0, 0, s_cav.rim]
        liquid = self.liquids.get(obj)
        before = liquid.inside(self.world, tobj) if liquid else 0
        # Pour heading d: the mouth tips towards d by a turn about the hand's x axis — the
        # line of fingers 2 and 3, so the grip resists the turn with a couple rather than
        # with the torsional friction of contacts turning about their own normals. A round
        # container may first turn about the vertical through the TCP (yaw ψ) to face any
        # heading: R(ψ, θ) = Rot(z × d, θ)·Rot(z, ψ), d = Rot(z, ψ)·(hand y). The Jaco
        # reaches large tilts best with the mouth tipping back towards its base, so the
        # headings are tried in that order.
        hand_y = self.arm.tcp_pose()[1][:, 1].copy()
        hand_y[2] = 0.0
        hand_y /= np.linalg.norm(hand_y)
        toward_base = -goal[:2] / np.linalg.norm(goal[:2])
        yaws = [k * math.pi / 4 for k in range(8)]
        if not self._round(obj):
            yaws = [0.0, math.pi]
        yaws.sort(key=lambda y: -float((_rot([0, 0, 1], y) @ hand_y)[:2] @ toward_base))
        reason, chosen = None, None
        height_of = float(mouth[2] - s_pos[2])     # mouth above the object's base
        attempts = [(top, yaw) for top in POUR_TILTS for yaw in yaws]
        for top, yaw in attempts:
            turn = _rot([0, 0, 1.0], yaw)
            d = turn @ hand_y
            axis = np.cross([0.0, 0.0, 1.0], d)
            # Start beside the target, upright, high enough that the container's base
            # clears the rim, mouth set back by the two containers' radii.
            back = t_cav.radius + s_cav.radius + 0.05
            start_mouth = goal - back * d + [0, 0, max(0.0, height_of + 0.02 - POUR_HEIGHT)]
            poses = [("above the target", *self._tcp_for(mouth, start_mouth, turn))]
            angles = np.linspace(0, top, 10)[1:]
            for ang in angles:
                frac = min(1.0, ang / math.radians(80))
                m_goal = start_mouth + frac * (goal - start_mouth)
                poses.append((f"tilt {math.degrees(ang):.0f} deg",
                              *self._tcp_for(mouth, m_goal, _rot(axis, ang) @ turn)))
            plan = self._plan_joints(poses, label)
            if isinstance(plan, str):
                reason = reason or plan
                continue
            chosen = (d, axis, plan)
            break
        if chosen is None:
            return Result("pourWith", False, reason)
        d, axis, plan = chosen
        mouth_local = s_rot.T @ (mouth - s_pos)
        max_tilt = [0.0]
        over = [False]
        t_axis_xy = t_pos[:2]

        def watch():
            r = self.data.xmat[s_body].reshape(3, 3)
            tilt = math.acos(float(np.clip(r[2, 2], -1, 1)))
            if tilt > max_tilt[0]:
                max_tilt[0] = tilt
            if tilt >= POUR_ANGLE:
                m = self.data.xpos[s_body] + r @ mouth_local
                if np.hypot(*(m[:2] - t_axis_xy)) < t_cav.radius:
                    over[0] = True
        self.arm.step_hooks.append(watch)
        try:
            motion = self.arm.move_joints(plan[0])
            if motion.ok:
                # One continuous tilt: a friction grip creeps under a held load, so the
                # turn does not stop at every way-point.
                motion = self._sweep(plan)
            waited = 0.0
            while waited < POUR_HOLD and liquid is not None and liquid.inside(self.world, obj):
                self.arm.wait(0.1)
                waited += 0.1
            self.arm.wait(0.5 if liquid is not None else POUR_HOLD)
            self._sweep(plan[::-1][:len(plan) // 2 + 1])
        finally:
            self.arm.step_hooks.remove(watch)
        self.arm.wait(0.5)
        held = self.arm.fingers_touching(self.world.part_geoms(*self.prim.held)) >= 2
        details = {"max_tilt_deg": math.degrees(max_tilt[0]), "mouth_over_target": over[0]}
        what = (f"tilted {math.degrees(max_tilt[0]):.0f} deg (pouring angle "
                f"{math.degrees(POUR_ANGLE):.0f}), mouth {'over' if over[0] else 'not over'} "
                f"{tpart}({tobj})")
        if not held:
            self.prim.held = None
            return Result("pourWith", False, f"{label}: {obj} slipped out of the hand; {what}",
                          details)
        ok = max_tilt[0] >= POUR_ANGLE and over[0]
        if liquid is not None:
            n = len(liquid.bodies)
            landed = liquid.inside(self.world, tobj) - before
            details.update(drops=n, landed=landed)
            ok = ok and landed >= POUR_FRACTION * n
            what += f", {landed} of {n} drops in {tobj}"
        else:
            what += " (no liquid simulated: motion checked only)"
        if not motion.ok:
            ok = False
            what += f"; {motion.reason}"
        return Result("pourWith", ok, f"{label}: {what}", details)
