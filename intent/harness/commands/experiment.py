"""``intent experiment {habits,timesteps,lr,ablation,replications,all,ways}``: the paper's
experiments (SPEC §6), their replications, and how fast a rule base's ways of a task are
learned."""
from __future__ import annotations

import argparse

from intent.harness import json_stdout, out_dir

HELP = "reproduce the paper's experiments on habit records (SPEC §6)"

EXPERIMENTS = ("habits", "timesteps", "lr", "ablation", "replications", "all", "ways")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("experiment", choices=EXPERIMENTS,
                        help="which experiment (all: every one of the paper's, plus "
                             "report.md; ways: a rule base's tasks with several ways)")
    parser.add_argument("--records", metavar="CSV", action="append", default=[],
                        help="a subject's records (SPEC §6.1); several times = habit "
                             "switching in that order (default: the simulated subjects)")
    parser.add_argument("--out", metavar="DIR", default="results/tmp/experiments",
                        help="folder for the PNG figures, JSON and report "
                             "(default: %(default)s)")
    parser.add_argument("--seed", type=int, default=0,
                        help="seed of the simulated subjects and the tie-breaking")
    parser.add_argument("--rounds", type=int, default=5,
                        help="test rounds per record (default: %(default)s)")
    parser.add_argument("--subjects", type=int, default=3,
                        help="how many simulated subjects, without --records (1-3)")
    parser.add_argument("--records-per-group", type=int, default=110,
                        help="records per group of a simulated subject (default: 110)")
    parser.add_argument("--test-size", type=int, default=10,
                        help="last records of each group kept for testing (default: 10)")
    parser.add_argument("--alpha", type=float, default=0.1,
                        help="Eq. 2 learning rate α (default: %(default)s)")
    parser.add_argument("--order", default="recent-first",
                        choices=("recent-first", "oldest-first"),
                        help="Eq. 2's i = 1: the most recent or the oldest feedback")
    parser.add_argument("--learner", action="append", default=None, metavar="NAME",
                        help="learners to compare with Eq. 2 (default: every registered); "
                             "E3 runs on the default learner in any case")
    parser.add_argument("--policy", default=None, metavar="NAME",
                        help="E3's evidence policy: point (the paper's), reliability, "
                             "yielding, shared, frequencies (default: the reasoning's "
                             "default); the others are reported as E3[NAME]")
    parser.add_argument("--replications", type=int, default=10,
                        help="seeds of the simulated subjects for the replications "
                             "(default: %(default)s)")
    parser.add_argument("--replication-seed", type=int, default=1000, metavar="S",
                        help="the first replication seed (default: %(default)s, declared "
                             "for the final figures; seeds S, S+1, ...)")
    parser.add_argument("--answers", type=int, default=12,
                        help="ways: answers for the task with ways, per run (default: "
                             "%(default)s)")
    parser.add_argument("--between", type=int, default=1,
                        help="ways: answers for the group's other tasks after each "
                             "(default: %(default)s)")
    parser.add_argument("--consistency", type=float, default=1.0, metavar="P",
                        help="ways: the probability that each of the task's answers wants "
                             "the user's way, else another way of the task (default: "
                             "%(default)s, always)")
    parser.add_argument("--seeds", type=int, default=1, metavar="N",
                        help="ways: run seeds --seed, --seed + 1, ... (N of them) and report "
                             "their means (default: %(default)s)")
    parser.add_argument("--no-progress", action="store_true",
                        help="no progress bar on stderr")


def run(args) -> int:
    from pathlib import Path

    from intent.errors import IntentError
    from intent.harness.experiments.run import Config, run_experiment

    for name, value, low in (("--rounds", args.rounds, 1), ("--test-size", args.test_size, 1),
                             ("--replications", args.replications, 1),
                             ("--answers", args.answers, 1), ("--between", args.between, 0),
                             ("--seeds", args.seeds, 1),
                             ("--records-per-group", args.records_per_group, 2)):
        if value < low:
            raise IntentError(f"{name} {value}: must be at least {low}")
    from intent.reasoning.policy import MODES
    if args.policy is not None and args.policy not in MODES:
        raise IntentError(f"--policy {args.policy}: expected one of {', '.join(MODES)}")
    if not 0.0 < args.alpha <= 1.0:
        raise IntentError(f"--alpha {args.alpha}: must be in (0, 1]")
    if not 0.0 <= args.consistency <= 1.0:        # also refuses NaN
        raise IntentError(f"--consistency {args.consistency}: must be in [0, 1]")
    if not args.records and not 1 <= args.subjects <= 3:
        raise IntentError(f"--subjects {args.subjects}: between 1 and 3 are defined")
    if not args.records and args.records_per_group <= args.test_size:
        raise IntentError(f"--records-per-group {args.records_per_group} must exceed "
                          f"--test-size {args.test_size}")
    config = Config(records=[Path(p) for p in args.records], n_subjects=args.subjects,
                    records_per_group=args.records_per_group, seed=args.seed,
                    rounds=args.rounds, test_size=args.test_size, alpha=args.alpha,
                    order=args.order,
                    learners=tuple(args.learner) if args.learner else None,
                    policy=args.policy, replication_seed=args.replication_seed,
                    logic=args.logic, out=out_dir.prepare(args.out) if args.out else None,
                    replications=args.replications, progress=not args.no_progress,
                    ways_answers=args.answers, ways_between=args.between,
                    ways_consistency=args.consistency, ways_seeds=args.seeds)
    result = run_experiment(args.experiment, config)
    if args.json:
        json_stdout.emit(result, indent=1)
        return 0
    print(summarise(args.experiment, result, config.out))
    return 0


def _ms(entry) -> str:
    if not entry or entry.get("mean") is None:
        return "–"
    return f"{entry['mean']:.3f} ± {entry['std']:.3f}"


def summarise(name: str, result: dict, out) -> str:
    """A short human summary of a run (the full numbers are in the JSON and report)."""
    lines = []
    ablation = result.get("ablation") if name == "all" else (
        result if name == "ablation" else None)
    if ablation is not None:
        lines.append(f"{'method':<26} {'single':>18} {'multi':>18}")
        for method, entry in ablation["single"].items():
            lines.append(f"{method:<26} {_ms(entry):>18} "
                         f"{_ms(ablation['multi'].get(method)):>18}")
    timesteps = result.get("timesteps") if name == "all" else (
        result if name == "timesteps" else None)
    if timesteps is not None:
        steps = [str(s) for s in timesteps["steps"]]
        lines.append(f"interactions after {', '.join(steps)} training steps "
                     f"({timesteps['subject']}):")
        for kind in ("single", "multi"):
            for method, by_step in timesteps[kind].items():
                lines.append(f"  {kind:<6} {method:<26} "
                             + "  ".join(_ms(by_step.get(s)) for s in steps))
    if name == "all":
        from intent.harness.experiments.report import checks
        for claim, ok, numbers in checks(result):
            mark = "n/a " if ok is None else ("ok  " if ok else "FAIL")
            lines.append(f"[{mark}] {claim}: {numbers}")
    if name in ("habits", "lr"):
        lines.append(f"{name}: figures and JSON written")
    if name == "ways":
        from intent.harness.experiments.ways import table
        lines.append(table(result).rstrip())
    if out is not None:
        lines.append(f"written to {out}/")
    return "\n".join(lines)
