"""``insertInTo``: lower the held object's tip (its lowest point) into a target's cavity.

An object that fits the opening as it stands (a bottle into a mug) is turned upright and
lowered bottom first. One that does not (a knife, a toothbrush, a scoop held lying, as they
were picked from the table) is turned about the TCP until its long axis points straight down,
the end farther from the grip first, as a person puts a spoon into a cup: lying, its length
spans the opening and the fingers meet the rim before its tip is in.

The arm goes to the pose above the opening by way of home when the straight joint path
would sweep the hand through the target (slowed, as every carried move that turns the held
object, :data:`robot.control.CARRIED_TURN_SPEED`), and aims once more from the tip and the
target as they are then (a held tool's far end may have nudged the target on the way).

The check (SPEC §10): the tip ends inside the target's cavity, ≥ ``INSERT_DEPTH`` below its
rim. A rim met on the way down is backed off and the tip shifted away from where it
touched, up to ``INSERT_RETRIES`` times (a peg finding its hole).
"""
from __future__ import annotations

import math

import numpy as np

from robot import liquid as L
from robot.contacts import touched_by, touching
from robot.planning import plan_poses, rotation, tcp_for
from robot.primitives import Result
from robot.tool_use import ToolUse

INSERT_DEPTH = 0.01               # m below the rim
INSERT_RETRIES = 3                # times it backs off a rim and tries again
INSERT_SHIFT = 0.003              # m it moves away from where the rim touched
INSERT_BACK = 0.01                # m it rises before trying again
INSERT_ABOVE = 0.04               # m above the rim the tip stops before going down
INSERT_REAIM = 0.002              # m of the tip's error above the opening left uncorrected
# m: the held object's tip is its points this close to its lowest one (a flat bottom tilted
# a few degrees in the grip is still all "tip"; its middle, not its low edge, is aimed)
TIP_BAND = 0.006
# m: the height above the tip of the part of the object that goes into the opening (the
# insertion depth, 3 cm at most, and room to spare); a hammer's head above it may be wide
INSERT_BAND = 0.05
# rad: turns about the vertical tried for an object inserted tip down (its wrist pose is
# free about that axis; the arm reaches some and not others)
INSERT_YAWS = (0.0, math.pi / 2, -math.pi / 2, math.pi, math.pi / 4, -math.pi / 4)


def held_tip(pts: np.ndarray) -> np.ndarray:
    """The lowest point of a held object: the middle of the extent (in x, y) of its points
    within ``TIP_BAND`` of the lowest, at the lowest height."""
    low = pts[pts[:, 2] < pts[:, 2].min() + TIP_BAND]
    tip = 0.5 * (low.min(axis=0) + low.max(axis=0))
    tip[2] = pts[:, 2].min()
    return tip


def insert_in_to(tu: ToolUse, obj: str, part: str | None, target) -> Result:
    """Lower the held object's tip (its lowest point) into the target's cavity."""
    label = f"insertInTo {obj} → {tu.target_name(target)}"
    failed = tu.not_ready_to_fill("insertInTo", label, obj, target, "insert into")
    if failed:
        return failed
    frame = L.cavity_frame(tu.world, target)
    if isinstance(frame, str):
        return Result("insertInTo", False, f"{label}: {frame}")
    tu.engage(target)
    cavity, t_pos, t_rot = frame
    held = frozenset(tu.world.body_geoms(obj))
    # The object hangs a few degrees tilted in a friction grip; turned about the TCP so
    # that its own axis stands vertical, its tip is its bottom's middle and its sides
    # clear the rim evenly (a 6 cm bottle has 4 mm to spare in a 6.8 cm mouth).
    upright = _uprighting(tu.world.object_pose(obj)[1][:, 2])
    depth = min(0.03, cavity.rim - cavity.floor - 0.005)
    centre, goal, above = _aims(cavity, t_pos, t_rot, depth)
    plan = None
    tcp_now, held_pts = tu.arm.tcp_pose()[0], tu.points(held)
    for turn in _turns(held_pts, tcp_now, upright, cavity.radius):
        pts = tcp_now + (held_pts - tcp_now) @ turn.T
        tip = tcp_now + turn.T @ (held_tip(pts) - tcp_now)     # that point of the object now
        # Horizontal extent of the held object about its tip: it must fit the cavity.
        width = _width_about_tip(pts)
        above_tcp, rot = tcp_for(tu.arm, tip, above, turn)
        goal_tcp, _ = tcp_for(tu.arm, tip, goal, turn)
        plan = plan_poses(tu.arm, [("above the opening", above_tcp + [0, 0, 0.03], rot),
                                   ("above the opening", above_tcp, rot),
                                   ("inside", goal_tcp, rot)], label,
                          held=tu.prim.held_geoms(), free=(), lines=((0, 2),))
        if plan.ok:
            break
    if not plan.ok:
        return Result("insertInTo", False, plan.reason)
    # To the planned joints (the line down was checked from them), by way of home if the
    # straight joint path would sweep the hand or what it holds through the target or
    # anything else (the target may be touched only on the way down), then straight down.
    motion = tu.arm.move_joints_clear(plan.joints[0], ignore=held,
                                      carried=tu.arm.carried(tu.world.object_body(obj)))
    if motion.ok:
        motion = tu.arm.move_line(above_tcp, rot, speed=0.06, what="above the opening")
    if motion.ok:
        # Aimed again from where the target and the tip are now: a tool's far end may
        # still nudge the target on the way (the check samples the path; it swings).
        # If the arm cannot draw that line, the planned aim stands.
        aims = _aims(cavity, *L.cavity_frame(tu.world, target)[1:], depth)
        above_now, goal_now = _tcp_putting_tip(tu, held, aims[2], aims[1])
        if np.linalg.norm(above_now - tu.arm.tcp_pose()[0]) > INSERT_REAIM and \
                tu.arm.move_line(above_now, rot, speed=0.06, what="above the opening").ok:
            centre, goal, above = aims
            above_tcp, goal_tcp = above_now, goal_now
    if not motion.ok:
        return Result("insertInTo", False, f"{label}: {motion.reason}")
    target_geoms = frozenset(tu.world.part_geoms(*target))
    floor = frozenset(g for g in target_geoms
                      if tu.points([g])[:, 2].max() < centre[2] + 0.004)
    # Down into the opening; stop if the object lands on anything but the cavity's floor
    # or the hand touches something (a rim hit is reported, not forced).
    others = frozenset(range(tu.model.ngeom)) - held - tu.arm.robot_geoms - floor

    def touched():
        return touching(tu.data, held, others) or tu.arm.hand_touches(others)
    motion = tu.arm.move_line(goal_tcp, rot, speed=0.03, what="into the opening",
                              guard=touched)
    # A rim met on the way down: back up, shift away from where it touched, try again
    # (a peg finding its hole; the opening leaves millimetres to spare).
    rim_geoms = frozenset(target_geoms) - floor
    shifted = np.zeros(3)
    for _ in range(INSERT_RETRIES):
        if not motion.stopped_by_guard:
            break
        where = [c.pos.copy() for c in tu.data.contact[: tu.data.ncon]
                 if (c.geom1 in held and c.geom2 in rim_geoms)
                 or (c.geom2 in held and c.geom1 in rim_geoms)]
        if not where:
            break
        away = held_tip(tu.points(held)) - np.mean(where, axis=0)
        away[2] = 0.0
        if np.linalg.norm(away) < 1e-6:
            break
        shifted += INSERT_SHIFT * away / np.linalg.norm(away)
        # Re-aimed at the opening where it is now (a touched mug slides), the tip shifted
        # away from where it touched by what the earlier tries have learnt.
        goal = _aims(cavity, *L.cavity_frame(tu.world, target)[1:], depth)[1]
        goal_tcp, = _tcp_putting_tip(tu, held, goal + shifted)
        back_to = goal_tcp.copy()
        back_to[2] = tu.arm.tcp_pose()[0][2] + INSERT_BACK
        back = tu.arm.move_line(back_to, rot, speed=0.03, what="back off the rim")
        if not back.ok:
            break
        motion = tu.arm.move_line(goal_tcp, rot, speed=0.03, what="into the opening",
                                  guard=touched)
    tu.arm.wait(0.3)
    tip_now = held_tip(tu.points(held))
    _, t_pos, t_rot = L.cavity_frame(tu.world, target)
    local = t_rot.T @ (tip_now - t_pos)
    below_rim = cavity.rim - float(local[2])
    inside = bool(L.inside_cavity(tu.world, target, [tip_now])[0])
    details = {"tip_below_rim": below_rim, "inside": inside,
               "stopped_on_contact": motion.stopped_by_guard, "held_width": width}
    bumped = ""
    if motion.stopped_by_guard:
        bumped = f", stopped on touching {tu.world.describe(touched_by(tu.data, held) - held)}"
    ok = inside and below_rim >= INSERT_DEPTH
    text = (f"tip {'inside' if inside else 'outside'} the cavity of {target[0]}, "
            f"{below_rim * 100:.1f} cm below its rim (need {INSERT_DEPTH * 100:.0f} cm)"
            f"{bumped}")
    if tu.arm.fingers_touching(tu.world.part_geoms(*tu.prim.held)) < 2:
        tu.prim.held = None
        return Result("insertInTo", False, f"{label}: {obj} slipped out of the hand; {text}",
                      details)
    return Result("insertInTo", ok, f"{label}: {text}", details)


def _aims(cavity: L.Cavity, pos, rot, depth: float):
    """(floor centre, the tip's goal ``depth`` below the rim's centre, the point
    ``INSERT_ABOVE`` above that centre) of a container's cavity with its body at ``pos``,
    ``rot``."""
    rim = pos + rot @ [0, 0, cavity.rim]
    centre = pos + rot @ [0, 0, cavity.floor]
    return (centre, np.array([rim[0], rim[1], rim[2] - depth]),
            np.array([rim[0], rim[1], rim[2] + INSERT_ABOVE]))


def _tcp_putting_tip(tu: ToolUse, held, *points) -> tuple[np.ndarray, ...]:
    """The TCP positions (its rotation kept) that put the held object's tip, measured now,
    at each of ``points``."""
    offset = tu.arm.tcp_pose()[0] - held_tip(tu.points(held))
    return tuple(np.asarray(point) + offset for point in points)


def _width_about_tip(pts: np.ndarray) -> float:
    """How far a held object's points within ``INSERT_BAND`` above its tip reach sideways
    (in x, y) from the tip: what must pass the opening."""
    tip = held_tip(pts)
    low = pts[pts[:, 2] < tip[2] + INSERT_BAND]
    return float(np.max(np.hypot(*(low[:, :2] - tip[:2]).T)))


def _turns(pts: np.ndarray, tcp: np.ndarray, upright: np.ndarray, radius: float):
    """The turns about ``tcp`` an insertion tries, best first: ``upright`` alone when the
    object then fits an opening of ``radius``; else its long axis pointed down, the end that
    fits the opening first (a hammer goes in handle first), the farther one on a tie (the
    fingers stay higher above the rim), each end also turned about the vertical by
    ``INSERT_YAWS`` (the same tip, another wrist: the first the arm reaches wins)."""
    pts = tcp + (pts - tcp) @ upright.T
    if _width_about_tip(pts) <= radius:
        yield upright
        return
    _, _, vt = np.linalg.svd(pts - pts.mean(axis=0), full_matrices=False)
    ends = []
    for axis in (vt[0], -vt[0]):
        down = _tip_down(axis)
        turned = tcp + (pts - tcp) @ down.T
        reach = float(np.max((pts - tcp) @ axis))
        ends.append((_width_about_tip(turned) > radius, -reach, down))
    for _, _, down in sorted(ends, key=lambda e: e[:2]):
        for yaw in INSERT_YAWS:
            yield rotation([0.0, 0.0, 1.0], yaw) @ down @ upright


def _tip_down(axis: np.ndarray) -> np.ndarray:
    """The rotation that points ``axis`` straight down."""
    down = np.array([0.0, 0.0, -1.0])
    cross = np.cross(axis, down)
    if np.linalg.norm(cross) < 1e-9:
        return np.eye(3) if axis @ down > 0 else rotation([1.0, 0.0, 0.0], math.pi)
    return rotation(cross, math.acos(float(np.clip(axis @ down, -1.0, 1.0))))


def _uprighting(axis) -> np.ndarray:
    """The rotation that turns ``axis`` (a held object's own z, in the world) vertical."""
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    cross = np.cross(axis, [0.0, 0.0, 1.0])
    if np.linalg.norm(cross) < 1e-9:
        return np.eye(3)
    return rotation(cross, math.acos(float(np.clip(axis[2], -1.0, 1.0))))
