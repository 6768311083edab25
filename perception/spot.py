"""Drawing a laser spot onto a rendered frame, and the wobbling path of a shaky hand.

MuJoCo does not render a laser pointer, so the spot is composited onto the RGB frame after
rendering, as a camera sees one: an over-exposed core and a coloured glow that falls off as a
Gaussian. With core radius ``r`` and glow width ``s`` (pixels) at distance ``d`` from the
centre, the added light is

    core(d) = clip((r + 0.5 − d), 0, 1)                    (an anti-aliased disc)
    glow(d) = g · exp(−d² / 2s²)

and the pixel becomes ``min(255, rgb + 255·(core·w + glow·c))`` with ``c`` the laser colour
(red or green) and ``w`` a near-white tint of it (the core saturates the sensor).

The wobble of a user with little arm control is a mean-reverting random walk around the aimed
point (an Ornstein–Uhlenbeck process in discrete time):

    p[t+1] = p[t] + k·(aim − p[t]) + σ·ε[t],   ε ~ N(0, I)

with occasional larger jerks, so the spot sometimes leaves the object for a frame or two.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Laser colours a pointer may have, as RGB in [0, 1]; the detector knows only "red or green".
LASER_COLOURS = {"red": (1.0, 0.08, 0.05), "green": (0.1, 1.0, 0.15)}


@dataclass(frozen=True)
class SpotStyle:
    """How one spot looks: colour name, core radius, glow width and glow gain (pixels, 0–1)."""

    colour: str = "red"
    core_radius: float = 2.5
    glow_sigma: float = 4.0
    glow_gain: float = 0.8
    #: 1 = a white over-exposed core, 0 = a core of the pure laser colour.
    core_whiteness: float = 0.7

    @classmethod
    def random(cls, rng: np.random.Generator,
               core_px: tuple[float, float] = (1.8, 3.2)) -> "SpotStyle":
        """A random style with a core radius drawn from ``core_px`` (pixels)."""
        core = rng.uniform(*core_px)
        return cls(colour=str(rng.choice(sorted(LASER_COLOURS))),
                   core_radius=core,
                   glow_sigma=core * rng.uniform(1.4, 2.2),
                   glow_gain=rng.uniform(0.55, 0.95),
                   core_whiteness=rng.uniform(0.45, 0.95))


def draw_spot(image: np.ndarray, centre: tuple[float, float], style: SpotStyle) -> np.ndarray:
    """Return a copy of the ``uint8`` RGB ``image`` with a laser spot at ``centre`` = (x, y)."""
    h, w = image.shape[:2]
    cx, cy = float(centre[0]), float(centre[1])
    reach = int(np.ceil(style.core_radius + 4.0 * style.glow_sigma))
    x0, x1 = max(0, int(cx) - reach), min(w, int(cx) + reach + 2)
    y0, y1 = max(0, int(cy) - reach), min(h, int(cy) + reach + 2)
    out = image.copy()
    if x0 >= x1 or y0 >= y1:
        return out  # the spot is outside the frame: nothing to draw
    yy, xx = np.mgrid[y0:y1, x0:x1].astype(np.float32)
    d = np.hypot(xx - cx, yy - cy)
    core = np.clip(style.core_radius + 0.5 - d, 0.0, 1.0)
    glow = style.glow_gain * np.exp(-(d ** 2) / (2.0 * style.glow_sigma ** 2))
    colour = np.asarray(LASER_COLOURS[style.colour], dtype=np.float32)
    tint = style.core_whiteness + (1.0 - style.core_whiteness) * colour
    light = core[..., None] * tint + glow[..., None] * colour
    patch = out[y0:y1, x0:x1].astype(np.float32) + 255.0 * light
    out[y0:y1, x0:x1] = np.clip(patch, 0, 255).astype(np.uint8)
    return out


def wobble_path(aim: tuple[float, float], n: int, rng: np.random.Generator,
                sigma: float = 1.5, pull: float = 0.5, jerk_p: float = 0.08,
                jerk_sigma: float = 8.0) -> np.ndarray:
    """``n`` spot centres (x, y) wobbling around ``aim`` (see the module docstring)."""
    aim_v = np.asarray(aim, dtype=np.float64)
    path = np.empty((n, 2))
    p = aim_v + rng.normal(0.0, sigma, 2)
    for t in range(n):
        path[t] = p
        step = pull * (aim_v - p) + rng.normal(0.0, sigma, 2)
        if rng.random() < jerk_p:
            step += rng.normal(0.0, jerk_sigma, 2)
        p = p + step
    return path


def random_centre(labels: np.ndarray, rng: np.random.Generator,
                  on_object: bool = True) -> tuple[float, float] | None:
    """A sub-pixel spot centre (x, y) on a random pixel of the ``H×W`` label map: one with a
    label > 0 when ``on_object`` (None if there is none), else any pixel."""
    h, w = labels.shape
    if on_object:
        on = np.flatnonzero(labels.ravel() > 0)
        if not len(on):
            return None
        at = int(rng.choice(on))
    else:
        at = int(rng.integers(h * w))
    return (at % w + rng.uniform(-0.5, 0.5), at // w + rng.uniform(-0.5, 0.5))
