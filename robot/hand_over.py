"""``handOver``: bring the held object to the user, the rest of it towards them.

The hand-over pose is in front of the user (who sits at −y beside the arm's base), at chest
height, within easy reach of their hand. The held object is turned about the vertical so
that the rest of it (a knife's handle, when it was grasped by the blade) faces the user.

The check: the object reaches the pose (within 3 cm), is still held by ≥ 2 fingers on the
grasped part, turned < 10° in the hand on the way, with the rest of it towards the user
(cos > 0.7 between the direction to its centre and the direction to the user) when the
rest lies off the grip; a rest above or below the grip (a bottle's neck over the body the
hand holds) has no side to face.
"""
from __future__ import annotations

import math

import numpy as np

from robot import control as C
from robot import parts as P
from robot.primitives import Primitives, Result

HANDOVER_POS = np.array([0.20, -0.30, 0.98])   # m
USER_POS = np.array([-0.30, -0.45])           # m: the user's chest, seen from above
HANDOVER_TURN = 10.0       # deg the object may turn in the hand on the way to the user
# m: the rest of the object lies off the grip (seen from above) by more than this, or it
# has no side to turn towards the user
REST_OFFSET = 0.02


def hand_over(p: Primitives) -> Result:
    """Bring the held object to the user: in front of them, rest of it facing them."""
    if p.held is None:
        return Result("handOver", False, "hand-over: nothing in the hand")
    obj, part = p.held
    geoms = p.world.part_geoms(obj, part)
    p.arm.allowed = p.held_geoms()
    tcp, rot = p.arm.tcp_pose()
    toward = USER_POS - HANDOVER_POS[:2]
    toward /= np.linalg.norm(toward)
    rest = [g for g in p.world.body_geoms(obj) if g not in set(geoms)]
    target_rot = rot
    # The rest of the object has a side to face the user only when it lies off the grip
    # (a knife's handle beyond the blade); above or below it (a bottle held by its body,
    # the neck on top) it faces no way in particular.
    sided = False
    if rest:
        rest_c = P.points_of(p.model, p.data, rest).mean(axis=0)
        v = rest_c[:2] - tcp[:2]
        sided = bool(np.linalg.norm(v) > REST_OFFSET)
        if sided:
            yaw = math.atan2(toward[1], toward[0]) - math.atan2(v[1], v[0])
            target_rot = _yaw(yaw) @ rot
    candidates = [target_rot]
    if target_rot is not rot:
        candidates.append(rot)        # reachable without turning? then report that
    if not sided:
        # No side to face the user: any turn of the hand about the vertical will do.
        candidates += [_yaw(k * math.pi / 4) @ rot for k in (1, -1, 2, -2, 3, -3, 4)]
    q = None
    for cand in candidates:
        q = p.arm.solve_ik(HANDOVER_POS, cand)
        if q is not None:
            target_rot = cand
            break
    if q is None:
        return Result("handOver", False, "hand-over pose unreachable at "
                                         f"({HANDOVER_POS[0]:.2f}, {HANDOVER_POS[1]:.2f}, "
                                         f"{HANDOVER_POS[2]:.2f})")
    in_hand0 = rot.T @ p.world.object_pose(obj)[1]
    lift = tcp + [0, 0, 0.05]
    p.arm.move_line(lift, rot, speed=0.08, what="lift")
    # The straight joint path there can fold the arm onto itself or sweep the held object
    # through the table (from a grasp taken from the side the wrist turns far): then by
    # way of the home pose, if both legs are clear.
    motion = p.arm.move_joints_clear(q, ignore=p.held_geoms(), speed_scale=0.6,
                                     carried=p.arm.carried(p.world.object_body(obj)))
    p.arm.wait(0.5)
    on_part = p.arm.fingers_touching(geoms)
    reached = float(np.linalg.norm(p.arm.tcp_pose()[0] - HANDOVER_POS))
    facing = None
    if sided:
        rest_c = P.points_of(p.model, p.data, rest).mean(axis=0)
        v = rest_c[:2] - p.arm.tcp_pose()[0][:2]
        facing = float(v @ toward / max(np.linalg.norm(v), 1e-9))
    in_hand1 = p.arm.tcp_pose()[1].T @ p.world.object_pose(obj)[1]
    turned_in_hand = math.degrees(C.rotation_angle(in_hand0.T @ in_hand1))
    details = {"fingers_on_part": on_part, "pose_error": reached, "facing": facing,
               "turned_in_hand_deg": turned_in_hand}
    if turned_in_hand > HANDOVER_TURN:
        return Result("handOver", False, f"hand-over: {obj} turned {turned_in_hand:.0f} deg "
                                         f"in the hand on the way", details)
    if on_part < 2:
        return Result("handOver", False, f"hand-over: {obj} no longer held by {part} "
                                         f"({on_part} finger(s))", details)
    if not motion.ok or reached > 0.03:
        return Result("handOver", False, f"hand-over: pose missed by {reached * 100:.1f} cm"
                      + ("" if motion.ok else f" ({motion.reason})"),
                      details)
    if facing is not None and facing < 0.7:
        return Result("handOver", False, f"hand-over: the rest of {obj} does not face the "
                                         f"user (cos {facing:.2f})", details)
    turned = "" if facing is None else f", the rest of {obj} towards the user"
    return Result("handOver", True, f"hand-over: {obj} held by {part} in front of the "
                                    f"user{turned}", details)


def _yaw(angle: float) -> np.ndarray:
    """Rotation about the world's vertical by ``angle``."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
