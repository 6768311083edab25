"""``grasp(obj, part)``: a friction grasp of one functional part, lifted and held.

The way in: top-down, the hand across the part's long axis, shifted along it and turned
(finger 1 alone against fingers 2 and 3) so that the fingers' sweep misses the object's
other geoms; the TCP at the part's middle, or just under its top for a part wider than the
open knuckles, never closer than 3 mm to the table. A part too wide for the open hand (a
bowl) is pinched at the rim nearest the arm. A part covered from above (a bottle's body
under its neck) is taken from the side, and so is a part that no hand pointing down
reaches (a mug's handle turned towards the arm, close to its base), there only where the
open hand stays off the rest of the object. The hand arrives high over the pre-grasp point
and goes down to it in a straight line, guarded.

The check (SPEC §10): at least two of the three fingers touch the named part's geoms, the
object's centre of mass rises by ≥ 90 % of the commanded lift (taken from where the hand
closed), and it slips < 5 mm relative to the hand over a 1 s hold. No weld, no attachment:
a grasp that closes on another part of the object than the named one is released and
reported with what the fingers touch instead.
"""
from __future__ import annotations

import math

import mujoco
import numpy as np

from robot import control as C
from robot import parts as P
from robot.planning import Plan, plan_poses, rotation
from robot.primitives import APPROACH, HOLD_TIME, Primitives, Result
from robot.world import (FINGER_OPEN, FINGER_REACH_BELOW, HAND_OPENING, KNUCKLE_GAP,
                         PALM_ABOVE_TCP)

LIFT = 0.10                # m commanded lift
LIFT_FRACTION = 0.9
SLIP_LIMIT = 0.005         # m over the hold
TABLE_CLEARANCE = 0.003    # m left between fingertips and the table top
# A grasp raised over a low neighbour of the part (a hammer's handle, 2.4 cm high, against
# its 4 cm head): the half-closed fingertips pass this far over it, and at least this much
# of the part must stay above them (the hammer's head leaves 1.3 cm).
RAISED_CLEARANCE = 0.003   # m
RAISED_CONTACT = 0.010     # m


def grasp(p: Primitives, obj: str, part: str, lift: float = LIFT) -> Result:
    """Grasp ``part`` of ``obj`` with friction only and lift it ``lift`` metres (see the
    module's docstring for the way in and the check)."""
    name = f"grasp {part}({obj})"
    if p.held is not None:
        return Result("grasp", False, f"{name}: the hand already holds {p.held[0]}")
    geoms = p.world.part_geoms(obj, part)
    p.arm.allowed = frozenset(p.world.body_geoms(obj))
    geo = p.geometry(obj, part)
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
        if geo.round:
            axis = _between_wall_faces(p, geoms, geo.centre, axis)
    table_z = p.world.table_top_z
    # The open knuckles' inner faces are 0.023 m off the hand's axis: a part wider than
    # that must stay below them, so its top sets the height; a narrow one is taken at
    # its middle.
    width = geo.span(geo.across)[1] - geo.span(geo.across)[0]
    z = geo.top - PALM_ABOVE_TCP if width > KNUCKLE_GAP else min(geo.centre[2],
                                                                 geo.top - PALM_ABOVE_TCP)
    z = max(table_z + FINGER_REACH_BELOW + TABLE_CLEARANCE, z)
    # A part low over another surface (a seat, a base plate) also keeps the tips clear.
    z = max(z, geo.bottom + FINGER_REACH_BELOW - 0.01)
    if _covered_from_above(p, obj, part, geo, z + PALM_ABOVE_TCP):
        # Something of the object stands over the part (a bottle's neck over its body):
        # come in from the side.
        candidates = [(*c, False) for c in _side_grasps(p, geo)]
    else:
        centre, z, yaws = _grasp_placement(p, obj, part, geo, axis, centre, z)
        if geo.round:
            # Any yaw holds a round part: the two across its axis first, then turned by
            # 45° steps (another object beside it may stand in the open fingers' way).
            yaws = list(yaws) + [r for k in (1, -1, 2) for r in p.yaw_choices(
                rotation([0.0, 0.0, 1.0], k * math.pi / 4) @ axis)]
        down = np.array([0.0, 0.0, -1.0])
        candidates = [(np.array([centre[0], centre[1], z]), rot, down, False) for rot in yaws]
        # Close to the arm's base a hand pointing down may be out of the arm's reach (a
        # mug's handle turned towards the arm): from the side, if no grasp from above is,
        # and only where the open hand stays off the rest of the object.
        candidates += [(*c, True) for c in _side_grasps(p, geo)]
    plan = Plan(reason=f"{name}: no way to hold {part}")
    obj_top = float(P.points_of(p.model, p.data, p.world.body_geoms(obj))[:, 2].max())
    # The table and the world's own geoms: the fingertips may brush them in the last cm.
    supports = {p.world.table_geom} | ({int(g) for g in range(p.model.ngeom)
                                        if p.model.geom_bodyid[g] == 0})
    # At the grasp pose the open hand may touch the object and the supports, nothing else;
    # a grasp from the side in place of one from above, only the part and the supports.
    may_touch = set(p.world.body_geoms(obj)) | supports
    touch_part_only = set(geoms) | supports
    chosen = swept = None
    for target, rot, approach, part_only in candidates:
        pre = target - APPROACH * approach
        # A free joint-space move may sweep through the object: arrive high over the
        # pre-grasp point and go down to it in a straight line.
        via = np.array([pre[0], pre[1], max(pre[2], obj_top + 0.08)])
        poses = [("approach", via, rot), ("pre-grasp", pre, rot),
                 ("grasp pose", target, rot), ("lift", target + [0, 0, lift], rot)]
        plan = plan_poses(p.arm, poses, name, held=p.held_geoms(), free=(0, 1),
                          lines=((0, 1), (1, 2), (2, 3)))
        if plan.ok:
            blocking = p.arm.collisions(plan.joints[2], ignore=(
                touch_part_only if part_only else may_touch))
            if not blocking:
                # A free joint move there that would sweep the hand through another
                # object (it knocked a bottle over) gives way to the next candidate; if
                # every candidate's would, the first is moved to all the same.
                if p.arm.clear_route(plan.joints[0], fingers=FINGER_OPEN) is not None:
                    chosen = (plan, target, rot, via, pre)
                    break
                swept = swept or (plan, target, rot, via, pre)
                continue
            plan = Plan(reason=f"{name}: the open hand would meet "
                               f"{p.world.describe(blocking)} at the grasp pose")
    chosen = chosen or swept
    if chosen is None:
        return Result("grasp", False, plan.reason)
    plan, target, rot, via, pre = chosen

    p.arm.open_hand(0.3)
    motion = p.arm.move_joints_clear(plan.joints[0])    # the route checked above
    if motion.ok and np.linalg.norm(via - pre) > 1e-6:
        motion = p.arm.move_line(pre, rot, speed=0.1, what="pre-grasp")
    if not motion.ok:
        return Result("grasp", False, f"{name}: {motion.reason}")
    others = set(range(p.model.ngeom)) - set(p.arm.robot_geoms)
    motion = p.arm.move_line(target, rot, speed=0.08,
                             guard=lambda: p.arm.hand_touches(others - set(geoms)),
                             what="grasp pose")
    if not motion.ok:
        p.retreat()
        return Result("grasp", False, f"{name}: {motion.reason}")
    short = float(np.linalg.norm(p.arm.tcp_pose()[0] - target))
    if motion.stopped_by_guard and p.arm.touched() <= supports and short < 0.015:
        # Fingertips brushing the table in the last centimetre: close from here.
        motion = C.Motion(True)
    if motion.stopped_by_guard:
        touched = p.arm.touched()
        p.retreat()
        return Result("grasp", False, f"{name}: the hand hit {p.world.describe(touched)} "
                                      f"on the way down")
    p.arm.close_hand()
    on_part = p.arm.fingers_touching(geoms)
    if on_part < 2:
        wrong = p.arm.touched() - set(geoms)
        p.arm.open_hand()
        p.retreat()
        extra = f" (touching {p.world.describe(wrong)} instead)" if wrong else ""
        return Result("grasp", False, f"{name}: only {on_part} finger(s) on {part}{extra}; "
                                      f"released")
    # From where the hand closed: one the table stopped short (above) lifts the full height.
    start = p.world.centre_of_mass(obj)
    closed_at = p.arm.tcp_pose()[0]
    motion = p.arm.move_line(closed_at + [0, 0, lift], rot, speed=0.08, what="lift")
    risen = p.world.centre_of_mass(obj)[2] - start[2]
    rel0 = p.relative_to_hand(obj)
    p.arm.wait(HOLD_TIME)
    slip = float(np.linalg.norm(p.relative_to_hand(obj) - rel0))
    on_part = p.arm.fingers_touching(geoms)
    details = {"risen": risen, "slip": slip, "fingers_on_part": on_part}
    if risen < LIFT_FRACTION * lift or slip >= SLIP_LIMIT or on_part < 2:
        reason = (f"{name}: rose {risen * 100:.1f} cm of {lift * 100:.0f} cm, slipped "
                  f"{slip * 1000:.1f} mm, {on_part} finger(s) on the part")
        p.release(retreat=0.06)
        return Result("grasp", False, reason, details)
    p.held = (obj, part)
    return Result("grasp", True, f"{name}: {on_part} fingers on {part}, rose "
                                 f"{risen * 100:.1f} cm, slipped {slip * 1000:.1f} mm in "
                                 f"{HOLD_TIME:.0f} s", details)


def _between_wall_faces(p, geoms, centre, axis) -> np.ndarray:
    """``axis`` turned to the nearest direction halfway between the normals of two
    neighbouring faces of a wall built as a ring of upright boxes (a bowl's 12 segments).

    Closed with the hand's axis along a face normal, the fingers meet the ring where the
    bowl turns out of them: on the shipped bowl, 4 of 32 placements slipped 6–10 mm in the
    hold, every one with the axis within 3° of a normal; halfway between two normals none
    of those did (1.5–1.7 mm). A part with fewer than 6 upright boxes keeps ``axis``.
    """
    normals = []
    for g in geoms:
        if p.model.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX and \
                p.data.geom_xmat[g].reshape(3, 3)[2, 2] > 0.99:
            out = p.data.geom_xpos[g][:2] - centre[:2]
            if np.linalg.norm(out) > 0.01:          # a wall, not the floor disc
                normals.append(math.atan2(out[1], out[0]))
    if len(normals) < 6:
        return axis
    step = 2 * math.pi / len(normals)
    face = normals[0]
    now = math.atan2(axis[1], axis[0])
    k = round((now - face - step / 2) / step)
    angle = face + step / 2 + k * step
    return np.array([math.cos(angle), math.sin(angle), 0.0])


def _covered_from_above(p, obj, part, geo: P.PartGeometry, palm_z: float) -> bool:
    """Whether other geoms of the object stand over the part — inside its footprint seen
    from above and higher than the open knuckles of a top-down grasp (``palm_z``): the
    hand would land on them (a bottle's neck; a remote's low buttons are no obstacle)."""
    geoms = set(p.world.part_geoms(obj, part))
    rest = [g for g in p.world.body_geoms(obj) if g not in geoms]
    if not rest:
        return False
    pts = P.points_of(p.model, p.data, rest)
    lo, hi = geo.span(geo.across)
    near = np.linalg.norm(pts[:, :2] - geo.centre[:2], axis=1) < 0.5 * (hi - lo)
    return bool(np.any(near & (pts[:, 2] > palm_z)))


def _side_grasps(p, geo: P.PartGeometry):
    """Candidate (TCP target, hand rotation, approach direction) of a grasp from the side.

    The hand approaches along a unit vector a, horizontal heading h tilted down by t;
    fingers close across it: hand z = −a, hand x = ±(world z made orthogonal to a)
    (fingers 2 and 3 one above the other, finger 1 opposite). Headings start radially
    away from the arm's base and fan out; tilts 0–0.9 rad (the Jaco cannot hold its hand
    horizontal close to its base). The TCP sits 5 mm past the part's axis, at least 5 cm
    above the table so the lower finger clears it.
    """
    z = min(max(geo.centre[2], p.world.table_top_z + 0.05), geo.top - 0.01)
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


def _grasp_placement(p, obj, part, geo: P.PartGeometry, axis, centre, z):
    """Shift along the part's axis, TCP height and hand yaws, best first, that keep the
    fingers' sweep clear of the object's other geoms and on the part.

    In the hand's frame finger 1 closes from +y over x ∈ ±0.018 m and fingers 2 and 3
    from −y over |x| ∈ [0.012, 0.050] m. A point of the rest of the object collides when
    it lies in one of those sweeps (within 0.1 m across, in the fingertips' height band)
    and is not shielded by the part itself (outside the part's span across, or beyond
    its ends along the axis); a finger is on the part when points of the part lie in its
    sweep. Candidates: shifts across the part's length × both yaws, at the height ``z``
    and, where what collides is low beside the part (a hammer's handle against its head),
    raised so that the half-closed fingertips pass ``RAISED_CLEARANCE`` over it with at
    least ``RAISED_CONTACT`` of the part above them. Fewest collisions win, then the most
    fingers on the part, then the height ``z``, then the smaller shift. Returns (TCP xy
    centre, TCP z, yaws best first).
    """
    geoms = set(p.world.part_geoms(obj, part))
    rest = [g for g in p.world.body_geoms(obj) if g not in geoms]
    yaws = p.yaw_choices(axis)
    if not rest:
        return centre, z, yaws
    lo, hi = geo.span(axis)
    lo_c, hi_c = geo.span(np.cross([0.0, 0.0, 1.0], axis))
    pts = P.points_of(p.model, p.data, rest) - centre
    own = geo.points - centre
    shifts = sorted(set(np.round(np.linspace(lo + 0.01, hi - 0.01, 9), 4)) | {0.0},
                    key=abs) if hi - lo > 0.02 else [0.0]

    def sweeps(rel, rot):
        """Which of the three fingers' sweeps each point lies in."""
        a, c = rel @ rot[:, 0], rel @ rot[:, 1]
        return ((c > 0) & (c < 0.1) & (np.abs(a) < 0.018),
                (c < 0) & (c > -0.1) & (a < -0.012) & (a > -0.050),
                (c < 0) & (c > -0.1) & (a > 0.012) & (a < 0.050))

    across = pts @ np.cross([0.0, 0.0, 1.0], axis)
    shielded = (across > lo_c - 0.003) & (across < hi_c + 0.003) & \
        (pts @ axis > lo) & (pts @ axis < hi)
    # the rest's points in the fingers' height band at the TCP height z
    band_z = np.abs(pts[:, 2] - (z - centre[2]) + 0.005) < 0.035
    best = None
    for shift in shifts:
        for rot in yaws:
            hit = np.any(sweeps(pts - shift * axis, rot), axis=0) & ~shielded
            on_part = sweeps(own - shift * axis, rot)
            heights = [(z, band_z)]       # (TCP z, the rest's points in the band there)
            low = hit & band_z
            if np.any(low):
                low_top = float(pts[low, 2].max())
                tips = centre[2] + low_top + RAISED_CLEARANCE
                if geo.top - tips >= RAISED_CONTACT:
                    heights.append((tips + FINGER_REACH_BELOW, pts[:, 2] > low_top))
            for k, (height, band) in enumerate(heights):
                touching = own[:, 2] > height - FINGER_REACH_BELOW - centre[2]
                fingers = sum(bool(np.any(f & touching)) for f in on_part)
                key = (int(np.sum(hit & band)), -fingers, k, abs(shift))
                if best is None or key < best[0]:
                    best = (key, shift, height, rot)
    _, shift, height, rot = best
    other = [r for r in yaws if r is not rot]
    return centre + shift * axis, height, [rot] + other
