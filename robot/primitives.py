"""The atomic actions the Jaco can carry out, each with a success check read from the physics.

Every primitive returns a :class:`Result` — ``success`` and a ``reason`` that names what was
checked — and never pretends: an unreachable target is reported before the arm moves, a
grasp that closes on another part of the object than the named one is released and
reported, a missing check is a failure. The checks (SPEC §10):

* ``grasp(obj, part)`` — a friction grasp (no welds, no attachment): at least two of the
  three fingers touch the named part's geoms, the object rises by ≥ 90 % of the commanded
  lift, and slips < 5 mm relative to the hand over a 1 s hold;
* ``place_on(dest)`` — the released object rests on the destination part's geoms (contact
  between them) and moves < 5 mm over 1 s; the destination ``None`` is the robot's own free
  place on the table (SPEC §4's ``default``);
* ``push(obj, part)`` — the hand's first contact with the object is on the named part; the
  object moves ≥ 80 % of the commanded distance along the push, < 3 cm sideways, and tilts
  < 10°;
* ``press(obj, part)`` — the hand touches the button part, its slide joint travels ≥ 75 %
  of its range, and it springs back to < 25 % after release;
* ``hand_over()`` — the held object reaches the hand-over pose in front of the user (within
  3 cm), still held by ≥ 2 fingers on the grasped part and turned < 10° in the hand, with the
  rest of the object (a knife's handle, when it was grasped by the blade) towards the user.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import mujoco
import numpy as np

from robot import control as C
from robot import parts as P
from robot import world as W

LIFT = 0.10                # m commanded lift of a grasp
LIFT_FRACTION = 0.9
SLIP_LIMIT = 0.005         # m over the hold
HOLD_TIME = 1.0            # s
PUSH_DISTANCE = 0.08       # m commanded push
PUSH_FRACTION = 0.8
PUSH_SIDEWAYS = 0.03       # m
PUSH_TILT = math.radians(10)
PRESS_FRACTION = 0.75
PRESS_RETURN = 0.25
REST_LIMIT = 0.005         # m an object placed may still move over 1 s
APPROACH = 0.12            # m above a target the hand comes from
FINGER_REACH_BELOW = 0.027  # m the half-closed fingertips reach below the TCP
TABLE_CLEARANCE = 0.003    # m left between fingertips and the table top
PALM_ABOVE_TCP = 0.022     # m from the TCP up to the open knuckles' underside (keep above rims)
KNUCKLE_GAP = 0.044        # m between the open knuckles' inner faces
HAND_OPENING = 0.095       # m: widest part the open fingertips go around (10.8 cm less margin)
PUSH_LANE = 0.06           # m: half-width of the strip the closed fist sweeps
PUSH_TOLERANCE = 0.03      # rad of joint error a guarded approach may start with
PUSH_GAP = 0.07            # m from the fist's axis back from the part's near face at the start
FREE_RADIUS = 0.11         # m kept free around the default place
# The hand-over pose: in front of the user (who sits at −y beside the arm's base), at chest
# height, within easy reach of their hand.
HANDOVER_POS = np.array([0.20, -0.30, 0.98])
USER_POS = np.array([-0.30, -0.45])
HANDOVER_TURN = 10.0       # deg the object may turn in the hand on the way to the user


@dataclass
class Result:
    action: str
    success: bool
    reason: str
    details: dict = field(default_factory=dict)

    def as_dict(self) -> dict:
        return {"action": self.action, "success": self.success, "reason": self.reason}


class Primitives:
    """The atomic actions of one arm in one world; remembers what the hand holds."""

    def __init__(self, arm: C.Arm):
        self.arm = arm
        self.world = arm.world
        self.model, self.data = arm.model, arm.data
        self.held: tuple[str, str] | None = None
        top = self.model.geom("table/supportingPart")
        self._table_geom = top.id

    # --- geometry helpers ------------------------------------------------------------------
    def _geometry(self, obj: str, part: str) -> P.PartGeometry:
        geoms = self.world.part_geoms(obj, part)
        rest = [g for g in self._object_geoms(obj) if g not in geoms]
        return P.part_geometry(self.model, self.data, geoms, rest)

    def _object_geoms(self, obj: str) -> tuple[int, ...]:
        if obj in self.world.parts:
            return self.world.part_geoms(obj)
        body = self.world.object_body(obj)
        return tuple(g for g in range(self.model.ngeom) if self.model.geom_bodyid[g] == body)

    def _body_geoms(self, obj: str) -> tuple[int, ...]:
        """Every geom of the object's body tree (buttons included)."""
        root = self.world.object_body(obj)
        bodies = {b for b in range(self.model.nbody) if self._under(b, root)}
        return tuple(g for g in range(self.model.ngeom) if self.model.geom_bodyid[g] in bodies)

    def _under(self, body: int, root: int) -> bool:
        while body > 0:
            if body == root:
                return True
            body = self.model.body_parentid[body]
        return False

    def _touching(self, geoms_a, geoms_b) -> bool:
        a, b = frozenset(geoms_a), frozenset(geoms_b)
        for c in self.data.contact[: self.data.ncon]:
            if (c.geom1 in a and c.geom2 in b) or (c.geom2 in a and c.geom1 in b):
                return True
        return False

    def _hand_contacts(self) -> set[int]:
        """Non-robot geoms the robot touches now."""
        robot = self.arm.robot_geoms
        out = set()
        for c in self.data.contact[: self.data.ncon]:
            if c.geom1 in robot and c.geom2 not in robot:
                out.add(int(c.geom2))
            elif c.geom2 in robot and c.geom1 not in robot:
                out.add(int(c.geom1))
        return out

    def _object_pose(self, obj: str) -> tuple[np.ndarray, np.ndarray]:
        body = self.world.object_body(obj)
        return self.data.xpos[body].copy(), self.data.xmat[body].reshape(3, 3).copy()

    def _label_names(self, geoms) -> str:
        """``part(object)`` for labelled geoms, the geom's own name for anything else."""
        names = set()
        for g in geoms:
            label = self.world.geom_label(g)
            if label is None:
                names.add(self.model.geom(g).name or f"geom {g}")
            else:
                names.add(f"{label[1]}({label[0]})" if label[1] else label[0])
        return ", ".join(sorted(names)) or "nothing"

    def _plan(self, poses, what: str, free=(0,), lines=()):
        """Reachability of every pose of a primitive before moving: the first unreachable
        one as a reason, else None. Poses whose index is in ``free`` must also be free of
        contact between the arm and the world (an IK solution through the table is none);
        each (i, j) in ``lines`` must be a feasible straight line from pose i to pose j.
        The joint solutions are kept in ``self.planned`` for the motion to use."""
        self.planned = []
        for i, (name, pos, rot) in enumerate(poses):
            q = self.arm.solve_ik(pos, rot)
            self.planned.append(q)
            if q is None:
                return (f"{what}: {name} unreachable at "
                        f"({pos[0]:.3f}, {pos[1]:.3f}, {pos[2]:.3f})")
            held = frozenset(self._body_geoms(self.held[0])) if self.held else frozenset()
            if i in free and self.arm.collides(q, held):
                return (f"{what}: {name} at ({pos[0]:.3f}, {pos[1]:.3f}, {pos[2]:.3f}) puts "
                        f"the arm into {self._label_names(self.arm.collisions(q, held))}")
        # Straight lines between poses (i → j) must be feasible from the planned start.
        for i, j in lines:
            name, pos, rot = poses[j]
            if np.linalg.norm(np.asarray(pos) - np.asarray(poses[i][1])) < 1e-6:
                continue
            if self.arm.plan_line(pos, rot, start_q=self.planned[i]) is None:
                return (f"{what}: {name} unreachable in a straight line from the "
                        f"{poses[i][0]}")
        return None

    def _yaw_choices(self, axis):
        """Both hand yaws that put the fingers across ``axis`` (the hand is symmetric enough
        that either works); the one closer to the current wrist yaw first."""
        rot_now = self.arm.tcp_pose()[1]
        choices = [C.top_down(axis), C.top_down(-np.asarray(axis))]
        choices.sort(key=lambda r: -float(np.dot(r[:, 0], rot_now[:, 0])))
        return choices

    def _retreat(self, height: float = APPROACH) -> None:
        pos, rot = self.arm.tcp_pose()
        self.arm.move_line(pos + [0, 0, height], rot, what="retreat")

    # --- grasp -----------------------------------------------------------------------------
    def grasp(self, obj: str, part: str, lift: float = LIFT) -> Result:
        name = f"grasp {part}({obj})"
        if self.held is not None:
            return Result("grasp", False, f"{name}: the hand already holds {self.held[0]}")
        geoms = self.world.part_geoms(obj, part)
        geo = self._geometry(obj, part)
        axis = geo.axis
        lo, hi = geo.span(geo.across)
        if geo.round and hi - lo > HAND_OPENING:
            # Too wide to close the hand around (a bowl): pinch the rim nearest the arm,
            # fingers closing across the wall.
            inward = -geo.centre[:2] / np.linalg.norm(geo.centre[:2])
            rim = geo.points[np.argmax((geo.points[:, :2] - geo.centre[:2]) @ inward)]
            centre = np.array([rim[0], rim[1], geo.centre[2]]) - 0.004 * np.append(inward, 0)
            axis = np.array([-inward[1], inward[0], 0.0])
        else:
            centre = geo.centre.copy()
        table_z = self.world.table_top_z
        # The open knuckles' inner faces are 0.023 m off the hand's axis: a part wider than
        # that must stay below them, so its top sets the height; a narrow one is taken at
        # its middle.
        width = geo.span(geo.across)[1] - geo.span(geo.across)[0]
        z = geo.top - PALM_ABOVE_TCP if width > KNUCKLE_GAP else min(geo.centre[2],
                                                                     geo.top - PALM_ABOVE_TCP)
        z = max(table_z + FINGER_REACH_BELOW + TABLE_CLEARANCE, z)
        # A part low over another surface (a seat, a base plate) also keeps the tips clear.
        z = max(z, geo.bottom + FINGER_REACH_BELOW - 0.01)
        if self._covered_from_above(obj, part, geo, z + PALM_ABOVE_TCP):
            # Something of the object stands over the part (a bottle's neck over its body):
            # come in from the side.
            candidates = self._side_grasps(geo)
        else:
            centre, yaws = self._grasp_placement(obj, part, geo, axis, centre, z)
            down = np.array([0.0, 0.0, -1.0])
            candidates = [(np.array([centre[0], centre[1], z]), rot, down) for rot in yaws]
        plan = None
        obj_top = float(P.points_of(self.model, self.data, self._body_geoms(obj))[:, 2].max())
        for target, rot, approach in candidates:
            pre = target - APPROACH * approach
            # A free joint-space move may sweep through the object: arrive high over the
            # pre-grasp point and go down to it in a straight line.
            via = np.array([pre[0], pre[1], max(pre[2], obj_top + 0.08)])
            poses = [("approach", via, rot), ("pre-grasp", pre, rot),
                     ("grasp pose", target, rot), ("lift", target + [0, 0, lift], rot)]
            plan = self._plan(poses, name, free=(0, 1), lines=((0, 1), (1, 2), (2, 3)))
            if plan is None:
                break
        if plan is not None:
            return Result("grasp", False, plan)

        self.arm.open_hand(0.3)
        motion = self.arm.move_joints(self.planned[0])        # the solution checked above
        if motion.ok and np.linalg.norm(via - pre) > 1e-6:
            motion = self.arm.move_line(pre, rot, speed=0.1, what="pre-grasp")
        if not motion.ok:
            return Result("grasp", False, f"{name}: {motion.reason}")
        others = set(range(self.model.ngeom)) - set(self.arm.robot_geoms)
        motion = self.arm.move_line(target, rot, speed=0.08,
                                    guard=lambda: self.arm.hand_touches(others - set(geoms)),
                                    what="grasp pose")
        if not motion.ok:
            self._retreat()
            return Result("grasp", False, f"{name}: {motion.reason}")
        supports = {self._table_geom} | ({int(g) for g in range(self.model.ngeom)
                                          if self.model.geom_bodyid[g] == 0})
        short = float(np.linalg.norm(self.arm.tcp_pose()[0] - target))
        if motion.stopped_by_guard and self._hand_contacts() <= supports and short < 0.015:
            # Fingertips brushing the table in the last centimetre: close from here.
            motion = C.Motion(True)
        if motion.stopped_by_guard:
            touched = self._hand_contacts()
            self._retreat()
            return Result("grasp", False, f"{name}: the hand hit {self._label_names(touched)} "
                                          f"on the way down")
        self.arm.close_hand()
        on_part = self.arm.fingers_touching(geoms)
        if on_part < 2:
            wrong = self._hand_contacts() - set(geoms)
            self.arm.open_hand()
            self._retreat()
            extra = f" (touching {self._label_names(wrong)} instead)" if wrong else ""
            return Result("grasp", False, f"{name}: only {on_part} finger(s) on {part}{extra}; "
                                          f"released")
        start, _ = self._object_pose(obj)
        motion = self.arm.move_line(target + [0, 0, lift], rot, speed=0.08, what="lift")
        risen = self._object_pose(obj)[0][2] - start[2]
        rel0 = self._relative_to_hand(obj)
        self.arm.wait(HOLD_TIME)
        slip = float(np.linalg.norm(self._relative_to_hand(obj) - rel0))
        on_part = self.arm.fingers_touching(geoms)
        details = {"risen": risen, "slip": slip, "fingers_on_part": on_part}
        if risen < LIFT_FRACTION * lift or slip >= SLIP_LIMIT or on_part < 2:
            reason = (f"{name}: rose {risen * 100:.1f} cm of {lift * 100:.0f} cm, slipped "
                      f"{slip * 1000:.1f} mm, {on_part} finger(s) on the part")
            self._release_and_retreat()
            return Result("grasp", False, reason, details)
        self.held = (obj, part)
        return Result("grasp", True, f"{name}: {on_part} fingers on {part}, rose "
                                     f"{risen * 100:.1f} cm, slipped {slip * 1000:.1f} mm in "
                                     f"{HOLD_TIME:.0f} s", details)

    def _covered_from_above(self, obj, part, geo: P.PartGeometry, palm_z: float) -> bool:
        """Whether other geoms of the object stand over the part — inside its footprint seen
        from above and higher than the open knuckles of a top-down grasp (``palm_z``): the
        hand would land on them (a bottle's neck; a remote's low buttons are no obstacle)."""
        geoms = set(self.world.part_geoms(obj, part))
        rest = [g for g in self._body_geoms(obj) if g not in geoms]
        if not rest:
            return False
        pts = P.points_of(self.model, self.data, rest)
        lo, hi = geo.span(geo.across)
        near = np.linalg.norm(pts[:, :2] - geo.centre[:2], axis=1) < 0.5 * (hi - lo)
        return bool(np.any(near & (pts[:, 2] > palm_z)))

    def _side_grasps(self, geo: P.PartGeometry):
        """Candidate (TCP target, hand rotation, approach direction) of a grasp from the side.

        The hand approaches along a unit vector a, horizontal heading h tilted down by t;
        fingers close across it: hand z = −a, hand x = ±(world z made orthogonal to a)
        (fingers 2 and 3 one above the other, finger 1 opposite). Headings start radially
        away from the arm's base and fan out; tilts 0–0.9 rad (the Jaco cannot hold its hand
        horizontal close to its base). The TCP sits 5 mm past the part's axis, at least 5 cm
        above the table so the lower finger clears it.
        """
        z = min(max(geo.centre[2], self.world.table_top_z + 0.05), geo.top - 0.01)
        radial = math.atan2(geo.centre[1], geo.centre[0])
        out = []
        for tilt in (0.0, 0.3, 0.6, 0.9):
            for k in (0, 1, -1, 2, -2, 3, -3, 4):
                heading = radial + k * math.pi / 4
                a = np.array([math.cos(heading) * math.cos(tilt),
                              math.sin(heading) * math.cos(tilt), -math.sin(tilt)])
                target = np.array([geo.centre[0], geo.centre[1], z]) + 0.005 * a
                for up in (1.0, -1.0):
                    zc = -a
                    x = np.array([0.0, 0.0, up]) - up * zc[2] * zc
                    x /= np.linalg.norm(x)
                    out.append((target, np.column_stack([x, np.cross(zc, x), zc]), a))
        return out

    def _grasp_placement(self, obj, part, geo: P.PartGeometry, axis, centre, z):
        """Shift along the part's axis and hand yaws, best first, that keep the fingers'
        sweep clear of the object's other geoms.

        In the hand's frame finger 1 closes from +y over x ∈ ±0.018 m and fingers 2 and 3
        from −y over |x| ∈ [0.012, 0.050] m. A point of the rest of the object collides when
        it lies in one of those sweeps (within 0.1 m across, in the fingertips' height band)
        and is not shielded by the part itself (outside the part's span across, or beyond
        its ends along the axis). Candidates: shifts across the part's length × both yaws;
        fewest collisions win, then the smaller shift.
        """
        geoms = set(self.world.part_geoms(obj, part))
        rest = [g for g in self._body_geoms(obj) if g not in geoms]
        yaws = self._yaw_choices(axis)
        if not rest:
            return centre, yaws
        lo, hi = geo.span(axis)
        lo_c, hi_c = geo.span(np.cross([0.0, 0.0, 1.0], axis))
        pts = P.points_of(self.model, self.data, rest) - centre
        band = np.abs(pts[:, 2] - (z - centre[2]) + 0.005) < 0.035
        pts = pts[band]
        shifts = sorted(set(np.round(np.linspace(lo + 0.01, hi - 0.01, 9), 4)) | {0.0},
                        key=abs) if hi - lo > 0.02 else [0.0]
        best = None
        for shift in shifts:
            for rot in yaws:
                rel = pts - shift * axis
                a, c = rel @ rot[:, 0], rel @ rot[:, 1]
                shielded = (c > lo_c - 0.003) & (c < hi_c + 0.003) & \
                    (a + shift > lo) & (a + shift < hi)
                f1 = (c > 0) & (c < 0.1) & (np.abs(a) < 0.018)
                f23 = (c < 0) & (c > -0.1) & (np.abs(a) > 0.012) & (np.abs(a) < 0.050)
                hits = int(np.sum((f1 | f23) & ~shielded))
                key = (hits, abs(shift))
                if best is None or key < best[0]:
                    best = (key, shift, rot)
        _, shift, rot = best
        other = [r for r in yaws if r is not rot]
        return centre + shift * axis, [rot] + other

    def _relative_to_hand(self, obj: str) -> np.ndarray:
        pos, rot = self.arm.tcp_pose()
        return rot.T @ (self._object_pose(obj)[0] - pos)

    def _release_and_retreat(self) -> None:
        self.arm.open_hand()
        self._retreat(0.06)
        self.held = None

    # --- placeOn ---------------------------------------------------------------------------
    def place_on(self, dest: tuple[str, str] | None = None) -> Result:
        """Put the held object down on ``dest`` = (object, part), or on the default place."""
        where = "the default place" if dest is None else f"{dest[1]}({dest[0]})"
        name = f"placeOn {where}"
        if self.held is None:
            return Result("placeOn", False, f"{name}: nothing in the hand to place")
        obj, _ = self.held
        if dest is not None and dest[0] == obj:
            return Result("placeOn", False, f"{name}: cannot place {obj} on itself")
        held_geoms = self._body_geoms(obj)
        if dest is None:
            dest_geoms = (self._table_geom,)
            spot = self._free_spot(obj, None)
        else:
            dest_geoms = self.world.part_geoms(*dest)
            spot = self._free_spot(obj, dest)
        if spot is None:
            return Result("placeOn", False, f"{name}: no free spot on it")
        tcp, rot = self.arm.tcp_pose()
        bottom = P.points_of(self.model, self.data, held_geoms)[:, 2].min()
        drop = tcp[2] - bottom                    # TCP height above the object's underside
        target = np.array([spot[0], spot[1], spot[2] + drop + 0.01])
        above = target + [0, 0, APPROACH]
        # A destination below the table top (a chair seat) is reached from over the table's
        # height, straight down, so the joint-space move cannot sweep through the table edge.
        via = np.array([above[0], above[1], max(above[2], self.world.table_top_z + 0.12)])
        plan = self._plan([("over the spot", via, rot), ("above the spot", above, rot),
                           ("set-down pose", target, rot)], name, free=(0, 1),
                          lines=((0, 1), (1, 2)))
        if plan is not None:
            return Result("placeOn", False, plan)
        # Carrying a load the arm may keep a little joint error; the set-down is guarded.
        motion = self.arm.move_joints(self.planned[0], tolerance=PUSH_TOLERANCE)
        if motion.ok and np.linalg.norm(via - above) > 1e-6:
            motion = self.arm.move_line(above, rot, speed=0.1, tolerance=PUSH_TOLERANCE,
                                        what="above the spot")
        if not motion.ok:
            return Result("placeOn", False, f"{name}: {motion.reason}")
        landing = frozenset(set(range(self.model.ngeom)) - set(held_geoms)
                            - set(self.arm.robot_geoms))
        self.arm.move_line(target - [0, 0, 0.02], rot, speed=0.05,
                           guard=lambda: self._touching(held_geoms, landing), what="set-down")
        self.arm.open_hand()
        self.held = None
        self._retreat()
        start = self._object_pose(obj)[0]
        self.arm.wait(HOLD_TIME)
        moved = float(np.linalg.norm(self._object_pose(obj)[0] - start))
        on_dest = self._touching(held_geoms, dest_geoms)
        by_robot = self._touching(held_geoms, self.arm.robot_geoms)
        details = {"moved": moved, "on_target": on_dest}
        if not on_dest or moved >= REST_LIMIT or by_robot:
            under = self._label_names(self._contacts_of(held_geoms))
            return Result("placeOn", False, f"{name}: {obj} rests on {under}, moved "
                                            f"{moved * 1000:.1f} mm in 1 s", details)
        return Result("placeOn", True, f"{name}: {obj} rests on it, moved "
                                       f"{moved * 1000:.1f} mm in 1 s", details)

    def _contacts_of(self, geoms) -> set[int]:
        mine = frozenset(geoms)
        out = set()
        for c in self.data.contact[: self.data.ncon]:
            if c.geom1 in mine and c.geom2 not in mine:
                out.add(int(c.geom2))
            elif c.geom2 in mine and c.geom1 not in mine:
                out.add(int(c.geom1))
        return out

    def _free_spot(self, obj: str, dest) -> np.ndarray | None:
        """A point on the destination's top surface clear of other objects.

        Candidates: a 12×16 grid over the reachable table region (the default place, or
        the table named as the destination), else a 7×7 grid over the middle 60 % of the
        part. Kept: those farther than FREE_RADIUS from every other object's points. Chosen:
        the one nearest (0.40, −0.15) m — in front of the arm, on the user's side — or
        nearest the part's centre.
        """
        skip = {obj, dest[0] if dest else None}
        other_pts = [P.points_of(self.model, self.data, self._body_geoms(o))
                     for o in self.world.objects
                     if o not in skip and self.world.object_body(o) != self._table_body()]
        other_xy = np.vstack([p[:, :2] for p in other_pts]) if other_pts else np.zeros((0, 2))
        if dest is None or self.world.object_body(dest[0]) == self._table_body():
            (x0, x1), (y0, y1) = W.TABLE_REGION
            xs, ys = np.meshgrid(np.linspace(x0, x1, 12), np.linspace(y0, y1, 16))
            cand = np.column_stack([xs.ravel(), ys.ravel()])
            prefer = np.array([0.40, -0.15])
            top = self.world.table_top_z
        else:
            geo = P.part_geometry(self.model, self.data, self.world.part_geoms(*dest))
            lo, hi = geo.span(geo.axis)
            lo2, hi2 = geo.span(geo.across)
            grid = [geo.centre[:2] + a * geo.axis[:2] + b * geo.across[:2]
                    for a in np.linspace(lo * 0.6, hi * 0.6, 7)
                    for b in np.linspace(lo2 * 0.6, hi2 * 0.6, 7)]
            cand = np.array(grid)
            prefer = geo.centre[:2]
            top = geo.top
        if len(other_xy):
            clear = np.min(np.linalg.norm(cand[:, None, :] - other_xy[None], axis=2), axis=1)
            cand = cand[clear > FREE_RADIUS]
        if not len(cand):
            return None
        best = cand[np.argmin(np.linalg.norm(cand - prefer, axis=1))]
        return np.array([best[0], best[1], top])

    def _table_body(self) -> int:
        return int(self.model.geom_bodyid[self._table_geom])

    # --- push ------------------------------------------------------------------------------
    def push(self, obj: str, part: str, distance: float = PUSH_DISTANCE) -> Result:
        """Push the object by its part ``distance`` metres along the floor or table.

        Direction: of 20 headings (every 22.5°, and the part's own axes), those whose lane —
        the strip the closed fist sweeps, aimed through the object's centre of mass as far
        as the part allows — meets the named part before any other geom of the object;
        of those, lanes through the centre of mass first, then nearest the radial direction
        away from the arm's base; the first whose poses are reachable and collision-free. The fist approaches until it touches the object, then pushes
        ``distance`` further; success is judged on the centre of mass.
        """
        name = f"push {part}({obj})"
        if self.held is not None:
            return Result("push", False, f"{name}: the hand holds {self.held[0]}")
        geoms = set(self.world.part_geoms(obj, part))
        geo = self._geometry(obj, part)
        body_geoms = self._body_geoms(obj)
        body = self.world.object_body(obj)
        rest = [g for g in body_geoms if g not in geoms]
        rest_pts = P.points_of(self.model, self.data, rest) if rest else np.zeros((0, 3))
        com = self.data.subtree_com[body].copy()
        floor = self.world.table_top_z if geo.bottom > self.world.table_top_z - 0.05 else 0.0
        radial = math.atan2(geo.centre[1], geo.centre[0])
        headings = [radial + k * math.pi / 8 for k in range(16)]
        headings += [math.atan2(geo.axis[1], geo.axis[0]) + k * math.pi / 2 for k in range(4)]
        headings.sort(key=lambda h: abs(C.wrap(h - radial)))
        self.arm.close_hand(timeout=0.6)      # plan with the fist the push is made with
        lanes = []
        for heading in headings:
            d = np.array([math.cos(heading), math.sin(heading), 0.0])
            v = np.cross([0.0, 0.0, 1.0], d)
            v_lo, v_hi = geo.span(v)
            com_v = float((com - geo.centre) @ v)
            lateral = (float(np.clip(com_v, v_lo + 0.03, v_hi - 0.03))
                       if v_hi - v_lo > 0.06 else 0.5 * (v_lo + v_hi))
            aim = geo.centre + lateral * v
            near_face = geo.span(d)[0] - (aim - geo.centre) @ d
            z = max(floor + FINGER_REACH_BELOW + 0.006, min(geo.centre[2], geo.top - 0.005))
            raised = False
            if len(rest_pts):
                rel = rest_pts - aim
                lane = (np.abs(rel @ v) < PUSH_LANE) & (rel @ d < near_face + 0.005)
                blocking = lane & (rest_pts[:, 2] > z - FINGER_REACH_BELOW)
                if np.any(blocking):
                    raised = True
                    # Over the obstacle if the part stands above it (a switch's rocker).
                    z = float(rest_pts[blocking, 2].max()) + FINGER_REACH_BELOW + 0.003
                    if z - FINGER_REACH_BELOW > geo.top - 0.003:
                        continue
            start = aim + (near_face - PUSH_GAP) * d
            start[2] = z
            # A push whose line misses the centre of mass turns the object instead of
            # moving it: lanes through it (within 1 cm) first, then nearest the radial one.
            misses = abs(com_v - lateral)
            # Going over another part (raised) only when nothing else is left.
            lanes.append(((raised, round(max(misses - 0.01, 0.0), 3),
                           abs(C.wrap(heading - radial))), d, v, start))
        lanes.sort(key=lambda lane: lane[0])
        chosen, plan = None, None
        for _, d, v, start in lanes:
            # The closed fist's flat side leads: fingers 2 and 3 side by side along the
            # hand's x (knuckle and tip both ~0.035 m out), not the knuckles that stick out
            # 0.047 m along −y and meet an edge before the fingertips do.
            rot = C.top_down(d[:2])
            # Arrive high above the start (clear of table edges) and go down in a line.
            via = start + [0, 0, max(APPROACH, self.world.table_top_z + 0.10 - start[2])]
            plan = self._plan([("above the push start", via, rot),
                               ("push start", start, rot),
                               ("push end", start + (PUSH_GAP + distance + 0.02) * d, rot)],
                              name, free=(0, 1), lines=((0, 1), (1, 2)))
            if plan is None:
                chosen = (d, v, start, rot)
                break
        if chosen is None:
            return Result("push", False, plan or f"{name}: no approach reaches {part} first")
        d, v, start, rot = chosen
        motion = self.arm.move_joints(self.planned[0], tolerance=PUSH_TOLERANCE)
        if not motion.ok:
            return Result("push", False, f"{name}: {motion.reason}")
        motion = self.arm.move_line(start, rot, speed=0.08, tolerance=PUSH_TOLERANCE,
                                    guard=lambda: self.arm.hand_touches(), what="push start")
        if not motion.ok or motion.stopped_by_guard:
            touched = self._hand_contacts()
            self._retreat()
            why = motion.reason if not motion.ok else \
                f"the hand hit {self._label_names(touched)} before the push"
            return Result("push", False, f"{name}: {why}")
        body_set = frozenset(body_geoms)
        motion = self.arm.move_line(start + (PUSH_GAP + 0.03) * d, rot, speed=0.05,
                                    guard=lambda: bool(self._hand_contacts() & body_set),
                                    what="approach")
        first = sorted(self._hand_contacts() & body_set)
        if not first:
            self._retreat()
            return Result("push", False, f"{name}: the hand never touched {obj}")
        com0, rot0 = self.data.subtree_com[body].copy(), self._object_pose(obj)[1]
        here = self.arm.tcp_pose()[0]
        self.arm.move_line(here + distance * d, rot, speed=0.05, what="push end")
        back = self.arm.tcp_pose()[0] - 0.02 * d
        self.arm.move_line(back, rot, speed=0.05, what="back off")
        self._retreat(0.08)
        self.arm.wait(0.3)
        com1, rot1 = self.data.subtree_com[body].copy(), self._object_pose(obj)[1]
        along = float((com1 - com0) @ d)
        sideways = float(abs((com1 - com0) @ v))
        tilt = math.acos(float(np.clip(rot1[:, 2] @ rot0[:, 2], -1, 1)))
        details = {"moved": along, "sideways": sideways, "tilt_deg": math.degrees(tilt)}
        if not all(g in geoms for g in first):
            return Result("push", False, f"{name}: first contact on "
                                         f"{self._label_names(first)}, not {part}", details)
        ok = along >= PUSH_FRACTION * distance and sideways < PUSH_SIDEWAYS and tilt < PUSH_TILT
        return Result("push", ok, f"{name}: moved {along * 100:.1f} cm of "
                                  f"{distance * 100:.0f} cm, {sideways * 100:.1f} cm sideways, "
                                  f"tilted {math.degrees(tilt):.1f} deg", details)

    # --- press -----------------------------------------------------------------------------
    def press(self, obj: str, part: str) -> Result:
        name = f"press {part}({obj})"
        if self.held is not None:
            return Result("press", False, f"{name}: the hand holds {self.held[0]}")
        geoms = self.world.part_geoms(obj, part)
        button = min(geoms, key=lambda g: self.model.geom(g).name)   # buttonPart1 first
        body = int(self.model.geom_bodyid[button])
        joints = [j for j in range(self.model.njnt) if self.model.jnt_bodyid[j] == body
                  and self.model.jnt_type[j] == mujoco.mjtJoint.mjJNT_SLIDE]
        if not joints:
            return Result("press", False, f"{name}: {part} has no spring joint to press")
        joint = joints[0]
        adr = int(self.model.jnt_qposadr[joint])
        travel_range = float(abs(self.model.jnt_range[joint][0]))
        top = P.points_of(self.model, self.data, [button])
        press_xy = top[:, :2].mean(axis=0)
        top_z = float(top[:, 2].max())
        geo = self._geometry(obj, part)
        plan, chosen = None, None
        self.arm.close_hand(timeout=0.6)
        for rot in self._yaw_choices(geo.axis):
            # The closed fingertips meet at the pinch site: aim that at the button.
            pinch_off = self._pinch_offset(rot)
            above = np.array([press_xy[0], press_xy[1], top_z + 0.04]) - pinch_off
            bottom = np.array([press_xy[0], press_xy[1], top_z - travel_range - 0.004]) \
                - pinch_off
            plan = self._plan([("above the button", above + [0, 0, 0.06], rot),
                               ("button", bottom, rot)], name, lines=((0, 1),))
            if plan is None:
                chosen = (above, bottom, rot)
                break
        if chosen is None:
            return Result("press", False, plan)
        above, bottom, rot = chosen
        motion = self.arm.move_to(above + [0, 0, 0.06], rot, what="above the button")
        if not motion.ok:
            return Result("press", False, f"{name}: {motion.reason}")
        self.arm.move_line(above, rot, speed=0.08, what="above the button")
        deepest = [0.0]
        touched = [False]

        def watch():
            deepest[0] = max(deepest[0], -float(self.data.qpos[adr]))
            if not touched[0] and self._touching([button], self.arm.robot_geoms):
                touched[0] = True
        self.arm.step_hooks.append(watch)
        try:
            # Stop pushing once the button bottoms out (95 % of its travel): pressing on
            # would only drive it through its soft joint limit.
            self.arm.move_line(bottom, rot, speed=0.03, what="press",
                               guard=lambda: deepest[0] >= 0.95 * travel_range)
            self.arm.wait(0.2)
            self.arm.move_line(above + [0, 0, 0.04], rot, speed=0.08, what="release")
        finally:
            self.arm.step_hooks.remove(watch)
        self.arm.wait(0.3)
        travel = deepest[0] / travel_range
        back = -float(self.data.qpos[adr]) / travel_range
        details = {"travel": travel, "returned_to": back}
        summary = f"travelled {travel * 100:.0f} % of its range, back to {back * 100:.0f} %"
        if not touched[0]:
            return Result("press", False, f"{name}: the hand never touched the button "
                                          f"({summary})", details)
        ok = travel >= PRESS_FRACTION and back < PRESS_RETURN
        return Result("press", ok, f"{name}: {summary}", details)

    def _pinch_offset(self, rot) -> np.ndarray:
        """World offset from the TCP to the closed fingertips' meeting point at ``rot``."""
        m = self.model
        site = m.site(W.PINCH_SITE).id
        hand = m.site(W.TCP_SITE).id
        local = m.site_pos[site] - m.site_pos[hand]      # both sites are on the hand body
        return rot @ local

    # --- hand-over -------------------------------------------------------------------------
    def hand_over(self) -> Result:
        """Bring the held object to the user: in front of them, rest of it facing them."""
        if self.held is None:
            return Result("handOver", False, "hand-over: nothing in the hand")
        obj, part = self.held
        geoms = self.world.part_geoms(obj, part)
        tcp, rot = self.arm.tcp_pose()
        toward = USER_POS - HANDOVER_POS[:2]
        toward /= np.linalg.norm(toward)
        rest = [g for g in self._body_geoms(obj) if g not in set(geoms)]
        target_rot = rot
        if rest:
            rest_c = P.points_of(self.model, self.data, rest).mean(axis=0)
            v = rest_c[:2] - tcp[:2]
            if np.linalg.norm(v) > 0.01:
                yaw = math.atan2(toward[1], toward[0]) - math.atan2(v[1], v[0])
                rz = np.array([[math.cos(yaw), -math.sin(yaw), 0],
                               [math.sin(yaw), math.cos(yaw), 0], [0, 0, 1]])
                target_rot = rz @ rot
        candidates = [target_rot]
        if target_rot is not rot:
            candidates.append(rot)        # reachable without turning? then report that
        q = None
        for cand in candidates:
            q = self.arm.solve_ik(HANDOVER_POS, cand)
            if q is not None:
                target_rot = cand
                break
        if q is None:
            return Result("handOver", False, "hand-over pose unreachable at "
                                             f"({HANDOVER_POS[0]:.2f}, {HANDOVER_POS[1]:.2f}, "
                                             f"{HANDOVER_POS[2]:.2f})")
        in_hand0 = rot.T @ self._object_pose(obj)[1]
        lift = tcp + [0, 0, 0.05]
        self.arm.move_line(lift, rot, speed=0.08, what="lift")
        motion = self.arm.move_joints(q, speed_scale=0.6)
        self.arm.wait(0.5)
        on_part = self.arm.fingers_touching(geoms)
        reached = float(np.linalg.norm(self.arm.tcp_pose()[0] - HANDOVER_POS))
        facing = None
        if rest:
            rest_c = P.points_of(self.model, self.data, rest).mean(axis=0)
            v = rest_c[:2] - self.arm.tcp_pose()[0][:2]
            facing = float(v @ toward / max(np.linalg.norm(v), 1e-9))
        in_hand1 = self.arm.tcp_pose()[1].T @ self._object_pose(obj)[1]
        turned_in_hand = math.degrees(math.acos(float(np.clip(
            (np.trace(in_hand0.T @ in_hand1) - 1) / 2, -1, 1))))
        details = {"fingers_on_part": on_part, "pose_error": reached, "facing": facing,
                   "turned_in_hand_deg": turned_in_hand}
        if turned_in_hand > HANDOVER_TURN:
            return Result("handOver", False, f"hand-over: {obj} turned {turned_in_hand:.0f} deg "
                                             f"in the hand on the way", details)
        if on_part < 2:
            return Result("handOver", False, f"hand-over: {obj} no longer held by {part} "
                                             f"({on_part} finger(s))", details)
        if not motion.ok or reached > 0.03:
            return Result("handOver", False, f"hand-over: pose missed by {reached * 100:.1f} cm",
                          details)
        if facing is not None and facing < 0.7:
            return Result("handOver", False, f"hand-over: the rest of {obj} does not face the "
                                             f"user (cos {facing:.2f})", details)
        turned = "" if facing is None else f", the rest of {obj} towards the user"
        return Result("handOver", True, f"hand-over: {obj} held by {part} in front of the "
                                        f"user{turned}", details)

    def release(self) -> None:
        """Open the hand (the user takes the object) and forget it."""
        self.arm.open_hand()
        self.held = None

