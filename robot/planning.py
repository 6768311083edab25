"""Planning a primitive's poses before the arm moves: every pose reachable, free of the
world where it must be, every straight line between them feasible.

A plan is a value: :class:`Plan` holds the joint solution of each pose, or the reason the
first one that fails gives ("grasp holdingPart(knife): pre-grasp unreachable at (…)"). The
primitives move only on a plan that is ``ok``, so an unreachable target leaves the arm
where it was.

Held objects move rigidly with the hand, so a wanted pose of a point ``r`` of the held
object (a bottle's lip, a blade's middle) after a turn ``R`` about the TCP gives the TCP's
pose: with ``p₀, R₀`` the TCP now and ``w₀`` the point now, ``R' = R·R₀`` and
``p' = w* − R·(w₀ − p₀)`` (:func:`tcp_for`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Plan:
    """Joint solutions, one per planned pose, and the joint way-points of each planned line
    (None for a line of no length), or the reason the plan failed."""
    joints: tuple = ()
    reason: str = ""
    lines: tuple = ()

    @property
    def ok(self) -> bool:
        return not self.reason


def plan_poses(arm, poses, what: str, held=(), free=(0,), lines=()) -> Plan:
    """Reachability of every ``(name, position, rotation)`` pose of a primitive.

    Poses whose index is in ``free`` must also leave the arm out of contact with the world
    (an IK solution through the table is none), ``held`` (the geoms of what the hand
    carries) excepted; each ``(i, j)`` in ``lines`` must be a feasible straight TCP line
    to pose j from where the arm will be at pose i: the end of the planned line into pose i
    if there is one (lines chained as (0, 1), (1, 2) are moved one after the other, and a
    line's end need not be pose j's own IK solution), else pose i's solution.
    """
    held = frozenset(held)
    joints = []
    for i, (name, pos, rot) in enumerate(poses):
        q = arm.solve_ik(pos, rot)
        if q is None:
            return Plan(tuple(joints), f"{what}: {name} unreachable at "
                                       f"({pos[0]:.3f}, {pos[1]:.3f}, {pos[2]:.3f})")
        joints.append(q)
        if i in free and arm.collides(q, held):
            return Plan(tuple(joints),
                        f"{what}: {name} at ({pos[0]:.3f}, {pos[1]:.3f}, {pos[2]:.3f}) puts "
                        f"the arm into {arm.world.describe(arm.collisions(q, held))}")
    paths, reached = [], {}
    for i, j in lines:
        name, pos, rot = poses[j]
        start_q = reached.get(i, joints[i])
        if np.linalg.norm(np.asarray(pos) - np.asarray(poses[i][1])) < 1e-6:
            paths.append(None)
            reached[j] = start_q
            continue
        path = arm.plan_line(pos, rot, start_q=start_q)
        if path is None:
            return Plan(tuple(joints), f"{what}: {name} unreachable in a straight line from "
                                       f"{_place(poses[i][0])}")
        paths.append(path)
        reached[j] = path[-1]
    return Plan(tuple(joints), lines=tuple(paths))


def _place(name: str) -> str:
    """A pose's name as the place a line starts from: "the pre-grasp", "above the spot"."""
    return name if name.split(" ", 1)[0] in _PREPOSITIONS else f"the {name}"


_PREPOSITIONS = {"above", "over", "on", "inside", "below", "under", "beside", "back"}


def plan_chain(arm, poses, what: str, jump: float = 1.2) -> Plan:
    """IK for a chain of TCP poses: the first from anywhere (a free move there), each next
    one started from the previous solution and at most ``jump`` rad away in every joint (a
    smooth path, no branch flip mid-motion)."""
    joints, q = [], arm.q
    for i, (name, pos, rot) in enumerate(poses):
        nxt = arm.solve_ik(pos, rot, q_start=q, restarts=0)
        if i == 0 and (nxt is None or np.max(np.abs(nxt - q)) > 1.2):
            nxt = arm.solve_ik(pos, rot, q_start=q)
        elif i > 0 and nxt is not None and np.max(np.abs(nxt - q)) > jump:
            nxt = None
        if nxt is None:
            return Plan(tuple(joints), f"{what}: {name} unreachable at "
                                       f"({pos[0]:.3f}, {pos[1]:.3f}, {pos[2]:.3f})")
        joints.append(nxt)
        q = nxt
    return Plan(tuple(joints))


def rotation(axis, angle: float) -> np.ndarray:
    """Rotation matrix about a unit ``axis`` by ``angle`` (Rodrigues)."""
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k


def tcp_for(arm, point_now, point_goal, turn, tcp=None) -> tuple[np.ndarray, np.ndarray]:
    """TCP pose that puts a held point now at ``point_now`` at ``point_goal`` after the held
    object turns by ``turn`` about the TCP (see the module's docstring). ``tcp``: the TCP's
    ``(position, rotation)`` when the point was at ``point_now`` (default: the TCP now)."""
    p0, r0 = arm.tcp_pose() if tcp is None else tcp
    rel = np.asarray(point_now, float) - p0
    return np.asarray(point_goal, float) - turn @ rel, turn @ r0
