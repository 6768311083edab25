"""Timing a joint path with ruckig: time-optimal, jerk-limited, from rest to rest.

A path is a polyline through joint way-points ``q₀ … q_n`` (a free move has two, a
straight TCP line one per centimetre). It is parametrised by its arc length ``s`` in joint
space (Euclidean), so that on segment k ``q(s) = q_k + (s − s_k)·d_k`` with the unit
direction ``d_k``. Joint j then moves at ``q̇_j = d_kj·ṡ`` (and ``q̈_j = d_kj·s̈``,
``q⃛_j = d_kj·s⃛`` inside a segment), so bounds on the path parameter

    ṡ ≤ min_j v_j / max_k |d_kj|,   s̈ ≤ min_j a_j / max_k |d_kj|,   s⃛ ≤ min_j J_j / max_k |d_kj|

keep every joint within its velocity, acceleration and jerk limits ``v, a, J``; a TCP speed
limit on a line adds ``ṡ ≤ v_tcp · S / L`` (S the joint path's length, L the TCP's). ruckig
(Berscheid & Kröger, "Jerk-limited real-time trajectory generation with arbitrary target
states", RSS 2021) computes the time-optimal profile of ``s`` from 0 to S under those
bounds; :class:`PathTiming` samples it.
"""
from __future__ import annotations

import bisect
from dataclasses import dataclass

import numpy as np
import ruckig


@dataclass(frozen=True)
class Limits:
    """Per-joint limits: velocity (rad/s), acceleration (rad/s²), jerk (rad/s³)."""
    velocity: np.ndarray
    acceleration: np.ndarray
    jerk: np.ndarray

    def scaled(self, speed: float) -> "Limits":
        """The same limits with the velocity scaled by ``speed`` (a gentler move)."""
        return Limits(self.velocity * speed, self.acceleration, self.jerk)


class PathTiming:
    """The ruckig-timed motion along one joint path: ``sample(t)`` → (q, q̇)."""

    def __init__(self, points, limits: Limits, tcp_length: float | None = None,
                 tcp_speed: float | None = None):
        qs = np.asarray(points, float)
        steps = np.diff(qs, axis=0)
        lengths = np.linalg.norm(steps, axis=1)
        keep = lengths > 1e-12
        self.start = qs[0]
        self.goal = qs[-1]
        self.dirs = steps[keep] / lengths[keep, None]
        self.bases = qs[:-1][keep]
        self.cum = np.concatenate([[0.0], np.cumsum(lengths[keep])])
        self._cum = self.cum.tolist()
        self.length = float(self.cum[-1])
        if self.length <= 0.0:
            self.duration = 0.0
            return
        reach = np.max(np.abs(self.dirs), axis=0)          # max_k |d_kj| per joint
        moving = reach > 1e-9
        bound = [float(np.min(lim[moving] / reach[moving]))
                 for lim in (limits.velocity, limits.acceleration, limits.jerk)]
        if tcp_speed is not None and tcp_length:
            bound[0] = min(bound[0], tcp_speed * self.length / tcp_length)
        inp = ruckig.InputParameter(1)
        inp.current_position, inp.current_velocity, inp.current_acceleration = [0.0], [0.0], [0.0]
        inp.target_position, inp.target_velocity, inp.target_acceleration = \
            [self.length], [0.0], [0.0]
        inp.max_velocity, inp.max_acceleration, inp.max_jerk = [bound[0]], [bound[1]], [bound[2]]
        self._trajectory = ruckig.Trajectory(1)
        result = ruckig.Ruckig(1).calculate(inp, self._trajectory)
        if result not in (ruckig.Result.Working, ruckig.Result.Finished):
            raise ValueError(f"ruckig could not time the path ({result})")
        self.duration = float(self._trajectory.duration)
        self.path_limits = tuple(bound)

    def speed_at(self, s: float) -> float:
        """The path speed ṡ where the motion reaches arc length ``s`` (s rises
        monotonically from rest to rest, so its time is found by bisection)."""
        if self.length <= 0.0:
            return 0.0
        goal, lo, hi = s, 0.0, self.duration
        for _ in range(40):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if self._trajectory.at_time(mid)[0][0] < goal else (lo, mid)
        return float(self._trajectory.at_time(0.5 * (lo + hi))[1][0])

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Joint position, velocity and acceleration at time ``t`` (at rest on the goal
        after the end; the acceleration is the path's, ``d_k·s̈``)."""
        if self.length <= 0.0 or t >= self.duration:
            zero = np.zeros_like(self.goal)
            return self.goal.copy(), zero, zero
        pos, vel, acc = self._trajectory.at_time(max(t, 0.0))
        s = pos[0]
        k = min(max(bisect.bisect_right(self._cum, s) - 1, 0), len(self.dirs) - 1)
        d = self.dirs[k]
        return self.bases[k] + (s - self._cum[k]) * d, d * vel[0], d * acc[0]
