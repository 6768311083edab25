"""Training views drawn like the demo's own: staged rows seen from the user's camera.

Per scene seed (:func:`perception.seeds.staged_training_seeds`): a row drawn uniformly from
:func:`perception.staging.scenario_rows`, staged with two distractors, look-alikes included
(:func:`perception.staging.staged_world`: the world the demo would build, the Jaco in it),
rendered ``renders_per_scene`` times — the first as built (the demo's camera, light and
colours exactly) in ``p_as_built`` of the scenes, the others near it
(:data:`perception.synth.NEAR_BUILT`). From each rendering come one
labelled view per pointed object, in attention order, with the laser about the object's
visible pixel nearest its median point (:func:`perception.synth.median_aim_point`, plus one
position of the hand's wobble, ``laser_frames``' own; the demo's user aims at the deepest
visible pixel, :func:`perception.synth.aim_point`, the same point or near it on most
objects), or, in ``p_anywhere`` of them, on a random pixel of the object deep
enough inside that the core lies on it (a user aims anywhere on an object); plus, in
``p_distractor`` of the scenes, one view with the spot on a distractor (the network must
name what the spot is on, whatever the user meant). The spot looks like the demo's in half
the views and is of random style in the others; the sensor noise likewise (σ = 2, or
uniform in [0, 6]).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from perception.labels import LabelSpace
from perception.spot import SpotStyle, draw_spot, wobble_path
from perception.synth import (NEAR_BUILT, SceneRenderer, SynthConfig, View, add_sensor_noise,
                              demo_spot_style, median_aim_point)


@dataclass(frozen=True)
class StagedConfig:
    """What the staged views draw (module docstring)."""

    p_as_built: float = 0.5
    p_anywhere: float = 0.3
    p_distractor: float = 0.5
    p_demo_style: float = 0.5
    wobble_frames: int = 8
    renders_per_scene: int = 2      # the first as built (or near), the others near built


def render_staged_views(seeds, labels: LabelSpace, synth: SynthConfig = SynthConfig(),
                        config: StagedConfig = StagedConfig(), rows=None, progress=None):
    """Yield :class:`~perception.synth.View` s of staged scenes (module docstring), one
    scene per seed; a seed fixes its row, staging, rendering and spots."""
    from perception.staging import scenario_rows, staged_world

    rows = scenario_rows() if rows is None else list(rows)
    for n, seed in enumerate(seeds):
        rng = np.random.default_rng([int(seed), 41])
        row = rows[int(rng.integers(len(rows)))]
        staging, world = staged_world(row, int(seed))
        with SceneRenderer(world, labels, synth) as renderer:
            for r in range(config.renders_per_scene):
                if r == 0 and rng.random() < config.p_as_built:
                    clean, objects, parts = renderer.render_as_built()
                else:
                    clean, objects, parts = renderer.render_clean(rng, NEAR_BUILT)
                yield from _pointed_views(clean, objects, parts, row, staging, rng, labels,
                                          synth, config)
        if progress is not None:
            progress(n + 1)


def _pointed_views(clean, objects, parts, row, staging, rng, labels, synth, config):
    """The views of one rendering: the spot on each pointed object, and perhaps on a
    distractor (module docstring)."""
    targets = list(row.objects)
    if staging.distractors and rng.random() < config.p_distractor:
        targets.append(staging.distractors[int(rng.integers(len(staging.distractors)))])
    for name in targets:
        mask = objects == labels.object_index(name)
        if mask.sum() < synth.scaled_px(synth.min_target_px):
            continue   # out of the camera's view in this rendering
        view = View(rgb=clean, clean=clean, objects=objects, parts=parts,
                    scene_objects=staging.objects, seed=staging.seed,
                    meta={"row": row.key, "distractors": list(staging.distractors)})
        style = (demo_spot_style(synth) if rng.random() < config.p_demo_style
                 else SpotStyle.random(rng, synth.spot_core_px))
        centre = _spot_centre(mask, rng, style, synth, config)
        view.spot, view.spot_style, view.pointed = centre, style, name
        view.noise_sigma = 2.0 if rng.random() < 0.5 else float(rng.uniform(0.0, 6.0))
        view.rgb = add_sensor_noise(draw_spot(clean, centre, style), rng, view.noise_sigma)
        yield view


def _spot_centre(mask: np.ndarray, rng: np.random.Generator, style: SpotStyle,
                 synth: SynthConfig, config: StagedConfig) -> tuple[float, float]:
    """Where the spot is drawn on an object of visible ``mask`` (module docstring)."""
    import cv2

    if rng.random() < config.p_anywhere:
        r = int(np.ceil(style.core_radius)) + 1
        inner = cv2.erode(mask.astype(np.uint8), cv2.getStructuringElement(
            cv2.MORPH_ELLIPSE, (2 * r + 1, 2 * r + 1)))
        ys, xs = np.nonzero(inner)
        if len(xs):
            i = int(rng.integers(len(xs)))
            return (xs[i] + rng.uniform(-0.4, 0.4), ys[i] + rng.uniform(-0.4, 0.4))
    path = wobble_path(median_aim_point(mask), config.wobble_frames, rng, sigma=0.8 * synth.scale,
                       jerk_p=0.0)
    x, y = path[int(rng.integers(len(path)))]
    return (float(x), float(y))
