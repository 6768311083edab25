"""``intent lint``: validate a rule base (SPEC §8); exit 0 only when it is clean.

Besides the rule base's own checks (:meth:`intent.rulebase.RuleBase.lint`) it checks the
robot's object assets against the rule base: each asset's declared parts
(``robot/assets/objects/<name>.xml``) must be the default parts ``logic/parts.pl`` gives
that object. The join is made here, in the harness: the rule base knows nothing of robots.
"""
from __future__ import annotations


from intent.harness import json_stdout

HELP = "validate the rule base: syntax, safety, probabilities, vocabulary, rule ids, " \
       "fusion coverage, asset parts"


def add_arguments(parser) -> None:
    parser.add_argument("--no-assets", action="store_true",
                        help="do not check the robot's object assets against the default "
                             "parts")
    parser.add_argument("--alternatives", action="store_true",
                        help="accept more than one fusion rule for a task of the same "
                             "objects (ways of doing it that the reasoner proposes and "
                             "learns between); the stock rule base has exactly one")


def asset_problems(rulebase, directory=None) -> list:
    """A problem at the asset's ``parts`` line for every object whose asset declares other
    parts than the rule base's ``default_part/2`` facts (objects both know)."""
    from intent.rulebase import LintProblem
    from robot.assets import declared_parts

    problems = []
    first_fact = {}
    for rc, args in rulebase.facts("default_part", 2):
        first_fact.setdefault(str(args[0]), rc)
    for name, (parts, path, line) in sorted(declared_parts(directory).items()):
        if name not in rulebase.objects:
            continue
        logic = rulebase.default_parts(name)
        if set(parts) == set(logic):
            continue
        rc = first_fact.get(name)
        where = f"{rc.file}:{rc.line}" if rc is not None else "no default_part/2 fact"
        only_asset = sorted(set(parts) - set(logic))
        only_logic = sorted(set(logic) - set(parts))
        detail = "; ".join(x for x in (
            f"only the asset has {', '.join(only_asset)}" if only_asset else "",
            f"only the rule base has {', '.join(only_logic)}" if only_logic else "") if x)
        problems.append(LintProblem(_asset_name(path), line or 1,
                                    f"{name}'s asset declares parts "
                                    f"{' '.join(parts) or '(none)'}, the rule base's "
                                    f"default parts ({where}) are "
                                    f"{' '.join(logic) or '(none)'}: {detail}"))
    return problems


def _asset_name(path) -> str:
    parts = path.parts
    return "/".join(parts[parts.index("robot"):]) if "robot" in parts else str(path)


def run(args) -> int:
    from intent.rulebase import RuleBase

    rulebase = RuleBase.load(args.logic)
    problems = rulebase.lint(alternatives=args.alternatives)
    if not args.no_assets:
        problems += asset_problems(rulebase)
    if not problems:
        # The second-object facts (logic/second_object.pl) are checked by ranking pairs,
        # which needs a clean rule base: a check of its own, run after the others.
        from intent.harness.second_object import problems as second_object_problems
        problems = second_object_problems(rulebase)
    if args.json:
        json_stdout.emit({"directory": str(rulebase.directory), "ok": not problems,
                          "problems": [{"file": p.file, "line": p.line, "message": p.message}
                                       for p in problems]}, indent=2)
    else:
        for p in problems:
            print(p)
        if not problems:
            print(f"{rulebase.directory}: ok ({len(rulebase.objects)} objects, "
                  f"{len(rulebase.tasks)} tasks, {len(rulebase.parts)} parts, "
                  f"{len(rulebase.actions)} actions)")
    return 0 if not problems else 1
