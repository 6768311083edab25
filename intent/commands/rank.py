"""``intent rank SCENE.json [--profile P] [--mode task|action]``: ranked candidates (SPEC §8).

Thin: the Reasoner compiles the scene and the modules of :mod:`intent.reasoning` rank.
"""
from __future__ import annotations

import json

HELP = "rank the candidates for a scene (tasks or part-actions)"
MODES = ("task", "action")


def add_arguments(parser) -> None:
    parser.add_argument("scene", metavar="SCENE.json", help="scene file (SPEC §8)")
    parser.add_argument("--profile", metavar="P", default=None,
                        help="a user profile: its learned habits replace the class priors")
    parser.add_argument("--mode", choices=MODES, default="task",
                        help="task: the focus group's tasks by OT marginal; action: "
                             "part-action atoms by OA marginal (default: task)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the tie-breaking RNG")


def _describe(c: dict) -> str:
    if "steps" in c:
        return ", ".join(f"{s['action']} {s['part']}({s['object']})" for s in c["steps"])
    return f"{c['task']} {'+'.join(c['objects'])}"


def run(args) -> int:
    from intent.reasoner import Reasoner

    reasoner = Reasoner(logic=args.logic, profile=args.profile, seed=args.seed)
    scene = reasoner.load_scene(args.scene)
    candidates = reasoner.rank(scene, mode=args.mode)
    if args.json:
        print(json.dumps({"candidates": candidates}, indent=2))
    else:
        for c in candidates:
            print(f"{c['rank']:3d}. {_describe(c)}  p={c['p']:.4f}")
    return 0
