"""``scoopWith``: draw the held scoop through a container's contents and lift it out; on a
target with no cavity (the table by default) slide it along the surface.

The check (SPEC §10): the scooping part goes below the container's rim, inside its cavity,
moves ≥ ``SCOOP_PASS`` through it, and comes out with ≥ 1 drop when the container had drops;
on a surface with no cavity it slides ≥ ``SCOOP_PASS`` along it touching. A pass that comes
out empty is drawn again, up to ``SCOOP_PASSES`` in all; the last pass is the one judged.
A pass heads for the contents, else for the next of eight headings 45° apart whose poses
plan, and also for the next when no straight line goes down into the container from where
the arm came above it.
"""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from robot import liquid as L
from robot import parts as P
from robot.planning import plan_poses, rotation, tcp_for
from robot.primitives import Result
from robot.strokes import CUT_TILT, strokes, to_surface, tool_frame
from robot.tool_use import ToolUse

SCOOP_PASS = 0.03                 # m of the scooping part's path inside the cavity
# Dipped front-down this far the scoop's open top faces its heading: drawn forward along
# the floor it gathers what it meets over its front edge (the handle rises clear of the rim).
SCOOP_DIP = math.radians(90)
# m from the dipped scoop's lowest point to the floor, commanded below it: under the load of
# the draw the arm lags up by 1-3 mm, and a front edge off the floor lets the drops slip
# under it instead of climbing on; the grip and the bowl give
SCOOP_GAP = -0.0015
SCOOP_MARGIN = 0.006              # m kept from the container's wall
# m its front edge's corners are driven past the far wall: a 4 cm straight edge in an 8 cm
# round bowl stands 5 mm off the wall in its middle when its corners touch, which lets drops
# sit outside it; pressed (the bowl and the grip give), the middle closes in and what is
# pushed there jams onto the edge (2 mm short of the wall: 1/4 carried out, this: 7/10)
SCOOP_PRESS = -0.007
SCOOP_SWEEP = 0.015               # m of draw along the floor at the least
# m above the rim the joint-space move ends (by way of home where its straight path would
# touch the world), before the straight line down into the container
SCOOP_ABOVE = 0.04
SCOOP_ENTRY = 0.01                # m: it comes down the last this much on a 45° slant
# Front-down tilt it is carried out at: what it holds rests against its front wall, and the
# handle rises clear of the near rim.
SCOOP_CARRY = math.radians(35)
SCOOP_PASSES = 3                  # passes at most while each comes out with no drop


def scoop_with(tu: ToolUse, obj: str, part: str, target) -> Result:
    """Draw the held scoop through the target container's contents and lift it out; on a
    target with no cavity (the table by default) slide it along the surface."""
    label = f"scoopWith {part}({obj}) → {tu.target_name(target)}"
    failed = tu.not_held("scoopWith", label, obj)
    if failed:
        return failed
    tu.engage(target)
    frame = L.cavity_frame(tu.world, target) if target is not None else "no cavity"
    if isinstance(frame, str):
        return _scoop_surface(tu, label, obj, part, target)
    # A pass that went through the contents and came out empty is drawn again: the drops
    # it pushed about lie elsewhere now, and the next pass heads for where they are.
    for passes in range(1, SCOOP_PASSES + 1):
        result = _scoop_pass(tu, label, obj, part, target, frame)
        if not result.details.get("empty") or tu.prim.held is None:
            break
        frame = L.cavity_frame(tu.world, target)
        if isinstance(frame, str):
            break
    if passes == 1:
        return result
    return replace(result, reason=f"{result.reason} (pass {passes})",
                   details={**result.details, "passes": passes})


def _scoop_pass(tu: ToolUse, label, obj, part, target, frame) -> Result:
    """One pass of the held scoop through the container's cavity and out (the module's
    check); ``details["empty"]`` when it went through cleanly and brought no drop out."""
    cavity, t_pos, t_rot = frame
    u, _ = tool_frame(tu, obj, part)
    pts0 = tu.points(tu.world.part_geoms(obj, part))
    c0 = pts0.mean(axis=0)                   # the part's middle: the point placed
    axis_pt = t_pos + t_rot @ [0, 0, cavity.floor]
    floor_z = float(axis_pt[2])
    rim_z = float((t_pos + t_rot @ [0, 0, cavity.rim])[2])
    depth = rim_z - floor_z

    def extents(rot, d):
        """(lead, trail, half width, lowest) of the part turned by ``rot`` about c0."""
        rel = (pts0 - c0) @ rot.T
        across = np.cross([0.0, 0.0, 1.0], d)
        return (float(np.max(rel @ d)), float(np.min(rel @ d)),
                float(np.max(np.abs(rel @ across))), float(np.min(rel[:, 2])))
    # Does the part fit the opening, dipped? Its width against the cavity, and its
    # length along the heading against the chord it sweeps.
    lead, trail, half_w, _ = extents(rotation(np.cross([0.0, 0.0, 1.0], u), SCOOP_DIP), u)
    chord = math.sqrt(max(cavity.radius ** 2 - half_w ** 2, 0.0)) - SCOOP_MARGIN
    sweep = 2 * chord + SCOOP_MARGIN - SCOOP_PRESS - (lead - trail)
    if half_w >= cavity.radius - SCOOP_MARGIN or sweep < SCOOP_SWEEP:
        return Result("scoopWith", False,
                      f"{label}: {part} does not fit the opening of {target[0]} (dipped "
                      f"it is {(lead - trail) * 100:.1f} cm long and "
                      f"{2 * half_w * 100:.1f} cm wide, the cavity's radius is "
                      f"{cavity.radius * 100:.1f} cm)",
                      {"length": lead - trail, "width": 2 * half_w})
    # Drawn towards what the container holds (it lands on the free floor), else radially.
    radial = math.atan2(axis_pt[1], axis_pt[0])
    contents = [lq.positions(tu.data) for lq in tu.liquids.values()]
    contents = np.vstack(contents) if contents else np.zeros((0, 3))
    contents = contents[L.inside_cavity(tu.world, target, contents)] if len(contents) else contents
    if len(contents):
        towards = contents.mean(axis=0)[:2] - axis_pt[:2]
        if np.linalg.norm(towards) > 0.005:
            radial = math.atan2(towards[1], towards[0])
    # The scoop's own long axis (the whole tool's, handle to part): the grip's direction
    # to the part (u) is off it by a few degrees when the handle is held off its middle,
    # and dipped 90° that yaw becomes a roll that lifts one corner of the front edge.
    body = P.part_geometry(tu.model, tu.data, tu.world.body_geoms(obj))
    axis = body.axis[:2]
    if float(axis @ (c0[:2] - body.centre[:2])) < 0:
        axis = -axis
    heading_now = math.atan2(axis[1], axis[0])
    tcp0 = tu.arm.tcp_pose()                 # where the hand held the part at c0
    unplanned = None                         # why the first heading that did not plan failed

    def plans():
        """The headings whose poses plan, in order: (tip_axis, poses, high, the joints
        above the container)."""
        for k in (0, 1, -1, 2, -2, 3, -3, 4):
            plan = heading_plan(k)
            if plan is not None:
                yield plan

    def heading_plan(k):
        nonlocal unplanned
        heading = radial + k * math.pi / 4
        turn = rotation([0, 0, 1.0], heading - heading_now)
        d = np.array([math.cos(heading), math.sin(heading), 0.0])
        tip_axis = np.cross([0.0, 0.0, 1.0], d)
        dip = rotation(tip_axis, SCOOP_DIP) @ turn
        lead, trail, _, low = extents(dip, d)
        # The dipped part's open side faces the heading: its trailing edge starts at one
        # end of the chord, low over the floor; drawn forward, it pushes the contents
        # to the far wall, where its leading edge stops.
        z_dip = floor_z + SCOOP_GAP - low
        start = axis_pt + (-chord - trail) * d
        end = axis_pt + (chord + SCOOP_MARGIN - SCOOP_PRESS - lead) * d
        start[2] = end[2] = z_dip
        # It comes down onto the contents on a slant, forward: an edge pressed straight
        # down onto a frictionless drop's top only pins it; from behind it rolls it on.
        high = start + [0, 0, SCOOP_ENTRY]
        low_pt = start + SCOOP_ENTRY * d
        # Then it turns up about its trailing bottom corner, held on the floor (its front
        # edge rises, what it gathered rolls back into it; a corner raised while turning
        # lets the drops roll out under it), to the carrying tilt, and rises out.
        rel = (pts0 - c0) @ dip.T
        corner = rel[(rel @ d < trail + 0.002) & (rel[:, 2] < low + 0.003)]
        edge_rel = corner.mean(axis=0) if len(corner) else rel[np.argmin(rel[:, 2])]
        edge_now = c0 + dip.T @ edge_rel
        edge_end = end + edge_rel
        poses = [("above the container",
                  *tcp_for(tu.arm, c0, high + [0, 0, depth + SCOOP_ABOVE], dip, tcp0)),
                 ("scoop start", *tcp_for(tu.arm, c0, high, dip, tcp0)),
                 ("on the floor", *tcp_for(tu.arm, c0, low_pt, dip, tcp0)),
                 ("scoop end", *tcp_for(tu.arm, c0, end, dip, tcp0))]
        for f in (0.33, 0.67, 1.0):
            ang = SCOOP_DIP + f * (SCOOP_CARRY - SCOOP_DIP)
            poses.append((f"turn up {math.degrees(ang):.0f} deg",
                          *tcp_for(tu.arm, edge_now, edge_end, rotation(tip_axis, ang) @ turn,
                                   tcp0)))
        poses.append(("lift out", poses[-1][1] + [0, 0, depth + 0.06], poses[-1][2]))
        plan = plan_poses(tu.arm, poses, label, held=tu.prim.held_geoms(), free=())
        if plan.ok:
            return tip_axis, poses, high, plan.joints[0]
        unplanned = unplanned or plan.reason
        return None

    tool = list(tu.world.part_geoms(obj, part))
    held = frozenset(tu.world.body_geoms(obj))
    others = frozenset(range(tu.model.ngeom)) - held - tu.arm.robot_geoms
    liquid = next((lq for lq in tu.liquids.values() if lq.inside(tu.world, target[0])),
                  None)
    track = {"path": 0.0, "last": None}

    def hook():
        # Path length of the part's centre inside the cavity: in, through, out.
        c = tu.data.geom_xpos[tool].mean(axis=0)
        if L.inside_cavity(tu.world, target, [c])[0]:
            if track["last"] is not None:
                track["path"] += float(np.linalg.norm(c - track["last"]))
            track["last"] = c
        else:
            track["last"] = None
    tu.arm.step_hooks.append(hook)
    try:
        motion, tip_axis = None, None
        carried = tu.arm.carried(tu.world.object_body(obj))
        for tip_axis, poses, high, q_above in plans():
            # A straight joint move there can sweep the dipping scoop through the container
            # (it pushed the bowl 4-6 cm): by way of home where it would touch.
            motion = tu.arm.move_joints_clear(q_above, ignore=held, carried=carried)
            if not motion.ok:
                break
            # The dip may have turned the scoop in the grip: the rest of the path is
            # shifted by where its part's middle is now against where it was meant to be.
            miss = (high + [0, 0, depth + SCOOP_ABOVE]) - \
                tu.points(tu.world.part_geoms(obj, part)).mean(axis=0)
            poses = poses[:1] + [(n, p + miss, r) for n, p, r in poses[1:]]
            motion = tu.arm.move_line(poses[1][1], poses[1][2], speed=0.05,
                                      what="into the container",
                                      guard=lambda: tu.arm.hand_touches(others))
            if not motion.unplanned:
                break
            # No straight line down from the branch the arm came above the container on:
            # nothing has gone into it yet, so the next heading is tried.
        if motion is None:
            return Result("scoopWith", False, unplanned)
        if motion.ok and not motion.stopped_by_guard:
            motion = tu.arm.move_line(poses[2][1], poses[2][2], speed=0.02,
                                      what="onto the floor")
            motion = tu.arm.move_line(poses[3][1], poses[3][2], speed=0.03,
                                      what="through the contents")
            qs, q = [], tu.arm.q
            for pose in poses[4:7]:
                q = None if q is None else tu.arm.solve_ik(pose[1], pose[2], q_start=q,
                                                           restarts=0)
                qs.append(q)
            if q is not None:
                tu.arm.sweep(qs, scale=0.3)
            motion = tu.arm.move_line(poses[7][1], poses[7][2], speed=0.05,
                                      what="lift out")
            if not motion.ok and not motion.stopped_by_guard:    # no straight line up
                motion = tu.arm.move_to(poses[7][1], poses[7][2], what="lift out")
    finally:
        tu.arm.step_hooks.remove(hook)
    tu.arm.wait(0.5)
    passed = track["path"]
    details = {"passed_m": passed}
    text = (f"{part} went {passed * 100:.1f} cm in and out of the cavity of {target[0]} "
            f"(need {SCOOP_PASS * 100:.0f} cm)")
    ok = passed >= SCOOP_PASS
    if liquid is not None:
        carried = _drops_in(tu, obj, part, liquid)
        details["carried"] = carried
        text += f", came out with {carried} drop(s)"
        ok = ok and carried >= 1
        details["empty"] = carried == 0 and passed >= SCOOP_PASS and motion.ok \
            and not motion.stopped_by_guard
        if details["empty"]:        # turned level again, as it was held for this pass
            pos, rot = tu.arm.tcp_pose()
            tu.arm.move_to(pos, rotation(tip_axis, -SCOOP_CARRY) @ rot, what="level again")
    if motion.stopped_by_guard:
        ok = False
        text += f"; the hand hit {tu.world.describe(tu.arm.touched() - held)}"
    elif not motion.ok:
        ok = False
        text += f"; {motion.reason}"
    return tu.finish("scoopWith", label, ok, text, details, obj)


def _drops_in(tu: ToolUse, obj: str, part: str, liquid: L.Liquid) -> int:
    """Drops resting in the tool part: inside its geoms' box in the object's frame,
    up to a drop's diameter above its floor."""
    body = tu.world.object_body(obj)
    pos, rot = tu.data.xpos[body], tu.data.xmat[body].reshape(3, 3)
    local = (tu.points(tu.world.part_geoms(obj, part)) - pos) @ rot
    lo, hi = local.min(axis=0), local.max(axis=0)
    drops = (liquid.positions(tu.data) - pos) @ rot
    inside = np.all((drops > lo - 0.002) & (drops < hi + [0.002, 0.002, 2 * liquid.radius]),
                    axis=1)
    return int(inside.sum())


def _scoop_surface(tu: ToolUse, label, obj, part, target) -> Result:
    failed, frame = to_surface(tu, "scoopWith", label, obj, part, target, CUT_TILT)
    if failed:
        return failed
    lengths, reason = strokes(tu, obj, part, target, [0.06 * frame.u, -0.06 * frame.u],
                              frame.rot, label)
    best = max(lengths or [0.0])
    ok = best >= SCOOP_PASS and not reason
    text = (f"no cavity: {part} slid {best * 100:.1f} cm along "
            f"{tu.target_name(target)} in contact (need {SCOOP_PASS * 100:.0f} cm)")
    if reason:
        text += f"; {reason}"
    return tu.finish("scoopWith", label, ok, text, {"strokes_m": lengths}, obj)
