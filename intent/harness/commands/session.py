"""``intent session SCENE.json --profile P``: propose, read y/n on stdin, learn, save."""
from __future__ import annotations

from intent.harness import json_stdout

HELP = "interactive: propose candidates in ranked order, read y/n on stdin, learn, save"


def add_arguments(parser) -> None:
    parser.add_argument("scene", metavar="SCENE.json", help="the scene (SPEC §8 JSON)")
    parser.add_argument("--profile", metavar="P", required=True,
                        help="the user's profile file (created if missing)")
    parser.add_argument("--rounds", type=int, default=1, metavar="N",
                        help="time-steps to run (default 1; 0 = until end of input or q)")
    from intent.harness.commands.rank import EVIDENCE_HELP
    from intent.reasoning.policy import DEFAULT_MODE, MODES as EVIDENCE_MODES
    parser.add_argument("--evidence", choices=EVIDENCE_MODES, default=DEFAULT_MODE,
                        help=EVIDENCE_HELP)
    parser.add_argument("--seed", type=int, default=0,
                        help="seed of the tie-breaking RNG (default 0)")


def run(args) -> int:
    import sys

    from intent.errors import IntentError
    from intent.reasoner import Reasoner
    from intent.reasoning.fused import EvidencePolicy
    from intent.rulebase import RuleBase
    from intent.scene import Scene
    from intent.session import run_session

    if args.rounds < 0:
        raise IntentError(f"--rounds {args.rounds}: must be >= 0")
    # The scene is validated before the profile is opened: a refused scene touches no file.
    rulebase = RuleBase.load(args.logic)
    scene = Scene.from_json_file(args.scene, rulebase)
    reasoner = Reasoner(logic=rulebase, profile=args.profile, seed=args.seed,
                        policy=EvidencePolicy(mode=args.evidence))
    out = sys.stderr if args.json else sys.stdout

    def say(line: str) -> None:
        print(line, file=out, flush=True)

    result = run_session(reasoner, scene, sys.stdin, say, rounds=args.rounds)
    if args.json:
        json_stdout.emit({**result.to_dict(), "profile": str(args.profile)})
    return 0
