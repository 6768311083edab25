"""Offscreen pictures of executions, for the docs: ``python -m robot.snapshots DIR``.

Each picture runs one short sequence through :class:`robot.executor.Executor` on a seeded
world and renders the end state (MuJoCo's EGL/OSMesa offscreen renderer; set
``MUJOCO_GL=egl``). The scenes are an experiment configuration for the pictures, so they
may name objects.
"""
from __future__ import annotations

import sys
from pathlib import Path

import mujoco
import numpy as np

from robot import executor as E
from robot import world as W


# name: (objects, seed, steps as (action, object, part, target), camera: fixed name or (lookat, distance, azimuth, elevation)
# of a free camera)
SCENES = {
    "robot_grasp_knife_handle": (("knife", "mug", "remote"), 0,
                                 [("grasp", "knife", "holdingPart", None)], "knife"),
    "robot_pass_knife_blade": (("knife",), 1, [("grasp", "knife", "cuttingPart", None),
                                               ("handOver", "knife", None, None)],
                               ((0.15, -0.30, 0.92), 0.75, 110.0, -20.0)),
    "robot_press_remote": (("remote", "cup"), 0, [("press", "remote", "buttonPart", None)],
                           "remote"),
    "robot_push_chair": (("chair",), 0, [("push", "chair", "supportingPart", None)],
                         ((0.10, 0.60, 0.50), 1.3, 20.0, -15.0)),
    "robot_grasp_mug_handle": (("mug",), 2, [("grasp", "mug", "holdingPart", None)], "mug"),
    "robot_grasp_bottle_side": (("bottle",), 0, [("grasp", "bottle", "containingPart", None)],
                                "bottle"),
    "robot_place_knife_table": (("knife", "table", "can"), 3,
                                [("grasp", "knife", "holdingPart", None),
                                 ("placeOn", "knife", None, ("table", "supportingPart"))],
                                "overhead"),
}


def render(world: W.World, camera, size=(480, 640)) -> np.ndarray:
    """RGB image of the world's current state from a named camera, a free camera looking at
    an object (``camera`` = object name) or ``(lookat, distance, azimuth, elevation)``."""
    renderer = mujoco.Renderer(world.model, size[0], size[1])
    try:
        if isinstance(camera, str) and camera in world.camera_names:
            renderer.update_scene(world.data, camera=camera)
        else:
            cam = mujoco.MjvCamera()
            if isinstance(camera, str):
                lookat = world.data.xpos[world.object_body(camera)] + [0, 0, 0.08]
                camera = (lookat, 0.75, 215.0, -28.0)
            cam.lookat[:] = camera[0]
            cam.distance, cam.azimuth, cam.elevation = camera[1:]
            renderer.update_scene(world.data, camera=cam)
        return renderer.render().copy()
    finally:
        renderer.close()


def main(out_dir: str) -> int:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    for name, (objects, seed, steps, camera) in SCENES.items():
        world = W.build_world(objects=objects, seed=seed)
        results = E.Executor(world, seed=seed).run(steps)
        image = render(world, camera)
        plt.imsave(out / f"{name}.png", image)
        verdict = "; ".join(f"{r['action']}: {'ok' if r['success'] else 'FAILED'}"
                            for r in results)
        print(f"{name}.png  {verdict}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "docs/images"))
