"""A proposal as one short question the user reads or hears: "Pour from the bottle into the mug?".

The words are the rule base's: ``phrase(Task, N, Text)`` facts (``logic/phrases.pl``) give
the text for a task on N objects, ``{1}``, ``{2}`` standing for the proposal's objects in
its order; names are the rule base's object names with their camelCase split into words.
A task with no phrase for its number of objects is said from its own name (``insertIn`` →
"Insert in the bottle and the mug?"), so a rule base without phrases still reads. When a
question names a step (the way of a task, below), ``action_phrase(Action, Text)`` gives the
action's words ("hold"), ``part_phrase(Object, Part, Text)`` and, for any object,
``part_phrase(Part, Text)`` the part's ("the knife's blade"); without them, the names are
split into words ("grasp the knife's cutting part").

The facts are checked when they are read: an unknown task, action, object or part, a count
that is not a positive integer, a placeholder beyond the count or a text that is not an atom
is a
:class:`~intent.errors.RuleBaseError` naming the file and line.
"""
from __future__ import annotations

import re
from typing import Mapping, Sequence

from intent.errors import RuleBaseError

PLACEHOLDER = re.compile(r"\{(\d+)\}")


def words(name: str) -> str:
    """A rule-base name as words: ``pourOut`` → "pour out", ``cuttingPart`` → "cutting part"."""
    spaced = re.sub(r"(?<=[a-z0-9])(?=[A-Z])", " ", name.replace("_", " "))
    return spaced.lower()


def read_phrases(rulebase) -> dict[tuple[str, int], str]:
    """``{(task, n): text}`` from the rule base's ``phrase/3`` facts (the first one of a
    (task, n) wins, as in rule file order)."""
    out: dict[tuple[str, int], str] = {}
    for rc, head in _facts(rulebase, "phrase", (3,)):
        where = f"{rc.file}:{rc.line}"
        task, count, text = (_atom(a) for a in head.args)
        if task not in rulebase.tasks:
            raise RuleBaseError(f"{where}: phrase/3: unknown task {task!r} "
                                f"(declared: {', '.join(rulebase.tasks)})")
        n = _count(head.args[1])
        if n is None:
            raise RuleBaseError(f"{where}: phrase/3: the object count must be a positive "
                                f"integer, got {count or head.args[1]}")
        if text is None:
            raise RuleBaseError(f"{where}: phrase/3: the text must be a quoted atom, "
                                f"got {head.args[2]}")
        beyond = sorted({int(k) for k in PLACEHOLDER.findall(text)} - set(range(1, n + 1)))
        if beyond:
            raise RuleBaseError(f"{where}: phrase/3: {{{beyond[0]}}} in {text!r} but the "
                                f"phrase is for {n} object(s)")
        out.setdefault((task, n), text)
    return out


def read_part_phrases(rulebase) -> dict[tuple[str | None, str], str]:
    """``{(object, part): text}`` from the rule base's ``part_phrase/3`` facts and
    ``{(None, part): text}`` from its ``part_phrase/2`` facts (the first of each wins)."""
    out: dict[tuple[str | None, str], str] = {}
    for rc, head in _facts(rulebase, "part_phrase", (2, 3)):
        where = f"{rc.file}:{rc.line}: part_phrase/{head.arity}"
        names = [_atom(a) for a in head.args]
        obj, part, text = names if head.arity == 3 else [None, *names]
        if head.arity == 3 and obj not in rulebase.objects:
            raise RuleBaseError(f"{where}: unknown object {obj or head.args[0]}")
        if part not in rulebase.parts:
            raise RuleBaseError(f"{where}: unknown part {part or head.args[-2]} "
                                f"(declared: {', '.join(rulebase.parts)})")
        if not text:
            raise RuleBaseError(f"{where}: the text must be an atom, got {head.args[-1]}")
        out.setdefault((obj, part), text)
    return out


def read_action_phrases(rulebase) -> dict[str, str]:
    """``{action: text}`` from the rule base's ``action_phrase/2`` facts (the first wins)."""
    out: dict[str, str] = {}
    for rc, head in _facts(rulebase, "action_phrase", (2,)):
        where = f"{rc.file}:{rc.line}: action_phrase/2"
        action, text = (_atom(a) for a in head.args)
        if action not in rulebase.actions:
            raise RuleBaseError(f"{where}: unknown action {action or head.args[0]} "
                                f"(declared: {', '.join(rulebase.actions)})")
        if not text:
            raise RuleBaseError(f"{where}: the text must be an atom, got {head.args[1]}")
        out.setdefault(action, text)
    return out


def sentence(candidate: Mapping, phrases: Mapping[tuple[str, int], str],
             others: Sequence[Mapping] = (),
             parts: Mapping[tuple[str | None, str], str] | None = None,
             actions: Mapping[str, str] | None = None) -> str:
    """The question for ``candidate`` (a SPEC §8 candidate dict: ``task``, ``objects``).

    ``others`` are the other candidates of the round: when one of them is the same task on
    the same objects done another way (a rule base may give a task several fusion rules),
    the question says this one's way, the first step where they differ
    ("Hand you the knife (hold the knife's blade)?"), its action and part in the words of
    ``actions`` and ``parts`` (:func:`read_action_phrases`, :func:`read_part_phrases`).
    """
    objects: Sequence[str] = candidate["objects"]
    text = phrases.get((candidate["task"], len(objects)))
    if text is None:
        text = f"{words(candidate['task'])} " + " and ".join(f"the {{{k}}}" for k in
                                                              range(1, len(objects) + 1))
    said = PLACEHOLDER.sub(lambda m: words(objects[int(m.group(1)) - 1]), text).strip()
    how = way(candidate, others, parts, actions)
    return said[:1].upper() + said[1:] + (f" ({how})" if how else "") + "?"


def way(candidate: Mapping, others: Sequence[Mapping],
        parts: Mapping[tuple[str | None, str], str] | None = None,
        actions: Mapping[str, str] | None = None) -> str | None:
    """The steps that tell ``candidate`` from the other ways of its task on its objects among
    ``others``, in words: for each other way, the first step where the two differ — its
    action and part ("hold the knife's blade"), or, when only the step's target differs, the
    target ("to the table's top") — said in the candidate's step order, joined by commas
    (with three ways one step may not tell a way from both others). None if no other way is
    among ``others`` or nothing said tells them apart."""
    def key(c):
        return c["task"], tuple(c["objects"])

    rivals = [c["steps"] for c in others
              if key(c) == key(candidate) and c.get("rule") != candidate.get("rule")]
    if not rivals:
        return None
    steps = candidate["steps"]
    told: dict[int, bool] = {}            # step index -> told apart by its action and part
    for rival in rivals:
        for k, step in enumerate(steps):
            theirs = rival[k] if k < len(rival) else None
            if theirs is None or _act(theirs) != _act(step):
                told[k] = True
                break
            if _target(step)[0] is not None and _target(theirs) != _target(step):
                told.setdefault(k, False)
                break
    if not told:
        return None
    return ", ".join(_said(steps[k], by_act, parts, actions) for k, by_act in sorted(told.items()))


def _said(step: Mapping, by_act: bool, parts=None, actions=None) -> str:
    """A step in words: its action and part, or (``by_act`` False) its target."""
    if by_act:
        said = (actions or {}).get(step["action"]) or words(step["action"])
        return f"{said} {_thing(step['object'], step.get('part'), parts)}"
    obj, part = _target(step)
    # "default": the robot's own free place on its table (logic/fusion.pl)
    return "to a free place" if obj == "default" else f"to {_thing(obj, part, parts)}"


def _act(step: Mapping) -> tuple:
    return step["action"], step["object"], step.get("part")


def _target(step: Mapping) -> tuple:
    target = step.get("target") or {}
    return target.get("object"), target.get("part")


def _thing(obj: str, part: str | None, parts=None) -> str:
    if not part:
        return f"the {words(obj)}"
    parts = parts or {}
    said = parts.get((obj, part)) or parts.get((None, part)) or words(part)
    return f"the {words(obj)}'s {said}"


def _facts(rulebase, functor: str, arities: tuple[int, ...]):
    """``(clause, head)`` of the rule base's facts ``functor/arity``, in rule file order."""
    from intent.rulebase import head_and_body

    for rc in rulebase.clauses():
        head, body = head_and_body(rc.term)
        if not isinstance(head, list) and getattr(head, "functor", None) == functor \
                and head.arity in arities and body is None:
            yield rc, head


def _atom(term) -> str | None:
    """The name of a constant atom, quotes removed; None for anything else."""
    from problog.logic import Constant, Term, Var

    if isinstance(term, (Var, Constant)) or not isinstance(term, Term) or term.arity:
        return None
    name = term.functor
    if not isinstance(name, str):
        return None
    if len(name) >= 2 and name[0] == name[-1] == "'":
        name = name[1:-1].replace("''", "'")
    return name


def _count(term) -> int | None:
    from problog.logic import Constant

    if isinstance(term, Constant) and isinstance(term.value, int) and term.value >= 1:
        return int(term.value)
    return None


__all__ = ["words", "read_phrases", "read_part_phrases", "read_action_phrases", "sentence",
           "way"]
