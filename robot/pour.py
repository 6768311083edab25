"""``pourWith``: pour from the held container into a target's containing part.

The check (SPEC §10): the held container tilts past ``POUR_ANGLE`` with its lip (the rim
point the liquid leaves over) over the target's containing part (inside the part's
footprint about the target's axis), and ≥ ``POUR_FRACTION`` of its drops
(:mod:`robot.liquid`) end inside the target's cavity; without drops, the tilt over the
mouth is all that is checked and the reason says so.

The way: carried upright to beside the target, clear of its top (or, for a target at the
edge of the reach, nearer to or above it, clear of its rim); tilted open-loop until
just before liquid would leave; from there servoed on the container's measured pose (a
friction grip lets it turn in the hand) and on the target's (it may have been pushed on
the way), held until the drops have run out, tilted back halfway about the lip; all of
it with the noslip post-solver on (``World.firm_grip``).
"""
from __future__ import annotations

import math

import numpy as np

from robot.errors import RobotError
from robot import liquid as L
from robot.planning import plan_chain, rotation, tcp_for
from robot.primitives import Result
from robot.tool_use import ToolUse

POUR_ANGLE = math.radians(95)     # past horizontal: a narrow-necked bottle empties
# The tilts the pour goes to, deepest first (the Jaco's wrist does not reach every one at
# every place on the table).
POUR_TILTS = tuple(math.radians(a) for a in (120, 110, 102))
# An open container (a mug) empties just past horizontal; tilting it further only loads the
# grip (it creeps), so its pour stops shallower.
POUR_TILTS_OPEN = tuple(math.radians(a) for a in (108, 102))
# A shallow one (a bowl, its cavity less deep than wide) empties sooner still, and a grip
# on its low wall lets go past 105° (3 of 5 bowl pours of the end-to-end tables at 108°)
POUR_TILTS_SHALLOW = tuple(math.radians(a) for a in (100, 97))
POUR_FRACTION = 0.6
POUR_SETBACKS = (1.0, 0.5, 0.0)   # of the two radii + 5 cm the pour starts set back by
POUR_HEIGHT = 0.09                # m from the mouth down to the target's rim
POUR_HOLD = 4.0                   # s at most at full tilt, until the drops have run out
POUR_HAND_REACH = 0.12            # m from the TCP: the hand's geoms (fingers, palm)
# m the carried container's bottom clears the target's top by (it may swing in the grip)
POUR_CLEAR = 0.06
# rad in any joint: a bigger step than this is a jump to another IK branch, not a correction
POUR_JUMP = 0.6
CARRY_SPACING = 0.01              # m between the way-points of the upright carry
CARRY_TURN = math.radians(5)      # rad about the vertical between them at most
CARRY_JUMP = 0.5                  # rad in any joint between way-points: more is a branch flip
CARRY_HIGHER = (0.0, 0.05, 0.10, 0.15)   # m higher the carry's free joint move may start
# The planned tilt runs open-loop only this far (no liquid leaves yet); from here the pour is
# servoed on the container's measured pose: a friction grip lets it turn in the hand, so
# the lip drifts by centimetres, more than a narrow mouth forgives.
POUR_SERVO_FROM = math.radians(70)
POUR_SERVO_STEP = math.radians(5)  # at most this much more tilt per correction: less slip
POUR_SERVO_TOL = 0.003            # m of lip error left uncorrected
POUR_SERVO_RISE = 0.04            # m the lip may stand above its aim (see _servo_pour)
POUR_SERVO_TRIES = 20             # corrections on the way to full tilt
POUR_HOLD_CHECK = 0.2             # s between corrections while the drops run out
# Drops leave over the lip and land this far beyond it along the pour heading (measured:
# 3-8 mm): the lip is aimed this far short of the target's axis.
STREAM_LEAD = 0.006               # m


def pour_with(tu: ToolUse, obj: str, part: str | None, target) -> Result:
    """Pour from the held container ``obj`` into ``target`` = (object, containingPart).

    In a firm grip throughout (:meth:`robot.world.World.firm_grip`): tipped past horizontal
    the container's weight turns it in a soft-contact grip, and its lip drifts off the mark.
    """
    with tu.world.firm_grip():
        return _pour(tu, obj, part, target)


def _pour(tu: ToolUse, obj: str, part: str | None, target) -> Result:
    label = f"pourWith {part or 'containingPart'}({obj}) → {tu.target_name(target)}"
    failed = tu.not_ready_to_fill("pourWith", label, obj, target, "pour into")
    if failed:
        return failed
    tu.engage(target)
    tobj, tpart = target
    try:
        t_cav = L.container_cavity(tu.world, tobj)
        s_cav = L.container_cavity(tu.world, obj)
    except RobotError as exc:
        return Result("pourWith", False, f"{label}: {exc}")
    t_body = tu.world.object_body(tobj)
    t_pos = tu.data.xpos[t_body].copy()
    t_rot = tu.data.xmat[t_body].reshape(3, 3)
    rim_z = float((t_pos + t_rot @ [0, 0, t_cav.rim])[2])
    goal = np.array([t_pos[0], t_pos[1], rim_z + POUR_HEIGHT])
    # "Over the target's containing part": within the part's footprint about its axis.
    t_pts = tu.points(tu.world.part_geoms(tobj, tpart))
    footprint = float(np.max(np.hypot(*(t_pts[:, :2] - t_pos[:2]).T)))
    s_body = tu.world.object_body(obj)
    s_pos = tu.data.xpos[s_body].copy()
    s_rot = tu.data.xmat[s_body].reshape(3, 3).copy()
    mouth = s_pos + s_rot @ [0, 0, s_cav.rim]
    liquid = tu.liquids.get(obj)
    before = liquid.inside(tu.world, tobj) if liquid else 0
    # Pour heading d: the mouth tips towards d by a turn about the hand's x axis — the
    # line of fingers 2 and 3, so the grip resists the turn with a couple rather than
    # with the torsional friction of contacts turning about their own normals. A round
    # container may first turn about the vertical through the TCP (yaw ψ) to face any
    # heading: R(ψ, θ) = Rot(z × d, θ)·Rot(z, ψ), d = Rot(z, ψ)·(hand y). The Jaco
    # reaches large tilts best with the mouth tipping back towards its base, so the
    # headings are tried in that order.
    hand_y = tu.arm.tcp_pose()[1][:, 1].copy()
    hand_y[2] = 0.0
    hand_y /= np.linalg.norm(hand_y)
    toward_base = -goal[:2] / np.linalg.norm(goal[:2])
    if _round(tu, obj):
        options = [(rotation([0, 0, 1.0], k * math.pi / 4), 0, 1) for k in range(8)]
    else:
        # Not round (a mug's handle): no turning about the vertical but a half turn;
        # tip either way about the hand's x axis first, about its y axis (the weaker
        # grip) as a fallback.
        hand_x = tu.arm.tcp_pose()[1][:, 0].copy()
        hand_x[2] = 0.0
        hand_x /= np.linalg.norm(hand_x)
        options = [(turn, weak, sign) for weak in (0, 1) for sign in (1, -1)
                   for turn in (np.eye(3), rotation([0, 0, 1.0], math.pi))]
    # What sticks out of a container (a mug's handle, and the hand on it) must not be
    # on the side it tips to: tipped past horizontal it would hang below the lip, into
    # the target. Headings towards it come last.
    side = tu.points(tu.world.body_geoms(obj)).mean(axis=0) - s_pos
    side[2] = 0.0
    side = side / np.linalg.norm(side) if np.linalg.norm(side) > 0.005 else np.zeros(3)

    def tipping(option):        # the side the lip tips to, on the object as it is now
        _, weak, sign = option
        return sign * (hand_x if weak else hand_y)

    def heading(option):
        return option[0] @ tipping(option)
    options.sort(key=lambda o: (float(tipping(o) @ side) > 0.3, o[1],
                                -float(heading(o)[:2] @ toward_base)))
    reason, chosen = None, None
    height_of = float(mouth[2] - s_pos[2])     # mouth above the object's base
    # Start heights of the lip: high enough that the container's base clears the
    # target's rim, or (beside the target, horizontally clear of it) only the table.
    table_z = tu.world.table_top_z
    lifts = [max(0.0, height_of + 0.02 - POUR_HEIGHT),
             max(0.0, table_z + height_of + 0.03 - goal[2])]
    if s_cav.solid:
        tilts = POUR_TILTS
    elif s_cav.rim - s_cav.floor < 2 * s_cav.radius:
        tilts = POUR_TILTS_SHALLOW
    else:
        tilts = POUR_TILTS_OPEN
    # Set back beside the target first; then, high enough to clear its rim, from nearer
    # (a target at the edge of the reach leaves no room for a start beside it).
    attempts = [(top, o, lift, 1.0) for top in tilts for o in options
                for lift in dict.fromkeys(lifts)]
    attempts += [(top, o, lifts[0], setback) for setback in POUR_SETBACKS[1:]
                 for top in tilts for o in options]
    # The held object and the hand (robot geoms near the TCP) at full tilt must clear
    # the target's top: what hangs below the lip (a mug's handle when it cannot tip
    # away from it) raises the pour.
    tcp0 = tu.arm.tcp_pose()        # the poses below are planned from the hand's pose now
    hand = [g for g in tu.arm.robot_geoms
            if np.linalg.norm(tu.data.geom_xpos[g] - tcp0[0]) < POUR_HAND_REACH]
    carried = tu.points(list(tu.world.body_geoms(obj)) + hand)
    target_top = float(tu.points(tu.world.body_geoms(tobj))[:, 2].max())
    base_goal = goal

    def planned(top, option, lift, setback):
        """The attempt's way-points and their joints, or (None, why not), from the joints
        the arm has now (``plan_chain`` starts there)."""
        turn = option[0]
        d = heading(option)
        axis = np.cross([0.0, 0.0, 1.0], d)
        # The liquid leaves over the lip, the rim point on the side it tips to: that is
        # the point brought over the target's axis (its place now, before the turn ψ).
        lip = mouth + s_cav.radius * (turn.T @ d)
        full = rotation(axis, top) @ turn
        lowest = float(np.min((base_goal + (carried - lip) @ full.T)[:, 2]))
        goal = base_goal + [0, 0, max(0.0, target_top + POUR_CLEAR - lowest)]
        # Start upright beside the target, the lip set back by the two containers' radii
        # and 5 cm (or a share of that, from above the target's rim).
        back = setback * (t_cav.radius + s_cav.radius + 0.05)
        start = goal - back * d + [0, 0, lift]
        poses = [("above the target", *tcp_for(tu.arm, lip, start, turn, tcp0))]
        angles = np.linspace(0, top, 10)[1:]
        for ang in angles:
            frac = min(1.0, ang / math.radians(80))
            m_goal = start + frac * (goal - start)
            poses.append((f"tilt {math.degrees(ang):.0f} deg",
                          *tcp_for(tu.arm, lip, m_goal, rotation(axis, ang) @ turn, tcp0)))
        plan = plan_chain(tu.arm, poses, label)
        if not plan.ok:
            return None, plan.reason
        return (d, axis, list(plan.joints), top, angles, poses, goal, setback), None

    for k, attempt in enumerate(attempts):
        chosen, why = planned(*attempt)
        if chosen is not None:
            break
        reason = reason or why
    if chosen is None:
        return Result("pourWith", False, reason)
    d, axis, plan, top, angles, poses, goal, setback = chosen
    start_pose = poses[0]
    max_tilt = [0.0]
    over = [False]
    aim = goal - STREAM_LEAD * d

    def nudge():        # how far the target has slid since the pour was planned
        return np.append(tu.data.xpos[t_body][:2] - t_pos[:2], 0.0)

    def watch():
        tilt, m = _lip(tu, s_body, s_cav)
        if tilt > max_tilt[0]:
            max_tilt[0] = tilt
        if tilt >= POUR_ANGLE and np.hypot(*(m[:2] - tu.data.xpos[t_body][:2])) < footprint:
            over[0] = True
    tu.arm.step_hooks.append(watch)
    try:
        motion = _carry_over(tu, obj, tobj, start_pose, plan[0])
        if motion.ok and np.max(np.abs(tu.arm.q - plan[0])) > CARRY_JUMP:
            # The carry arrived on another IK branch than the plan's: the tilt is planned
            # again from here (this start's shallower tilts too: the branch may not reach
            # the deepest), or the first way-point would swing the container over.
            top_now, option, lift, setback_now = attempts[k]
            for top_again in [t for t in tilts if t <= top_now]:
                again, _ = planned(top_again, option, lift, setback_now)
                if again is not None and np.max(np.abs(tu.arm.q - again[2][0])) <= CARRY_JUMP:
                    d, axis, plan, top, angles, poses, goal, setback = again
                    aim = goal - STREAM_LEAD * d
                    break
        if motion.ok:
            # One continuous tilt up to where the liquid would start to leave: a friction
            # grip creeps under a held load, so the turn does not stop at every way-point.
            ahead = [q for q, ang in zip(plan[1:], angles) if ang <= POUR_SERVO_FROM]
            motion = tu.arm.sweep(plan[:1] + ahead)
        # Servoed from the measured pose whatever the open-loop part left (a residual
        # joint error included), at the target where it is now (the carried container
        # can brush it on the way and push it by centimetres).
        _servo_pour(tu, s_body, s_cav, axis, aim + nudge(), top, POUR_SERVO_TRIES)
        waited = 0.0
        while waited < POUR_HOLD and liquid is not None and liquid.inside(tu.world, obj):
            tu.arm.wait(POUR_HOLD_CHECK)
            waited += POUR_HOLD_CHECK
            _servo_pour(tu, s_body, s_cav, axis, aim + nudge(), top, 1)
        tu.arm.wait(0.5 if liquid is not None else POUR_HOLD)
        # Tilt back halfway about the lip (what still drips, drips into the target).
        lip_now = _lip(tu, s_body, s_cav)[1]
        back = tu.arm.solve_ik(*tcp_for(tu.arm, lip_now, lip_now, rotation(axis, -0.5 * top)),
                               q_start=tu.arm.q, restarts=0)
        tu.arm.sweep([back] if back is not None else plan[::-1][:len(plan) // 2 + 1],
                     scale=0.4)
    finally:
        tu.arm.step_hooks.remove(watch)
    tu.arm.wait(0.5)
    held = tu.arm.fingers_touching(tu.world.part_geoms(*tu.prim.held)) >= 2
    details = {"max_tilt_deg": math.degrees(max_tilt[0]), "mouth_over_target": over[0],
               "setback": setback}
    what = (f"tilted {math.degrees(max_tilt[0]):.0f} deg (pouring angle "
            f"{math.degrees(POUR_ANGLE):.0f}), mouth {'over' if over[0] else 'not over'} "
            f"{tpart}({tobj})")
    if not held:
        tu.prim.held = None
        return Result("pourWith", False, f"{label}: {obj} slipped out of the hand; {what}",
                      details)
    ok = max_tilt[0] >= POUR_ANGLE and over[0]
    if liquid is not None:
        n = len(liquid.bodies)
        landed = liquid.inside(tu.world, tobj) - before
        details.update(drops=n, landed=landed)
        ok = ok and landed >= POUR_FRACTION * n
        what += f", {landed} of {n} drops in {tobj}"
    else:
        what += " (no liquid simulated: motion checked only)"
    if not motion.ok:       # the check above is what counts; say the arm lagged
        what += f" ({motion.reason})"
    return Result("pourWith", ok, f"{label}: {what}", details)


def _carry_over(tu: ToolUse, obj: str, tobj: str, start_pose, q_start):
    """Carry the held ``obj`` upright to the pour's start (``start_pose`` = (name, tcp
    position, rotation), joints ``q_start``) without sweeping it through the target: up
    in a line until its lowest point clears the target's top by ``POUR_CLEAR``, a free
    move to above the start at that height (a straight line where the arm can draw one,
    else a joint move), down in a line to the start. Carried gently: frictionless drops
    slosh out of an open container at the arm's full joint speed."""
    held = tu.points(tu.world.body_geoms(obj))
    clear = float(tu.points(tu.world.body_geoms(tobj))[:, 2].max()) + POUR_CLEAR
    pos, rot = tu.arm.tcp_pose()
    rise = max(0.0, clear - float(held[:, 2].min()))
    if rise > 0:
        motion = tu.arm.move_line(pos + [0, 0, rise], rot, speed=0.08, what="lift clear")
        if not motion.ok:
            return motion
    _, start, start_rot = start_pose
    low_at_start = float(held[:, 2].min()) + (start[2] - pos[2])
    above = start + [0, 0, max(0.0, clear - low_at_start)]
    # Upright all the way: a free joint move between two upright poses can swing the
    # container through a tilt on the way, and the liquid leaves.
    path = _upright_path(tu, above, start_rot)
    if path is not None:
        motion = tu.arm.sweep(path, scale=0.5)
        if motion.ok and above[2] > start[2] + 1e-3:
            motion = tu.arm.move_line(start, start_rot, speed=0.06, what="pour start")
        return motion
    # Where the arm cannot draw that line: a free joint move above the start, from as high
    # as its straight joint path needs to keep the arm and what it holds off everything
    # (the target too: swept through, it is pushed away), then down in a line.
    held_geoms = tu.prim.held_geoms()
    carried = tu.arm.carried(tu.world.object_body(obj))
    here, seed, q_above = tu.arm.tcp_pose(), q_start, None
    for higher in CARRY_HIGHER:        # each height's joints from the last one's: one branch
        q = tu.arm.solve_ik(above + [0, 0, higher], start_rot, q_start=seed, restarts=0)
        if q is None or np.max(np.abs(q - seed)) > POUR_JUMP:
            break
        seed, q_above = q, q_above if higher else q
        up = tu.arm.plan_line(here[0] + [0, 0, higher], here[1]) if higher else [tu.arm.q]
        if up is None or tu.arm.plan_line(start, start_rot, q) is None or \
                not tu.arm.joint_path_clear(up[-1], q, ignore=held_geoms, carried=carried):
            continue
        if higher:          # the line up just planned, at "lift clear"'s speed
            motion = tu.arm.follow(up, tcp_speed=0.08, tcp_length=higher)
            if not motion.ok:
                return motion
        motion = tu.arm.move_joints(q, speed_scale=0.5)
        if motion.ok:
            motion = tu.arm.move_line(start, start_rot, speed=0.06, what="pour start")
        return motion
    # No clear way found: the straight joint move above the start (its joints found at the
    # first height above), unchecked: the last resort.
    if q_above is None:
        return tu.arm.move_joints(q_start, speed_scale=0.5)
    motion = tu.arm.move_joints(q_above, speed_scale=0.5)
    if motion.ok and above[2] > start[2] + 1e-3:
        motion = tu.arm.move_line(start, start_rot, speed=0.06, what="pour start")
    return motion


def _upright_path(tu: ToolUse, pos, rot):
    """Joint way-points carrying the TCP from where it is to ``pos`` with rotation ``rot``
    along a straight line, turning only about the vertical on the way (so what the hand
    holds upright stays upright), or None when ``rot`` is not the present rotation turned
    about the vertical or the arm cannot follow the line without a branch flip."""
    p0, r0 = tu.arm.tcp_pose()
    rel = np.asarray(rot, float) @ r0.T
    if abs(rel[2, 2] - 1.0) > 1e-3:           # not a turn about the vertical
        return None
    yaw = math.atan2(rel[1, 0], rel[0, 0])
    pos = np.asarray(pos, float)
    n = max(1, int(math.ceil(max(np.linalg.norm(pos - p0) / CARRY_SPACING,
                                 abs(yaw) / CARRY_TURN))))
    poses = [(f"carry {i}/{n}", p0 + (pos - p0) * i / n,
              rotation([0.0, 0.0, 1.0], yaw * i / n) @ r0) for i in range(1, n + 1)]
    plan = plan_chain(tu.arm, poses, "carry", jump=CARRY_JUMP)
    return list(plan.joints) if plan.ok else None


def _lip(tu: ToolUse, body: int, cavity: L.Cavity) -> tuple[float, np.ndarray]:
    """(tilt, lip) of a container now: the angle of its axis from the vertical and its
    lowest rim point (where liquid leaves; the rim's middle when upright)."""
    r = tu.data.xmat[body].reshape(3, 3)
    up = r[:, 2]
    centre = tu.data.xpos[body] + r @ [0, 0, cavity.rim]
    down = np.array([0.0, 0.0, -1.0]) + up[2] * up      # −z within the rim's plane
    norm = float(np.linalg.norm(down))
    lip = centre + (cavity.radius * down / norm if norm > 1e-6 else 0.0)
    return math.acos(float(np.clip(up[2], -1, 1))), lip


def _servo_pour(tu: ToolUse, body: int, cavity: L.Cavity, axis, aim, top: float,
                tries: int) -> None:
    """Bring the held container's measured lip over ``aim`` and its tilt towards ``top``
    in small corrections (each planned from the pose measured now). The lip may stand up
    to ``POUR_SERVO_RISE`` above ``aim`` (the stream falls on the same spot): where the arm,
    folded near its base, meets itself, the same tilt is reached higher. A correction the
    arm cannot reach is halved, then dropped."""
    for _ in range(tries):
        tilt, lip = _lip(tu, body, cavity)
        more = float(np.clip(top - tilt, 0.0, POUR_SERVO_STEP))
        if more < math.radians(1) and _lip_error(lip, aim) < POUR_SERVO_TOL:
            return
        # On the segment above the aim: the nearest point first, then higher.
        height = float(np.clip(lip[2] - aim[2], 0.0, POUR_SERVO_RISE))
        rises = dict.fromkeys((height, min(POUR_SERVO_RISE, height + 0.5 * POUR_SERVO_RISE),
                               POUR_SERVO_RISE))
        q = None
        for turn, rise in [(t, r) for t in (more, 0.5 * more) for r in rises] + [(0.0, height)]:
            pos, rot = tcp_for(tu.arm, lip, aim + [0.0, 0.0, rise], rotation(axis, turn))
            q = tu.arm.solve_ik(pos, rot, q_start=tu.arm.q, restarts=0)
            if q is not None and np.max(np.abs(q - tu.arm.q)) < POUR_JUMP:
                break
            q = None
        if q is None:
            return
        tu.arm.sweep([q], scale=0.5)


def _lip_error(lip, aim) -> float:
    """How far the lip is from the segment from ``aim`` up ``POUR_SERVO_RISE``."""
    over = float(np.hypot(*(lip[:2] - aim[:2])))
    dz = float(lip[2] - aim[2])
    return math.hypot(over, max(0.0, -dz, dz - POUR_SERVO_RISE))


def _round(tu: ToolUse, obj: str) -> bool:
    """Whether the object looks the same turned about its vertical axis (a bottle):
    its geoms' centres all lie on the body's z axis."""
    body = tu.world.object_body(obj)
    rot = tu.data.xmat[body].reshape(3, 3)
    for g in tu.world.object_geoms(obj):
        local = rot.T @ (tu.data.geom_xpos[g] - tu.data.xpos[body])
        if math.hypot(local[0], local[1]) > 2e-3:
            return False
    return True
