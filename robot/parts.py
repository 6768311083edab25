"""Where a functional part is: its points, centre, long axis and extent, from the simulation.

The primitives aim at parts, not at objects, so they need each part's current geometry.
A part is the set of its geoms; each box/cylinder/sphere geom contributes sample points
(a 5×5×5 lattice through a box, rings of points on a cylinder's mantle), transformed to the world
with the geom's current pose. From those points:

* centre c = mean of the points;
* long axis u = principal eigenvector of the xy covariance (the direction the part is
  longest in, seen from above); a round part (eigenvalue ratio < 1.3) has no long axis of
  its own and takes the direction towards the rest of its object, if that is off to one
  side, else the radial direction from the arm's base (the world origin);
* extents along u, across it (v = z × u) and in z.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

_RING = 12      # points per cylinder rim


@dataclass(frozen=True)
class PartGeometry:
    points: np.ndarray        # (n, 3) world points of the part
    centre: np.ndarray        # (3,)
    axis: np.ndarray          # (3,) horizontal unit vector u
    round: bool               # no dominant horizontal direction of its own

    @property
    def top(self) -> float:
        return float(self.points[:, 2].max())

    @property
    def bottom(self) -> float:
        return float(self.points[:, 2].min())

    @property
    def across(self) -> np.ndarray:
        return np.cross([0.0, 0.0, 1.0], self.axis)

    def span(self, direction) -> tuple[float, float]:
        """(min, max) projection of the points on a direction, relative to the centre."""
        proj = (self.points - self.centre) @ np.asarray(direction, float)
        return float(proj.min()), float(proj.max())


def geom_points(model: mujoco.MjModel, data: mujoco.MjData, geom: int) -> np.ndarray:
    """Surface sample points of one geom in the world frame."""
    size = model.geom_size[geom]
    kind = mujoco.mjtGeom(int(model.geom_type[geom]))
    if kind == mujoco.mjtGeom.mjGEOM_BOX:
        # A 5×5×5 lattice (corners, edges, faces, inside): a long blade's middle counts.
        ticks = np.linspace(-1.0, 1.0, 5)
        local = np.array([[sx, sy, sz] for sx in ticks for sy in ticks for sz in ticks]) * size
    elif kind in (mujoco.mjtGeom.mjGEOM_CYLINDER, mujoco.mjtGeom.mjGEOM_CAPSULE):
        ang = np.linspace(0, 2 * math.pi, _RING, endpoint=False)
        ring = np.column_stack([size[0] * np.cos(ang), size[0] * np.sin(ang)])
        half = size[1] + (size[0] if kind == mujoco.mjtGeom.mjGEOM_CAPSULE else 0.0)
        local = np.vstack([np.column_stack([ring, np.full(_RING, z)])
                           for z in np.linspace(-half, half, 3)])
    else:
        r = model.geom_rbound[geom] if kind != mujoco.mjtGeom.mjGEOM_SPHERE else size[0]
        local = np.vstack([np.eye(3) * r, -np.eye(3) * r])
    rot = data.geom_xmat[geom].reshape(3, 3)
    return local @ rot.T + data.geom_xpos[geom]


def points_of(model, data, geoms) -> np.ndarray:
    return np.vstack([geom_points(model, data, g) for g in geoms])


def part_geometry(model, data, geoms, rest_geoms=()) -> PartGeometry:
    """Geometry of the part made of ``geoms``; ``rest_geoms`` are its object's other geoms."""
    pts = points_of(model, data, geoms)
    centre = pts.mean(axis=0)
    xy = pts[:, :2] - centre[:2]
    cov = xy.T @ xy / len(xy)
    vals, vecs = np.linalg.eigh(cov)
    axis = np.array([vecs[0, 1], vecs[1, 1], 0.0])
    is_round = vals[1] < 1.3 * max(vals[0], 1e-12)
    if is_round:
        away = np.zeros(2)
        if len(rest_geoms):
            away = points_of(model, data, rest_geoms).mean(axis=0)[:2] - centre[:2]
        if np.linalg.norm(away) < 0.01:   # rest right below/around it: radial from the base
            away = centre[:2]
        axis = np.array([away[0], away[1], 0.0])
    axis /= np.linalg.norm(axis)
    return PartGeometry(pts, centre, axis, bool(is_round))
