"""Regenerate the golden marginals — a deliberate act, never done by the tests.

    .venv/bin/python tests/golden/regenerate.py           # show what would change
    .venv/bin/python tests/golden/regenerate.py --write   # rewrite tests/golden/marginals.json

Run it only after a deliberate change to logic/*.pl or to the engine, and review the diff
of marginals.json in the commit: it is the record of what the rule base answers.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
GOLDEN = HERE / "marginals.json"
#: The two-object groups of SPEC §4 (the paper's multi-object experiments).
PAIRS = (("knife", "table"), ("bottle", "mug"))


def describe(step) -> str:
    text = step.action
    if step.part is not None:
        text += f" {step.part}({step.object})"
    if step.target is not None:
        obj, part = step.target
        text += f" -> {part}({obj})" if part is not None else f" -> {obj}"
    return text


def snapshot(logic_dir=None) -> dict:
    """``{group: {"tasks", "actions", "fusion"}}`` for every object and the SPEC pairs."""
    from intent.engine import Engine
    from intent.rulebase import RuleBase

    rb = RuleBase.load(logic_dir)
    engine = Engine(rb)
    groups = [(o,) for o in rb.objects] + list(PAIRS)
    out = {}
    for group in groups:
        scene = {"objects": [{"name": name} for name in group]}
        m = engine.evaluate(scene)
        out["+".join(group)] = {
            "tasks": {f"{'+'.join(g)}/{t}": p for (g, t), p in sorted(m.tasks.items())},
            "actions": {f"{o}/{part}/{a}": p for (o, part, a), p in sorted(m.actions.items())},
            "fusion": {f.task: {"rule": f.rule, "steps": [describe(s) for s in f.steps],
                                "e1": [" ".join(t) for t in f.e1_target]}
                       for f in engine.fusion_instances(scene)},
        }
    return out


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write", action="store_true", help="rewrite marginals.json")
    args = parser.parse_args(argv)
    new = snapshot()
    old = json.loads(GOLDEN.read_text()) if GOLDEN.exists() else {}
    changed = sorted(k for k in set(new) | set(old) if new.get(k) != old.get(k))
    print(f"{len(changed)} group(s) differ from {GOLDEN.name}: {', '.join(changed) or 'none'}")
    if args.write:
        GOLDEN.write_text(json.dumps(new, indent=1, sort_keys=True) + "\n")
        print(f"wrote {GOLDEN}")
    return 0


if __name__ == "__main__":
    sys.path.insert(0, str(HERE.parents[1]))
    sys.exit(main())
