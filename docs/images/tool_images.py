"""Pictures of the tool-use actions for docs/robot.md ("Tool use").

PYTHONPATH=. MUJOCO_GL=egl .venv/bin/python docs/images/tool_images.py docs/images [NAME ...]
"""
import sys
from pathlib import Path

import mujoco
from PIL import Image

from robot import liquid as L
from robot.control import Arm
from robot.primitives import Primitives
from robot.tool_use import ToolUse

# name: (objects, liquid, seed, tool, action, part, target, capture time after the action
# starts (s) or None for the end state, camera (lookat offset from the tool, distance,
# azimuth, elevation))
SCENES = {
    "tool_pour_bottle_mug": (("bottle", "mug"), {"bottle": 12}, 1, "bottle", "pourWith",
                             "containingPart", ("mug", "containingPart"), 6.4, "mug"),
    "tool_cut_knife_table": (("knife", "table"), {}, 0, "knife", "cutWith", "cuttingPart",
                             ("table", "supportingPart"), 3.2, "knife"),
    "tool_pound_hammer": (("hammer",), {}, 0, "hammer", "poundWith", "poundingPart", None,
                          4.0, "hammer"),
    "tool_brush_toothbrush": (("toothbrush",), {}, 0, "toothbrush", "brushWith",
                              "brushingPart", None, 4.0, "toothbrush"),
    "tool_scoop_table": (("scoop",), {}, 0, "scoop", "scoopWith", "scoopingPart", None, 3.5,
                         "scoop"),
    "tool_insert_bottle_mug": (("bottle", "mug"), {}, 0, "bottle", "insertInTo", None,
                               ("mug", "containingPart"), None, "mug"),
    "tool_scoop_bowl": (("scoop", "bowl"), {"bowl": 12}, 2, "scoop", "scoopWith",
                        "scoopingPart", ("bowl", "containingPart"), None, "scoop"),
}


# name: (distance, azimuth, elevation[, height of the look-at point above the focus])
VIEW = {"tool_pour_bottle_mug": (0.7, 250.0, -8.0, 0.16),
        "tool_scoop_bowl": (0.35, 200.0, -45.0, -0.02),
        "tool_cut_knife_table": (0.55, 135.0, -12.0),
        "tool_insert_bottle_mug": (0.6, 250.0, -15.0),
        "tool_pound_hammer": (0.5, 120.0, -8.0), "tool_brush_toothbrush": (0.5, 120.0, -8.0),
        "tool_scoop_table": (0.5, 120.0, -8.0)}


def shot(world, renderer, focus, name=""):
    cam = mujoco.MjvCamera()
    view = VIEW.get(name, (0.7, 200.0, -22.0))
    cam.lookat[:] = world.data.xpos[world.object_body(focus)] + [0, 0, (view + (0.08,))[3]]
    cam.distance, cam.azimuth, cam.elevation = view[:3]
    renderer.update_scene(world.data, camera=cam)
    return renderer.render()


def main(out, names=()):
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    for name, (objects, liquid, seed, tool, action, part, target, at, focus) in SCENES.items():
        if names and name not in names:
            continue
        world, liquids = L.build_world(objects, liquid=liquid, seed=seed)
        arm = Arm(world, seed=seed)
        prims = Primitives(arm)
        use = ToolUse(prims, liquids)
        assert prims.grasp(tool, "holdingPart").success
        renderer = mujoco.Renderer(world.model, 480, 640)
        frame = {}
        start = world.data.time
        if at is not None:
            def hook():
                pouring = tool in liquids and liquids[tool].inside(world, tool) <= 8
                if "img" not in frame and (world.data.time - start >= at if not liquids
                                           else pouring):
                    frame["img"] = shot(world, renderer, focus, name)
            arm.step_hooks.append(hook)
        result = use.run(action, tool, part, target)
        print(name, result.success, result.reason)
        img = frame.get("img")
        if img is None:
            img = shot(world, renderer, focus, name)
        Image.fromarray(img).save(out / f"{name}.png")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2:])
