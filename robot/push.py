"""``push(obj, part)``: push an object by one functional part along the table or floor.

The way: the closed fist, its flat side leading, along a lane chosen so that it meets the
named part before any other geom of the object (see :func:`push`); it approaches until it
touches the object, then pushes the commanded distance further, and on by what the object
lags behind (``PUSH_MORE`` at most).

The check (SPEC §10): the hand's first contact with the object is on the named part; the
object's centre of mass moves ≥ 80 % of the commanded distance along the push, < 3 cm
sideways, and it tilts < 10°.
"""
from __future__ import annotations

import math

import numpy as np

from robot import control as C
from robot import parts as P
from robot.planning import plan_poses
from robot.primitives import APPROACH, LOADED_TOLERANCE, Primitives, Result
from robot.world import FINGER_REACH_BELOW

PUSH_DISTANCE = 0.08       # m commanded push
PUSH_FRACTION = 0.8
PUSH_SIDEWAYS = 0.03       # m
PUSH_TILT = math.radians(10)
PUSH_LANE = 0.06           # m: half-width of the strip the closed fist sweeps
PUSH_GAP = 0.07            # m from the fist's axis back from the part's near face at the start
PUSH_LINE = 0.01           # m: half-width of the lane's line, where the fist's middle meets the part
PUSH_REACH = 0.03          # m the fist's axis goes on past where the lane's line meets the part
PUSH_SHORT = 0.005         # m: an object this close to the commanded distance is pushed enough
PUSH_MORE = 0.04           # m the fist goes on at most beyond the commanded distance


def push(p: Primitives, obj: str, part: str, distance: float = PUSH_DISTANCE) -> Result:
    """Push the object by its part ``distance`` metres along the floor or table.

    Direction: of 20 headings (every 22.5°, and the part's own axes), those whose lane —
    the strip the closed fist sweeps, aimed through the object's centre of mass as far
    as the part allows — meets the named part before any other geom of the object;
    of those, lanes through the centre of mass first, then nearest the radial direction
    away from the arm's base; the first whose poses are reachable and collision-free. The
    fist approaches until it touches the object, then pushes ``distance`` further and on
    until the centre of mass has gone ``distance`` (``PUSH_MORE`` more at most); success
    is judged on the centre of mass.
    """
    name = f"push {part}({obj})"
    if p.held is not None:
        return Result("push", False, f"{name}: the hand holds {p.held[0]}")
    geoms = set(p.world.part_geoms(obj, part))
    p.arm.allowed = frozenset(p.world.body_geoms(obj))
    geo = p.geometry(obj, part)
    body_geoms = p.world.body_geoms(obj)
    body = p.world.object_body(obj)
    rest = [g for g in body_geoms if g not in geoms]
    rest_pts = P.points_of(p.model, p.data, rest) if rest else np.zeros((0, 3))
    com = p.data.subtree_com[body].copy()
    floor = p.world.table_top_z if geo.bottom > p.world.table_top_z - 0.05 else 0.0
    radial = math.atan2(geo.centre[1], geo.centre[0])
    headings = [radial + k * math.pi / 8 for k in range(16)]
    headings += [math.atan2(geo.axis[1], geo.axis[0]) + k * math.pi / 2 for k in range(4)]
    headings.sort(key=lambda h: abs(C.wrap(h - radial)))
    p.arm.close_hand(timeout=0.6)      # plan with the fist the push is made with
    lanes = []
    for heading in headings:
        d = np.array([math.cos(heading), math.sin(heading), 0.0])
        v = np.cross([0.0, 0.0, 1.0], d)
        v_lo, v_hi = geo.span(v)
        com_v = float((com - geo.centre) @ v)
        lateral = (float(np.clip(com_v, v_lo + 0.03, v_hi - 0.03))
                   if v_hi - v_lo > 0.06 else 0.5 * (v_lo + v_hi))
        aim = geo.centre + lateral * v
        # Where along the lane the fist meets the part: the start keeps PUSH_GAP back from
        # the nearest of its points in the strip the fist sweeps, the approach goes on to
        # PUSH_REACH past the nearest on the lane's line (a long handle crossed at a slant
        # is met well after its end nearest the start).
        part_rel = geo.points - aim
        across, ahead = np.abs(part_rel @ v), part_rel @ d
        in_lane = across < PUSH_LANE
        near_face = float(ahead[in_lane].min()) if np.any(in_lane) else float(ahead.min())
        on_line = across < PUSH_LINE
        meets = float(ahead[on_line].min()) if np.any(on_line) else near_face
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
        reach = aim + (meets + PUSH_REACH) * d
        start[2] = reach[2] = z
        # A push whose line misses the centre of mass turns the object instead of
        # moving it: lanes through it (within 1 cm) first, then nearest the radial one.
        misses = abs(com_v - lateral)
        # Going over another part (raised) only when nothing else is left.
        lanes.append(((raised, round(max(misses - 0.01, 0.0), 3),
                       abs(C.wrap(heading - radial))), d, v, start, reach))
    lanes.sort(key=lambda lane: lane[0])
    chosen, plan = None, None
    for _, d, v, start, reach in lanes:
        # The closed fist's flat side leads: fingers 2 and 3 side by side along the
        # hand's x (knuckle and tip both ~0.035 m out), not the knuckles that stick out
        # 0.047 m along −y and meet an edge before the fingertips do.
        rot = C.top_down(d[:2])
        # Arrive high above the start (clear of table edges) and go down in a line.
        via = start + [0, 0, max(APPROACH, p.world.table_top_z + 0.10 - start[2])]
        plan = plan_poses(p.arm, [("above the push start", via, rot),
                                  ("push start", start, rot),
                                  ("push end", reach + (distance - 0.01) * d, rot)],
                          name, held=p.held_geoms(), free=(0, 1), lines=((0, 1), (1, 2)))
        if plan.ok:
            chosen = (d, v, start, reach, rot)
            break
    if chosen is None:
        return Result("push", False, plan.reason if plan is not None
                      else f"{name}: no approach reaches {part} first")
    d, v, start, reach, rot = chosen
    motion = p.arm.move_joints_clear(plan.joints[0], tolerance=LOADED_TOLERANCE)
    if not motion.ok:
        return Result("push", False, f"{name}: {motion.reason}")
    motion = p.arm.move_line(start, rot, speed=0.08, tolerance=LOADED_TOLERANCE,
                             guard=lambda: p.arm.hand_touches(), what="push start")
    if not motion.ok or motion.stopped_by_guard:
        touched = p.arm.touched()
        p.retreat()
        why = motion.reason if not motion.ok else \
            f"the hand hit {p.world.describe(touched)} before the push"
        return Result("push", False, f"{name}: {why}")
    body_set = frozenset(body_geoms)
    motion = p.arm.move_line(reach, rot, speed=0.05,
                             guard=lambda: bool(p.arm.touched() & body_set),
                             what="approach")
    first = sorted(p.arm.touched() & body_set)
    if not first:
        p.retreat()
        return Result("push", False, f"{name}: the hand never touched {obj}")
    com0, rot0 = p.data.subtree_com[body].copy(), p.world.object_pose(obj)[1]
    here = p.arm.tcp_pose()[0]
    p.arm.move_line(here + distance * d, rot, speed=0.05, what="push end")
    # Pushed by how far the object went: the fist slides on a light first contact and a
    # pushed object lags it, so it goes on by what is missing, PUSH_MORE at most.
    extra = 0.0
    while extra < PUSH_MORE:
        short = distance - float((p.data.subtree_com[body] - com0) @ d)
        if short < PUSH_SHORT:
            break
        step = min(short, PUSH_MORE - extra)
        extra += step
        here = p.arm.tcp_pose()[0]
        if not p.arm.move_line(here + step * d, rot, speed=0.05, what="push end").ok:
            break
    back = p.arm.tcp_pose()[0] - 0.02 * d
    p.arm.move_line(back, rot, speed=0.05, what="back off")
    p.retreat(0.08)
    p.arm.wait(0.3)
    com1, rot1 = p.data.subtree_com[body].copy(), p.world.object_pose(obj)[1]
    along = float((com1 - com0) @ d)
    sideways = float(abs((com1 - com0) @ v))
    tilt = math.acos(float(np.clip(rot1[:, 2] @ rot0[:, 2], -1, 1)))
    details = {"moved": along, "sideways": sideways, "tilt_deg": math.degrees(tilt)}
    if not all(g in geoms for g in first):
        return Result("push", False, f"{name}: first contact on "
                                     f"{p.world.describe(first)}, not {part}", details)
    ok = along >= PUSH_FRACTION * distance and sideways < PUSH_SIDEWAYS and tilt < PUSH_TILT
    return Result("push", ok, f"{name}: moved {along * 100:.1f} cm of "
                              f"{distance * 100:.0f} cm, {sideways * 100:.1f} cm sideways, "
                              f"tilted {math.degrees(tilt):.1f} deg", details)
