"""Strokes of a held tool on a surface: ``cutWith``, ``poundWith``, ``brushWith``, and the
approach they share (the tool part brought down onto a free spot of the target until it
touches; the table's free place when the step names no target).

The checks (SPEC §10):

* ``cutWith`` — the cutting part touches the target's surface and strokes ≥ ``CUT_STROKE``
  along it while touching (the longest stroke in continuous contact);
* ``poundWith`` — the pounding part hits the target at a closing speed ≥ ``IMPACT_SPEED``
  (the part's downward speed in the step before its first touch: the targets are tops), on
  every one of ``BLOWS`` blows;
* ``brushWith`` — the brushing part is in contact with the target over ≥ ``BRUSH_STROKES``
  strokes, each sweeping ≥ ``BRUSH_LENGTH`` while touching.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from robot.contacts import touched_by, touching
from robot.place import free_spots
from robot.planning import plan_poses, rotation, tcp_for
from robot.primitives import LOADED_TOLERANCE, Result
from robot.tool_use import ToolUse

CUT_STROKE = 0.05                 # m
CUT_LENGTH = 0.08                 # m commanded stroke
CUT_TILT = math.radians(8)        # blade end down: the edge, not the handle, meets the surface
CUT_PRESS = 0.004                 # m commanded below first touch
IMPACT_SPEED = 0.15               # m/s: a tap, not a placement (a set-down closes < 0.05 m/s)
BLOWS = 2
POUND_RAISE = 0.10                # m above the surface a blow starts
POUND_SPEED = 0.35                # m/s commanded
# m below the first touch a blow is aimed (the guard stops it at the touch), deepest first:
# the spot is chosen so that the arm can draw that line, or the blow slows to a set-down
# at its end; where no free spot allows 5 cm, 2 cm (the other stroke actions' depth)
POUND_THROUGH = (0.05, 0.02)
# A pounding spot is taken first where the planned blow's TCP is this much over
# IMPACT_SPEED from 2 cm above the surface to 1 cm below it (the touch comes where the
# tool's tilt and the table's give put it; the arm tracks the timed reference within 5 %).
BLOW_MARGIN = 1.1
BLOW_WINDOW = (0.02, 0.01)        # m above, below the surface
SPOT_TRIES = 6                    # free spots the tool is brought down at, at most
SPOT_PLANS = 24                   # free spots planned for it, at most
# m: after the way down touched something else first, the spots this near the one tried are
# passed over (the free spots are a 3-4 cm grid: its next few lie by the same neighbour)
SPOT_AWAY = 0.08
APPROACH_ABOVE = 0.04             # m above the raised pose the planned way down starts
BRUSH_STROKES = 2
BRUSH_LENGTH = 0.03               # m in contact per stroke
BRUSH_SWEEP = 0.06                # m commanded per stroke
BRUSH_LIFT = 0.015                # m the brush is carried back above the surface
REDRAW_DEEPER = (0.003, 0.006, 0.009)  # m pressed deeper than CUT_PRESS, in turn, a redrawn stroke


def tool_frame(tu: ToolUse, obj: str, part: str) -> tuple[np.ndarray, np.ndarray]:
    """(u, point): the horizontal direction from the held object's grip to the tool
    part, and the tool part's lowest middle point (where it meets a surface)."""
    geoms = tu.world.part_geoms(obj, part)
    pts = tu.points(geoms)
    tcp = tu.arm.tcp_pose()[0]
    centre = pts.mean(axis=0)
    u = centre - tcp
    u[2] = 0.0
    if np.linalg.norm(u) < 1e-3:       # tool part right under the grip
        u = tu.arm.tcp_pose()[1][:, 0].copy()
        u[2] = 0.0
    u /= np.linalg.norm(u)
    low = pts[pts[:, 2] < pts[:, 2].min() + 0.003]
    point = low.mean(axis=0)
    point[2] = pts[:, 2].min()
    return u, point


def _held_onto_surface(tu: ToolUse, action: str, obj: str, part: str, target,
                       **approach):
    """The start shared by the stroke actions: their label, the check that the tool is
    held, and its part brought onto the target's surface (``approach``: keywords of
    :func:`to_surface`). ``(label, failure, frame)``: ``failure`` is a failed
    :class:`Result` or None, ``frame`` the :class:`OnSurface` of :func:`to_surface`."""
    label = f"{action} {part}({obj}) → {tu.target_name(target)}"
    failed = tu.not_held(action, label, obj)
    if failed:
        return label, failed, None
    tu.engage(target)
    failed, frame = to_surface(tu, action, label, obj, part, target, CUT_TILT, **approach)
    return label, failed, frame


class OnSurface(NamedTuple):
    """Where :func:`to_surface` left the tool: its part on the surface at ``spot``."""
    u: np.ndarray          # horizontal direction from the grip to the tool part
    rot: np.ndarray        # the TCP's rotation
    spot: np.ndarray
    contact: np.ndarray    # the TCP's position at the touch
    through: float         # m below the surface the arm can draw its line down to there


def to_surface(tu: ToolUse, action: str, label: str, obj: str, part: str, target,
               tilt: float, raise_by: float = 0.06, through: tuple[float, ...] = (0.02,),
               suits=None):
    """Bring the held tool part, tilted ``tilt`` (its end down), above a free spot of the
    target and lower it until it touches: a spot where the arm can draw a line from
    ``raise_by`` + ``APPROACH_ABOVE`` above the surface to ``through[0]`` below it, or, where
    no free spot allows that, to the next depth of ``through``. ``suits(line, depth)`` may
    judge that line further (its joint way-points): the reason a spot does not suit, or
    ""; spots that suit are taken first, at every depth, and the rest only where none
    does. Returns (None, :class:`OnSurface`) or (Result, None)."""
    u, point = tool_frame(tu, obj, part)
    spots = free_spots(tu.world, obj, target)
    if not spots:
        return Result(action, False, f"{label}: no free spot on {tu.target_name(target)}"), None
    turn = rotation(np.cross([0.0, 0.0, 1.0], u), tilt)
    tcp0 = tu.arm.tcp_pose()     # where the tool's point was read: each spot's poses from it
    for judge in ((suits, None) if suits is not None else (None,)):
        for depth in through:
            failed, frame, moved = _down_at_a_spot(tu, action, label, obj, part, target,
                                                   spots, point, turn, tcp0, raise_by, depth,
                                                   judge)
            if failed is None or moved:
                break
        if failed is None or moved:
            break
    if frame is None:
        return failed, None
    return None, OnSurface(u, *frame, depth)


def _down_at_a_spot(tu: ToolUse, action, label, obj, part, target, spots, point, turn, tcp0,
                    raise_by: float, depth: float, suits=None):
    """The free spots, best first, until the tool comes down onto one: the line down to
    ``depth`` below the surface is checked from the planned pose above it, and a spot that
    proves out of reach as the arm goes (it stands a hair off the plan), or where something
    else is touched first, hands over to the next. ``(failure, (rot, spot, contact),
    moved)``: ``moved`` is False when no spot had a plan (the arm stayed where it was)."""
    tool = tu.world.part_geoms(obj, part)
    surface = tu.target_geoms(target)
    held = frozenset(tu.world.body_geoms(obj))
    others = frozenset(range(tu.model.ngeom)) - held - tu.arm.robot_geoms
    reason, lowered, moved = "", False, False
    tried, touched_at = 0, []
    for spot in spots[:SPOT_PLANS]:
        if tried == SPOT_TRIES:
            break
        if any(np.linalg.norm(spot[:2] - t[:2]) < SPOT_AWAY for t in touched_at):
            continue
        above_pos, rot = tcp_for(tu.arm, point, spot + [0, 0, raise_by], turn, tcp0)
        below_pos, _ = tcp_for(tu.arm, point, spot - [0, 0, depth], turn, tcp0)
        plan = plan_poses(tu.arm, [("above the spot", above_pos + [0, 0, APPROACH_ABOVE], rot),
                                   ("above the spot", above_pos, rot),
                                   ("the surface", below_pos, rot)], label,
                          held=tu.prim.held_geoms(), free=(), lines=((0, 2),))
        if not plan.ok:
            reason = plan.reason
            continue
        unsuited = suits(plan.lines[0], depth) if suits else ""
        if unsuited:
            reason = f"{label}: {unsuited}"
            continue
        moved, tried = True, tried + 1
        # Carrying the tool: a held load leaves a residual joint error the guarded line
        # down absorbs (robot.primitives.LOADED_TOLERANCE).
        motion = tu.arm.move_joints(plan.joints[0], tolerance=LOADED_TOLERANCE)
        if motion.ok:
            motion = tu.arm.move_line(above_pos, rot, speed=0.08, what="above the spot",
                                      tolerance=LOADED_TOLERANCE)
            if motion.unplanned:
                # planned from the solution, but not from where the loaded arm stands
                reason = f"{label}: {motion.reason}"
                continue
        if not motion.ok:
            return Result(action, False, f"{label}: {motion.reason}"), None, moved
        motion = tu.arm.move_line(below_pos, rot, speed=0.04, what="down to the surface",
                                  guard=lambda: touching(tu.data, held, others)
                                  or tu.arm.hand_touches(others))
        if motion.stopped_by_guard and touching(tu.data, tool, surface):
            return None, (rot, spot, tu.arm.tcp_pose()[0]), moved
        lowered = True
        if motion.stopped_by_guard:
            # Something else first (a neighbour under the fingers, the tool's other end):
            # back up and take the next spot.
            touched = tu.world.describe(touched_by(tu.data, held) - held
                                        | (tu.arm.touched() - held))
            reason = (f"{label}: touched {touched} first, not {tu.target_name(target)} "
                      f"with {part}")
            tu.arm.move_line(above_pos, rot, speed=0.04, what="back above the spot")
            touched_at.append(spot)
            continue
        reason = f"{label}: never reached {tu.target_name(target)}"
        if motion.ok:        # down to the spot and nothing there
            tu.lift_away()
            return Result(action, False, reason), None, moved
        reason += f" ({motion.reason})"
    if lowered:
        tu.lift_away()
    return Result(action, False, reason), None, moved


def _stroke_tracker(tu: ToolUse, tool, surface, body):
    """Step hook recording the tool body's travel while the tool touches the surface:
    a list of strokes (start, end) of continuous contact (gaps < 40 ms bridged)."""
    state = {"strokes": [], "start": None, "last": None, "gap": 0}
    dt = tu.model.opt.timestep

    def hook():
        pos = tu.data.xpos[body].copy()
        if touching(tu.data, tool, surface):
            if state["start"] is None:
                state["start"] = pos
            state["last"] = pos
            state["gap"] = 0
        elif state["start"] is not None:
            state["gap"] += 1
            if state["gap"] * dt > 0.04:
                state["strokes"].append((state["start"], state["last"]))
                state["start"] = None

    def close():
        if state["start"] is not None:
            state["strokes"].append((state["start"], state["last"]))
            state["start"] = None
        return state["strokes"]
    return hook, close


def strokes(tu: ToolUse, obj: str, part: str, target, legs, rot, label, speed=0.05,
            carry_back: float | None = None, redraw_below: float | None = None):
    """Move the TCP through the horizontal ``legs`` (offsets, pressing ``CUT_PRESS``
    down) and return the strokes made in contact, each as its length along its leg. With
    ``carry_back`` each leg after the first starts where the one before started: the tool
    lifted that far, carried back above the surface and lowered until it touches again
    (strokes drawn one way only); with ``redraw_below`` too, a leg that stayed in contact
    less than that is drawn again from its start, pressed deeper by each of
    ``REDRAW_DEEPER`` in turn (every stroke drawn is returned)."""
    tool = tu.world.part_geoms(obj, part)
    surface = tu.target_geoms(target)
    body = tu.world.object_body(obj)
    hook, close = _stroke_tracker(tu, tool, surface, body)
    start = tu.arm.tcp_pose()[0] - [0, 0, CUT_PRESS]
    lengths, reason = [], ""
    tu.arm.step_hooks.append(hook)
    try:
        here = start
        flip, drawn, press, redraws, previous = 1.0, None, CUT_PRESS, 0, None
        k = 0
        while k < len(legs):
            leg = legs[k]
            if previous is not None and carry_back is not None:
                reason = _back_above(tu, tool, surface, -flip * np.asarray(previous, float),
                                     rot, carry_back)
                if reason:
                    break
                here = tu.arm.tcp_pose()[0] - [0, 0, press]
            before = len(close())
            goal = here + flip * np.asarray(leg, float)
            path = tu.arm.plan_line(goal, rot)
            if path is None and previous is None:
                # The arm cannot draw that way from here: stroke the other way (all
                # legs mirrored, the same strokes).
                flip = -1.0
                goal = here + flip * np.asarray(leg, float)
                path = tu.arm.plan_line(goal, rot)
            if path is None and previous is not None and \
                    np.allclose(np.asarray(previous, float), -np.asarray(leg, float)):
                # Back over the stroke just drawn (a cut's forward stroke): the IK from the
                # pressed blade's end may not find the line again, its joints backwards do.
                path = drawn[::-1]
            # Pressed into the surface, the arm settles short of the line's end by the press.
            motion = tu.arm.move_line(goal, rot, speed=speed, what="stroke", path=path,
                                      tolerance=LOADED_TOLERANCE)
            drawn = path
            if not motion.ok:
                reason = motion.reason
                break
            made = close()[before:]
            direction = np.asarray(leg, float) / np.linalg.norm(leg)
            lengths.append(max([abs(float((b - a) @ direction)) for a, b in made] or [0.0]))
            here, previous = goal, leg
            if carry_back is not None and redraw_below is not None and \
                    lengths[-1] < redraw_below and redraws < len(REDRAW_DEEPER):
                # The arm's tracking error under the surface's push (2-3 mm) ate the press
                # and the tool rode off the surface: the same leg again, pressed deeper.
                press = CUT_PRESS + REDRAW_DEEPER[redraws]
                redraws += 1
                continue
            k += 1
    finally:
        tu.arm.step_hooks.remove(hook)
    return lengths, reason


def _stroked(tu: ToolUse, action: str, obj: str, part: str, target, legs, judge,
             carry_back: float | None = None, redraw_below: float | None = None) -> Result:
    """Bring the held part onto the target's surface and draw ``legs`` (multiples of the
    part's long axis) on it (``carry_back``: as :func:`strokes`); ``judge(lengths) -> (ok,
    text, details)`` reads the strokes in contact. A stroke the arm could not draw fails
    the action with its reason."""
    label, failed, frame = _held_onto_surface(tu, action, obj, part, target)
    if failed:
        return failed
    lengths, reason = strokes(tu, obj, part, target, [k * frame.u for k in legs], frame.rot,
                              label, carry_back=carry_back, redraw_below=redraw_below)
    ok, text, details = judge(lengths)
    if reason:
        text += f"; {reason}"
    return tu.finish(action, label, ok and not reason, text, details, obj)


def cut_with(tu: ToolUse, obj: str, part: str, target) -> Result:
    """Stroke the held blade along the target's surface (the table when no target)."""
    def judge(lengths):
        best = max(lengths or [0.0])
        return (best >= CUT_STROKE, f"{part} on {tu.target_name(target)}, longest stroke in "
                f"contact {best * 100:.1f} cm (need {CUT_STROKE * 100:.0f} cm)",
                {"strokes_m": lengths})
    # Draw the blade back towards the handle, then push it forward: two strokes.
    return _stroked(tu, "cutWith", obj, part, target, (-CUT_LENGTH, CUT_LENGTH), judge)


def brush_with(tu: ToolUse, obj: str, part: str, target) -> Result:
    """Sweep the held brush's part over the target (the table by default): ``BRUSH_STROKES``
    strokes drawn towards the handle, the brush carried back above the surface between
    them. Strokes go along the handle (a sideways sweep twists the brush in a friction grip
    about the contacts' normals, the grip's weak direction) and are drawn, not pushed: a
    brush pushed head first pivots in the grip and lifts off (0-4 mm of a 6 cm push in
    contact, against 5.8 cm drawn)."""
    def judge(lengths):
        made = sum(1 for x in lengths if x >= BRUSH_LENGTH)
        return (made >= BRUSH_STROKES, f"{made} stroke(s) of >= {BRUSH_LENGTH * 100:.0f} cm "
                f"with {part} on {tu.target_name(target)} (need {BRUSH_STROKES})",
                {"strokes_m": lengths, "strokes": made})
    return _stroked(tu, "brushWith", obj, part, target, (-BRUSH_SWEEP,) * BRUSH_STROKES,
                    judge, carry_back=BRUSH_LIFT, redraw_below=BRUSH_LENGTH)


def _back_above(tu: ToolUse, tool, surface, offset, rot, lift: float) -> str:
    """Lift the tool by ``lift``, carry it by ``offset`` (horizontal) and lower it until its
    part touches the surface again; the reason it could not, or ""."""
    pos = tu.arm.tcp_pose()[0]
    for goal, what, guard in (
            (pos + [0, 0, lift], "lift off the surface", None),
            (pos + offset + [0, 0, lift], "back above the surface", None),
            (pos + offset - [0, 0, CUT_PRESS], "down to the surface",
             lambda: touching(tu.data, tool, surface))):
        motion = tu.arm.move_line(goal, rot, speed=0.05, what=what, guard=guard)
        if not motion.ok:
            return motion.reason
    return ""


def _blow_lands_fast(tu: ToolUse):
    """A :func:`to_surface` judge for ``poundWith``: the blow from ``POUND_RAISE`` over the
    spot, timed as :meth:`robot.control.Arm.move_line` will time it, is at ≥ ``BLOW_MARGIN``
    × ``IMPACT_SPEED`` everywhere within ``BLOW_WINDOW`` of the surface (near the arm's base
    the joints' limits cap the TCP's speed: blows landed at 0.11–0.13 m/s there)."""
    def suits(line, depth) -> str:
        length = POUND_RAISE + depth
        window = np.arange(-BLOW_WINDOW[0], BLOW_WINDOW[1] + 1e-9, 0.005)
        speed = float(tu.arm.line_speeds(line, length, POUND_SPEED,
                                         (POUND_RAISE + window) / length).min())
        if speed < BLOW_MARGIN * IMPACT_SPEED:
            return f"a blow there would land at {speed:.2f} m/s"
        return ""
    return suits


def _blow_path(tu: ToolUse, raised, blow_to, rot, q_rest):
    """The joint path of the way up from ``q_rest`` (where the tool rested on the surface)
    backwards, on to ``blow_to``, or None: from the raised pose the straight line's IK can
    jump to another branch of the arm's joints where the way up, planned from below, did
    not."""
    up = tu.arm.plan_line(raised, rot, start_q=q_rest)
    on = tu.arm.plan_line(blow_to, rot, start_q=q_rest)
    if up is None or on is None:
        return None
    return [tu.arm.q] + up[::-1][1:] + on[1:]


def pound_with(tu: ToolUse, obj: str, part: str, target) -> Result:
    """Strike the target (the table by default) ``BLOWS`` times with the held part."""
    label, failed, frame = _held_onto_surface(tu, "poundWith", obj, part, target,
                                              raise_by=POUND_RAISE - APPROACH_ABOVE,
                                              through=POUND_THROUGH,
                                              suits=_blow_lands_fast(tu))
    if failed:
        return failed
    rot, contact, through = frame.rot, frame.contact, frame.through
    tool = tu.world.part_geoms(obj, part)
    surface = tu.target_geoms(target)
    held = frozenset(tu.world.body_geoms(obj))
    others = frozenset(range(tu.model.ngeom)) - held - tu.arm.robot_geoms
    geoms = list(tool)
    state = {"prev": None, "speed": None, "first": None}
    dt = tu.model.opt.timestep

    def hook():
        centre = tu.data.geom_xpos[geoms].mean(axis=0)
        if state["first"] is None and touching(tu.data, held, others):
            closing = 0.0 if state["prev"] is None else (state["prev"][2] - centre[2]) / dt
            state["speed"] = closing
            state["first"] = touching(tu.data, tool, surface)
        state["prev"] = centre
    speeds, reason = [], ""
    tu.arm.step_hooks.append(hook)
    try:
        for _ in range(BLOWS):
            q_rest, raised = tu.arm.q, contact + [0, 0, POUND_RAISE]
            motion = tu.arm.move_line(raised, rot, speed=0.1, what="raise")
            if not motion.ok:
                reason = motion.reason
                break
            state.update(prev=None, speed=None, first=None)
            blow_to, struck = contact - [0, 0, through], lambda: state["first"] is not None
            motion = tu.arm.move_line(blow_to, rot, speed=POUND_SPEED, what="blow",
                                      guard=struck)
            way = _blow_path(tu, raised, blow_to, rot, q_rest) if motion.unplanned else None
            if way is not None:
                motion = tu.arm.follow(way, struck, tcp_speed=POUND_SPEED,
                                       tcp_length=POUND_RAISE + through)
            tu.arm.wait(0.1)
            if state["first"] is None:
                reason = "a blow met nothing" if motion.ok else motion.reason
                break
            if not state["first"]:
                reason = f"a blow landed on something else than {part}"
                break
            speeds.append(float(state["speed"]))
    finally:
        tu.arm.step_hooks.remove(hook)
    details = {"impact_speeds": speeds}
    hits = sum(1 for s in speeds if s >= IMPACT_SPEED)
    ok = hits >= BLOWS and not reason
    text = (f"{hits} of {BLOWS} blows with {part} on {tu.target_name(target)} at >= "
            f"{IMPACT_SPEED:.2f} m/s (impact speeds "
            f"{', '.join(f'{s:.2f}' for s in speeds) or 'none'} m/s)")
    if reason:
        text += f"; {reason}"
    return tu.finish("poundWith", label, ok, text, details, obj)
