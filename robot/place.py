"""``placeOn(dest)``: put the held object down on a destination part, or on the default
place (SPEC §4's "the robot's own free place on its table").

The way: over a free spot of the destination (:func:`free_spot`), straight down until the
held object touches something, open, retreat. A destination below the table top (a chair
seat) is reached from over the table's height so the free move cannot sweep through the
table's edge.

The check (SPEC §10): the released object rests on the destination part's geoms (contact
between them), not touching the robot, and moves < 5 mm over 1 s.
"""
from __future__ import annotations

import numpy as np

from robot import parts as P
from robot import world as W
from robot.contacts import touched_by, touching
from robot.placement import TABLE_REGION
from robot.planning import plan_poses
from robot.primitives import APPROACH, HOLD_TIME, LOADED_TOLERANCE, Primitives, Result

REST_LIMIT = 0.005         # m an object placed may still move over 1 s
FREE_RADIUS = 0.11         # m kept free around the spot chosen
# The default place's preferred spot: in front of the arm, on the user's side (x, y in m).
DEFAULT_SPOT = (0.40, -0.15)


def place_on(p: Primitives, dest: tuple[str, str] | None = None) -> Result:
    """Put the held object down on ``dest`` = (object, part), or on the default place."""
    where = "the default place" if dest is None else f"{dest[1]}({dest[0]})"
    name = f"placeOn {where}"
    if p.held is None:
        return Result("placeOn", False, f"{name}: nothing in the hand to place")
    obj, _ = p.held
    if dest is not None and dest[0] == obj:
        return Result("placeOn", False, f"{name}: cannot place {obj} on itself")
    held_geoms = p.world.body_geoms(obj)
    if dest is None:
        dest_geoms = (p.world.table_geom,)
        spot = free_spot(p.world, obj, None)
    else:
        dest_geoms = p.world.part_geoms(*dest)
        spot = free_spot(p.world, obj, dest)
    if spot is None:
        return Result("placeOn", False, f"{name}: no free spot on it")
    p.arm.allowed = p.held_geoms() | frozenset(
        dest_geoms if dest is None else p.world.body_geoms(dest[0]))
    tcp, rot = p.arm.tcp_pose()
    bottom = P.points_of(p.model, p.data, held_geoms)[:, 2].min()
    drop = tcp[2] - bottom                    # TCP height above the object's underside
    target = np.array([spot[0], spot[1], spot[2] + drop + 0.01])
    above = target + [0, 0, APPROACH]
    # A destination below the table top (a chair seat) is reached from over the table's
    # height, straight down, so the joint-space move cannot sweep through the table edge.
    via = np.array([above[0], above[1], max(above[2], p.world.table_top_z + 0.12)])
    plan = plan_poses(p.arm, [("over the spot", via, rot), ("above the spot", above, rot),
                              ("set-down pose", target, rot)], name, held=p.held_geoms(),
                      free=(0, 1), lines=((0, 1), (1, 2)))
    if not plan.ok:
        return Result("placeOn", False, plan.reason)
    # Carrying a load the arm may keep a little joint error; the set-down is guarded. The
    # way over the spot goes by home when the straight joint path would sweep the arm or
    # what it holds through another object.
    motion = p.arm.move_joints_clear(plan.joints[0], ignore=p.held_geoms(),
                                     carried=p.arm.carried(p.world.object_body(obj)),
                                     tolerance=LOADED_TOLERANCE)
    if motion.ok and np.linalg.norm(via - above) > 1e-6:
        motion = p.arm.move_line(above, rot, speed=0.1, tolerance=LOADED_TOLERANCE,
                                 what="above the spot")
    if not motion.ok:
        return Result("placeOn", False, f"{name}: {motion.reason}")
    landing = frozenset(set(range(p.model.ngeom)) - set(held_geoms)
                        - set(p.arm.robot_geoms))
    p.arm.move_line(target - [0, 0, 0.02], rot, speed=0.05,
                    guard=lambda: touching(p.data, held_geoms, landing), what="set-down")
    p.arm.open_hand()
    p.held = None
    p.retreat()
    start = p.world.object_pose(obj)[0]
    p.arm.wait(HOLD_TIME)
    moved = float(np.linalg.norm(p.world.object_pose(obj)[0] - start))
    on_dest = touching(p.data, held_geoms, dest_geoms)
    by_robot = touching(p.data, held_geoms, p.arm.robot_geoms)
    details = {"moved": moved, "on_target": on_dest}
    if not on_dest or moved >= REST_LIMIT or by_robot:
        under = p.world.describe(touched_by(p.data, held_geoms))
        return Result("placeOn", False, f"{name}: {obj} rests on {under}, moved "
                                        f"{moved * 1000:.1f} mm in 1 s", details)
    return Result("placeOn", True, f"{name}: {obj} rests on it, moved "
                                   f"{moved * 1000:.1f} mm in 1 s", details)


def free_spot(world: W.World, obj: str, dest) -> np.ndarray | None:
    """The best of :func:`free_spots`, or None."""
    spots = free_spots(world, obj, dest)
    return spots[0] if spots else None


def free_spots(world: W.World, obj: str, dest) -> list[np.ndarray]:
    """Points on the destination's top surface clear of other objects, best first.

    Candidates: a 12×16 grid over the reachable table region (the default place, or
    the table named as the destination), else a 7×7 grid over the middle 60 % of the
    part. Kept: those farther than FREE_RADIUS from every other object's points. Chosen:
    nearest (0.40, −0.15) m first — in front of the arm, on the user's side — or nearest
    the part's centre first.
    """
    skip = {obj, dest[0] if dest else None}
    other_pts = [P.points_of(world.model, world.data, world.body_geoms(o))
                 for o in world.objects
                 if o not in skip and world.object_body(o) != world.table_body]
    other_xy = np.vstack([pts[:, :2] for pts in other_pts]) if other_pts else np.zeros((0, 2))
    if dest is None or world.object_body(dest[0]) == world.table_body:
        (x0, x1), (y0, y1) = TABLE_REGION
        xs, ys = np.meshgrid(np.linspace(x0, x1, 12), np.linspace(y0, y1, 16))
        cand = np.column_stack([xs.ravel(), ys.ravel()])
        prefer = np.array(DEFAULT_SPOT)
        top = world.table_top_z
    else:
        geo = P.part_geometry(world.model, world.data, world.part_geoms(*dest))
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
    order = np.argsort(np.linalg.norm(cand - prefer, axis=1), kind="stable")
    return [np.array([cand[k][0], cand[k][1], top]) for k in order]
