"""``intent robot-eval --trials N --seed S [--json]``: SPEC §10 success rates and motion in
MuJoCo.

The harness asks the rule base what to try and hands it to ``robot.evaluate`` as data:
which (object, part, action) atoms the OA relations afford for every object the robot
world can stage (grasp, push and press are tried on those), every single-object task the
fusion rules derive for those objects, and the two-object rows of the rows file (default
``robot/assets/pair_rows.csv``), each with its fusion rule's sequence.
"""
from __future__ import annotations

import argparse
import sys

from intent.harness import json_stdout
from robot.actions import MEASURED as PRIMITIVES   # no mujoco import: --help stays fast

HELP = "success rates and motion of the Jaco's primitives and tasks over random placements"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--trials", type=int, default=8,
                        help="trials per primitive and per task row (default: %(default)s)")
    parser.add_argument("--seed", type=int, default=0,
                        help="seed of the first trial's placement (default: %(default)s)")
    parser.add_argument("--primitive", action="append", choices=PRIMITIVES, default=None,
                        help="evaluate only this primitive (repeatable)")
    parser.add_argument("--no-primitives", action="store_true",
                        help="skip the primitives, run only task rows")
    parser.add_argument("--no-tasks", action="store_true", help="skip the whole-task rows")
    parser.add_argument("--task", action="append", default=None, metavar="OBJECTS:TASK",
                        help="run only this task row, e.g. bottle+mug:pourIn (repeatable)")
    parser.add_argument("--rows", default=None, metavar="FILE",
                        help="two-object rows file (CSV 'objects,task'; default: the one "
                             "beside the robot assets)")


def run(args) -> int:
    from robot.errors import RobotError

    if args.trials < 1:
        raise RobotError(f"--trials {args.trials}: must be at least 1")
    try:
        from robot import assets, evaluate, world
    except ModuleNotFoundError as exc:
        if exc.name not in ("robot", "mujoco", "mink", "ruckig"):
            raise
        raise RobotError(f"cannot import {exc.name}: (re)install the package with its robot "
                         "extra (pip install -e '.[robot]')") from None
    from tqdm import tqdm

    from intent.harness import chain
    from intent.harness.sequences import RuleBaseAnswers

    answers = RuleBaseAnswers(args.logic)
    staged = sorted(world.available_objects())
    atoms = answers.afforded(staged)
    rows = []
    if not args.no_tasks:
        rows = answers.staged(answers.single_object_rows(staged)
                              + answers.sequences(assets.pair_rows(args.rows)))
        if args.task:
            keys = {_key(row): row for row in rows}
            unknown = [k for k in args.task if k not in keys]
            if unknown:
                raise RobotError(f"--task {unknown[0]}: no such row (have "
                                 f"{', '.join(sorted(keys))})")
            rows = [keys[k] for k in args.task]
    catalogue = world.available_objects()
    fixed = {_key(row): why for row in rows
             if row[2] and (why := chain.fixed_object_moved(answers.rulebase, catalogue, row[2]))}
    rows = [row for row in rows if _key(row) not in fixed]
    primitives = () if args.no_primitives else tuple(args.primitive or PRIMITIVES)
    bar = tqdm(total=evaluate.trial_count(args.trials, primitives, rows), unit="trial",
               desc="robot-eval", file=sys.stderr, disable=args.json or None, leave=False)

    def progress(label: str) -> None:
        bar.set_postfix_str(label, refresh=False)
        bar.update(1)
    try:
        report = evaluate.run(trials=args.trials, seed=args.seed, primitives=primitives,
                              atoms=atoms, task_rows=rows, skipped_tasks=fixed,
                              progress=progress)
    finally:
        bar.close()
    if args.json:
        json_stdout.emit(report, indent=1)
        return 0
    _print(report, args)
    return 0


def _key(row) -> str:
    """A task row's key, ``objects:task`` (``bottle+mug:pourOut``), as ``--task`` names it."""
    return f"{'+'.join(row[0])}:{row[1]}"


def _print(report, args) -> None:
    print(f"robot-eval: {args.trials} trials each, seeds {args.seed}..{args.seed + args.trials - 1}")
    print(f"{'':36s} {'success':>14s} {'median s':>9s} {'peak rad/s':>10s} "
          f"{'peak rad/s3':>11s}  off-target contacts")
    print("primitives:")
    for name, t in report["primitives"].items():
        extra = f"  (set-up grasp failed {t['setup_failures']}x)" if t.get("setup_failures") else ""
        print(f"  {name:34s} {_rate(t)} {_motion(t)}{extra}")
        for key, sub in t["by_target"].items():
            print(f"      {key:30s} {sub['successes']:3d}/{sub['trials']:<3d}")
    for atom, why in report.get("not_tried", {}).items():
        print(f"  {atom:34s} not tried: {why}")
    print("tasks:")
    for key, t in report["tasks"].items():
        print(f"  {key:34s} {_rate(t)} {_motion(t)}")
    for key, why in report["skipped_tasks"].items():
        print(f"  {key:34s} not run: {why}")
    print(f"real-time factor: {report['realtime_factor']:.1f} "
          f"({report['sim_seconds']:.0f} s simulated in {report['wall_seconds']:.0f} s)")


def _rate(t) -> str:
    if not t["trials"]:
        return f"{'-':>14s}"
    return f"{t['successes']:3d}/{t['trials']:<3d} {100 * t['successes'] / t['trials']:5.1f} %"


def _motion(t) -> str:
    m = t.get("motion")
    if not m or m["median_sim_seconds"] is None:
        return ""
    touched = ", ".join(f"{name} x{n}" for name, n in sorted(m["off_target_contacts"].items()))
    return (f"{m['median_sim_seconds']:9.1f} {m['peak_joint_speed']:10.2f} "
            f"{m['peak_joint_jerk']:11.0f}  {touched or '0'}")
