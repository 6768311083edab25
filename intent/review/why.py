"""Why a task is, or is not, proposed for a scene's focus group (``intent why``).

The answer is one of six, checked in this order (the first that holds):

``unknown_task``       the task is not a ``task_name/1`` of the rule base;
``unknown_object``     an object of the scene is not an ``object_class/2`` of it;
``no_ot_rule``         no OT rule derives ``task(X, Task, Objects...)`` for the group: the
                       objects' classes are named, with the OT rules for the task that
                       exist for groups of that size;
``part_not_detected``  a fusion rule for the task would apply with the objects' default
                       parts, but the scene's detected parts lack some: the rule and the
                       missing parts are named;
``no_fusion_rule``     no fusion rule applies even with the default parts: every fusion
                       rule whose task and group size match is named with the parts it
                       needs that the objects lack (or that its body does not hold);
``proposed``           a candidate: its rank, [Bel, Pl], μ and the chain of evidence as
                       ``intent rank --explain`` prints it; with more than one fusion
                       rule for the task (ways of doing it), every way's rank, rule and
                       interval, the best way explained.
"""
from __future__ import annotations

from collections.abc import Mapping


def _names_of(scene) -> list[str] | None:
    """The object names of a scene dict (None when it is not of the SPEC §8 form: the
    Scene validation then reports it)."""
    if not isinstance(scene, Mapping) or not isinstance(scene.get("objects"), list):
        return None
    names = []
    for item in scene["objects"]:
        if not isinstance(item, Mapping) or not isinstance(item.get("name"), str):
            return None
        names.append(item["name"])
    return names


def why(reasoner, scene, task: str) -> dict:
    """The answer for ``task`` on ``scene`` (a dict or a Scene) as data (module docstring):
    ``{"task", "group", "proposed", "reason", "message", ...}``."""
    rb = reasoner.rulebase
    names = _names_of(scene) if isinstance(scene, Mapping) else list(scene.group)
    group = names or []
    base = {"task": task, "group": group}
    if task not in rb.tasks:
        return {**base, "proposed": False, "reason": "unknown_task",
                "message": f"{_short(task)} is not a task of the rule base (tasks: "
                           f"{', '.join(rb.tasks)})"}
    unknown = [n for n in group if n not in rb.objects]
    if unknown:
        return {**base, "proposed": False, "reason": "unknown_object", "objects": unknown,
                "message": f"{', '.join(_short(n) for n in unknown)}: not an object of the "
                           "rule base's ontology (no object_class/2 fact), so nothing is "
                           "derived for it"}
    scene = reasoner.scene(scene)
    group = list(scene.group)
    base["group"] = group
    label = f"{task} on {'+'.join(group)}"
    compiled = reasoner.engine.compile(scene)
    if (tuple(group), task) not in compiled.tasks_index:
        return {**base, "proposed": False, **_no_ot_rule(rb, group, task, label)}
    ranked = reasoner.rank_fused(scene)
    ways = [{"rank": rank, "rule": c.instance.rule, "bel": c.bel, "pl": c.pl, "mu": c.mu}
            for rank, c in enumerate(ranked, start=1) if c.instance.task == task]
    if not ways:
        return {**base, "proposed": False, **_no_fusion(reasoner, scene, task, label)}
    first = ways[0]
    best = ranked[first["rank"] - 1]
    message = f"{label} is candidate {first['rank']} of {len(ranked)} ({_way(first)})"
    if len(ways) > 1:   # a rule base of one's own may give the task more than one sequence
        message += "; its other ways: " + ", ".join(
            f"candidate {w['rank']} ({_way(w)})" for w in ways[1:])
    return {**base, "proposed": True, "reason": "proposed", **first,
            "candidates": len(ranked), "ways": ways, "explain": best.explain(),
            "message": message}


def _way(way) -> str:
    return f"rule {way['rule']}, [Bel {way['bel']:.3f}, Pl {way['pl']:.3f}], μ {way['mu']:.3f}"


def _no_ot_rule(rb, group, task, label) -> dict:
    from intent.rulebase.terms import head_and_body, name_of
    classes = {o: list(rb.classes_of(o)) for o in group}
    rules = []
    for rc in rb.clauses():
        head, _ = head_and_body(rc.term)
        for h in head if isinstance(head, list) else [head]:
            if getattr(h, "functor", None) == "task" and h.arity == len(group) + 2 \
                    and name_of(h.args[1]) in (task, None):
                rules.append(f"{rc.file}:{rc.line}")
    shown = "; ".join(f"{o}: {', '.join(c) or 'no class'}" for o, c in classes.items())
    if rules:
        tail = f"the OT rules for {task} on {len(group)} object(s) ({', '.join(rules)}) " \
               "need other classes"
    else:
        tail = f"the rule base has no OT rule for {task} on {len(group)} object(s)"
    return {"reason": "no_ot_rule", "classes": classes, "ot_rules": rules,
            "message": f"no OT rule derives {label} for these classes ({shown}): {tail}"}


def _no_fusion(reasoner, scene, task, label) -> dict:
    from problog.logic import Term, Var, list2term
    from intent.rulebase.terms import head_and_body, list_items, name_of
    rb, engine = reasoner.rulebase, reasoner.engine
    group = list(scene.group)
    detected = {o.name: set(o.parts) for o in scene.objects}
    rules = []
    for rc in rb.clauses():
        head, _ = head_and_body(rc.term)
        if isinstance(head, list) or getattr(head, "functor", None) != "fusion" \
                or head.arity != 8 or name_of(head.args[1]) not in (task, None):
            continue
        objects = list_items(head.args[2])
        if objects is None or len(objects) != len(group):
            continue
        rid = name_of(head.args[0])
        if rid is not None and rid not in {r["rule"] for r in rules}:
            rules.append({"rule": rid, "where": f"{rc.file}:{rc.line}"})

    def needs(rule, parts_of) -> list[str] | None:
        goal = Term("fusion", Term(rule), Term(task),
                    list2term([Term(o) for o in group]), Var("Parts"), None, None, None, None)
        for ans in engine.answers(goal, parts_of):
            wanted = []
            t = ans[3]
            while getattr(t, "functor", None) == "." and t.arity == 2:
                p = t.args[0]
                wanted.append((str(p.args[0]), str(p.args[1])))
                t = t.args[1]
            return [f"{p}({o})" for o, p in wanted if p not in detected.get(o, ())]
        return None

    defaults = {o: set(rb.default_parts(o)) | detected[o] for o in group}
    every_part = {o: set(rb.parts) for o in group}
    missed = []
    for r in rules:
        lack = needs(r["rule"], defaults)
        if lack:
            missed.append({**r, "missing": lack})
    if missed:
        shown = "; ".join(f"rule {r['rule']} ({r['where']}) needs "
                          f"{', '.join(r['missing'])}" for r in missed)
        return {"reason": "part_not_detected", "rules": missed,
                "message": f"{label}: a part the rule needs was not detected: {shown}"}
    for r in rules:
        r["missing"] = needs(r["rule"], every_part)
    if rules:
        shown = "; ".join(
            f"{r['rule']} ({r['where']}) needs {', '.join(r['missing'])}"
            if r["missing"] else f"{r['rule']} ({r['where']}): its body does not hold for "
                                  "these objects" for r in rules)
        message = f"no fusion rule applies to {label}: {shown}"
    else:
        message = f"no fusion rule applies to {label}: the rule base has no fusion rule " \
                  f"for {task} on {len(group)} object(s)"
    return {"reason": "no_fusion_rule", "rules": rules, "message": message}


def _short(text, limit: int = 80) -> str:
    text = str(text)
    return text if len(text) <= limit else text[:limit - 1] + "…"


__all__ = ["why"]
