"""``intent e2e-eval``: the whole chain on every scenario row, headless, with a progress bar."""
from __future__ import annotations

import json

from intent.harness import json_stdout, out_dir

HELP = ("the whole chain (world, laser, perception, proposals, a simulated user, the Jaco) "
        "on every scenario row: success, where it broke, proposals, pointings, seconds")


def add_arguments(parser) -> None:
    parser.add_argument("--trials", type=int, default=10, metavar="N",
                        help="trials per row; trial i runs on seed S+i (default: %(default)s)")
    parser.add_argument("--seed", type=int, default=0, metavar="S",
                        help="first trial's seed (default: %(default)s)")
    parser.add_argument("--rows", metavar="FILE", default=None,
                        help="CSV 'objects,task' of the rows to run (default: every stageable "
                             "object's single-object tasks, then robot/assets/pair_rows.csv)")
    parser.add_argument("--out", metavar="DIR", default="e2e_out",
                        help="folder for e2e.json, e2e.md and e2e.png (default: %(default)s)")
    parser.add_argument("--distractors", type=int, default=None, metavar="K",
                        help="other objects on the table per trial (default: 2)")
    parser.add_argument("--only", metavar="TEXT", default=None,
                        help="run only the rows whose key (objects:task) contains TEXT")
    parser.add_argument("--weights", metavar="DIR", default=None,
                        help="perception weights folder (default: the shipped ones)")
    parser.add_argument("--true-perception", action="store_true",
                        help="perception sees exactly the objects pointed at, with their "
                             "ontology parts: the reasoning and the arm alone, in the same "
                             "worlds")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")


def run(args) -> int:
    import os
    import sys
    from pathlib import Path

    if "MUJOCO_GL" not in os.environ and sys.platform.startswith("linux") \
            and not os.environ.get("DISPLAY"):
        os.environ["MUJOCO_GL"] = "egl"
    from intent.errors import IntentError
    from intent.harness import chain
    from intent.harness.e2e import Setting, default_rows, evaluate, read_rows_file
    from intent.harness.e2e.distractors import DISTRACTORS
    from intent.harness.e2e.report import markdown, write
    from intent.reasoner import Reasoner
    from robot.world import available_objects

    if args.trials < 1:
        raise IntentError(f"--trials {args.trials}: must be at least 1")
    distractors = DISTRACTORS if args.distractors is None else args.distractors
    if distractors < 0:
        raise IntentError(f"--distractors {distractors}: must be 0 or more")
    reasoner = Reasoner(args.logic)
    rulebase = reasoner.rulebase
    catalogue = available_objects()
    rows = (read_rows_file(args.rows, rulebase, catalogue, reasoner) if args.rows
            else default_rows(rulebase, reasoner, catalogue))
    if args.only:
        rows = [r for r in rows if args.only in r.key]
        if not rows:
            raise IntentError(f"--only {args.only}: no row's key (objects:task) contains it")
    setting = Setting(trials=args.trials, seed=args.seed, distractors=distractors,
                      weights=args.weights,
                      perception=chain.true_perception if args.true_perception else None)
    out = out_dir.prepare(args.out) if args.out else None
    log = None
    if out is not None:
        # Each trial's record as it finishes (a long run can be read while it goes on).
        log = open(Path(out) / "trials.jsonl", "w", encoding="utf-8")

    def on_trial(row, record):
        if log is not None:
            log.write(json.dumps({"row": row.key, **record}) + "\n")
            log.flush()
    try:
        report = evaluate(rows, setting, rulebase, catalogue, progress=not args.no_progress,
                          on_trial=on_trial)
    finally:
        if log is not None:
            log.close()
    report["rows_file"] = args.rows
    report["true_perception"] = bool(args.true_perception)
    if out is not None:
        write(report, Path(out))
    if args.json:
        json_stdout.emit({k: v for k, v in report.items() if k != "records"}, indent=1)
    else:
        print(markdown(report), end="")
    return 0
