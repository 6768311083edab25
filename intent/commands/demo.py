"""``intent demo``: the main job on embedded defaults (reasoning part for now)."""
from __future__ import annotations

import argparse
import json

HELP = "run the main job on embedded defaults (scene, proposals, simulated user, figures)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", metavar="DIR", default="demo_out",
                        help="folder for the images and summary.json (default: %(default)s)")
    parser.add_argument("--scene", metavar="JSON", default=None,
                        help="a scene file instead of the embedded knife scene")
    parser.add_argument("--steps", type=int, default=30,
                        help="time-steps of the simulated user session (default: 30)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the simulated user")


def run(args) -> int:
    from pathlib import Path

    from intent.demo import DemoConfig, describe, run_demo
    from intent.errors import IntentError

    if args.steps < 0:
        raise IntentError(f"--steps {args.steps}: must be at least 0")
    scene = None
    if args.scene is not None:
        path = Path(args.scene)
        try:
            scene = json.loads(path.read_text())
        except FileNotFoundError:
            from intent.errors import SceneError
            raise SceneError(f"{path}: no such scene file") from None
        except (OSError, ValueError) as exc:
            from intent.errors import SceneError
            raise SceneError(f"{path}: not a JSON scene ({exc})") from None
    summary = run_demo(DemoConfig(scene=scene, steps=args.steps, seed=args.seed,
                                  logic=args.logic, out=Path(args.out) if args.out else None))
    if args.json:
        print(json.dumps(summary, indent=1))
    else:
        print(describe(summary))
    return 0 if summary["success"] else 1
