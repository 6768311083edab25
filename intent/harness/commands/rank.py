"""``intent rank SCENE.json [--profile P] [--mode fused|task|action] [--explain]``: ranked
candidates (SPEC §8).

Thin: the Reasoner compiles the scene and the modules of :mod:`intent.reasoning` rank.
"""
from __future__ import annotations


from intent.harness import json_stdout

HELP = "rank the candidates for a scene (fused action sequences, tasks or part-actions)"
MODES = ("fused", "task", "action")
#: The ``--evidence`` help of ``rank`` and ``session``.
EVIDENCE_HELP = ("fused mode's evidence policy: point (the paper's point intervals), "
                 "reliability (discounted sources), yielding (the rule base gives way to the "
                 "user's answers), shared (yielding, the habit discounted too) or frequencies "
                 "(the user's own frequencies since the user last changed, the affordances "
                 "discounted by the user's current evidence; default) (docs/ds.md)")


def add_arguments(parser) -> None:
    parser.add_argument("scene", metavar="SCENE.json", help="scene file (SPEC §8)")
    parser.add_argument("--profile", metavar="P", default=None,
                        help="a user profile: its learned habits replace the class priors")
    parser.add_argument("--mode", choices=MODES, default="fused",
                        help="fused: action sequences by D-S fusion of OT and OA (the "
                             "default); task: the focus group's tasks by OT marginal; "
                             "action: part-action atoms by OA marginal")
    from intent.reasoning.policy import DEFAULT_MODE, MODES as EVIDENCE_MODES
    parser.add_argument("--evidence", choices=EVIDENCE_MODES, default=DEFAULT_MODE,
                        help=EVIDENCE_HELP)
    parser.add_argument("--explain", action="store_true",
                        help="fused mode: print each candidate's rule, evidence intervals, "
                             "conjunction and result")
    parser.add_argument("--seed", type=int, default=0, help="seed of the tie-breaking RNG")


def _describe(c: dict) -> str:
    if "bel" in c:
        from intent.session import describe_candidate
        return describe_candidate(c)
    if "steps" in c:
        return ", ".join(f"{s['action']} {s['part']}({s['object']})" for s in c["steps"])
    return f"{c['task']} {'+'.join(c['objects'])}"


def run(args) -> int:
    from intent.errors import IntentError
    from intent.reasoner import Reasoner
    from intent.reasoning.fused import EvidencePolicy, candidate_dicts
    from intent.rulebase import RuleBase
    from intent.scene import Scene

    if args.explain and args.mode != "fused":
        raise IntentError(f"--explain needs --mode fused, not --mode {args.mode}")
    # The scene is validated before the profile is opened: a refused scene touches no file.
    rulebase = RuleBase.load(args.logic)
    scene = Scene.from_json_file(args.scene, rulebase)
    reasoner = Reasoner(logic=rulebase, profile=args.profile, seed=args.seed,
                        policy=EvidencePolicy(mode=args.evidence))
    if args.mode != "fused":
        candidates = reasoner.rank(scene, mode=args.mode)
        if args.json:
            json_stdout.emit({"candidates": candidates}, indent=2)
        else:
            for c in candidates:
                print(f"{c['rank']:3d}. {_describe(c)}  p={c['p']:.4f}")
        return 0

    fused = reasoner.rank_fused(scene)
    candidates = candidate_dicts(fused)
    unsure = reasoner.unsure(fused)
    if args.json:
        json_stdout.emit({"candidates": candidates, "unsure": unsure,
                          "unsure_mu": reasoner.unsure_mu}, indent=2)
        return 0
    if not candidates:
        print("no candidates: no fusion rule applies to the objects and parts seen")
    elif unsure:
        print(f"unsure: the best candidate's μ is below {reasoner.unsure_mu}")
    for c, f in zip(candidates, fused):
        print(f"{c['rank']:3d}. {_describe(c)}")
        if args.explain:
            for line in f.explain():
                print("     " + line)
    return 0
