"""The program-text form of a compiled scene, for stock ``problog`` (``intent export``).

Without habits the rule files are printed verbatim. With habits, each OT clause (a
probabilistic ``task/N`` clause) gets the guard ``\\+ intent_habit(Task, [Objects])`` and
every habit that applies to the scene becomes ``intent_habit(task, [group]).`` plus
``p::task(robot, task, group...).``: the text form of the engine's re-weighting, with the
same marginals. The rest of each file, comments included, is kept as written.
"""
from __future__ import annotations

from intent.errors import RuleBaseError


def program_text(engine, scene, habits: dict) -> str:
    """The complete program: rule files, scene facts, habits, queries (habits normalised
    and restricted to the scene's derivable (group, task) pairs by the caller)."""
    compiled = engine.compile(scene)
    out = [f"% Program exported by `intent export` for the scene {'+'.join(scene.group)}.",
           f"% Rule base: {engine.rulebase.directory}",
           "% Stock problog on this file prints the marginals the engine uses."]
    for rf in engine.rulebase.files:
        out.append(f"\n% ==== {rf.name} " + "=" * max(4, 70 - len(rf.name)))
        out.append(_guarded_file(rf) if habits else rf.text.rstrip("\n"))
    out.append("\n% ==== scene (attended objects and detected parts) " + "=" * 20)
    out.extend(f"{fact}." for fact in engine.scene_facts(scene))
    if habits:
        out.append("\n% ==== learned habits: they replace the class prior " + "=" * 19)
        for (group, task), p in sorted(habits.items()):
            name = compiled.task_names[(group, task)]
            out.append(f"intent_habit({task}, [{', '.join(group)}]).")
            out.append(f"{p!r}::{name}.")
    out.append("\n% ==== queries " + "=" * 57)
    out.extend(f"query({q})." for q in engine.queries(scene))
    return "\n".join(out) + "\n"


def _is_task_head(head) -> bool:
    return getattr(head, "functor", None) == "task" and getattr(head, "arity", 0) >= 3


def _guarded(rc) -> str | None:
    """The clause with the habit guard, or None if it is not a probabilistic OT clause."""
    from intent.rulebase import head_and_body
    head, body = head_and_body(rc.term)
    if isinstance(head, list):
        if any(_is_task_head(h) for h in head):
            raise RuleBaseError(f"{rc.file}:{rc.line}: export with habits cannot guard an "
                                "annotated disjunction of task heads; write one task per "
                                "rule")
        return None
    if not _is_task_head(head) or head.probability is None:
        return None
    objects = ", ".join(str(a) for a in head.args[2:])
    guard = f"\\+ intent_habit({head.args[1]}, [{objects}])"
    if body is None:
        return f"{head} :- {guard}."
    return f"{head} :- ({body}), {guard}."


def _guarded_file(rf) -> str:
    """A rule file's text with every OT clause replaced by its guarded form."""
    if any(rc.span is None for rc in rf.clauses):
        # The clauses could not be cut from the text: print them all as terms.
        lines = []
        for rc in rf.clauses:
            g = _guarded(rc)
            lines.append(g if g is not None else f"{rc.term}.")
        return "\n".join(lines)
    text, pieces, pos = rf.text, [], 0
    for rc in rf.clauses:
        g = _guarded(rc)
        if g is None:
            continue
        start, end = rc.span
        pieces.append(text[pos:start])
        pieces.append(g)
        pos = end
    pieces.append(text[pos:])
    return "".join(pieces).rstrip("\n")


__all__ = ["program_text"]
