"""What a single-object task needs a second object for, read from the rule base.

``logic/second_object.pl`` says which single-object tasks leave a role of their sequence
unfilled (a single mug's pourIn: pour into it from what?), for which class of pointed
object, which class of object fills the role, and which two-object task, in which
attention order, then does what the user asked. This module reads those facts
(:func:`second_objects`), answers "does this yes need a second object?" (:func:`need_of`),
says it in one sentence (:meth:`Need.request`), tells which objects fit
(:meth:`Need.fits`), orders the completed pair (:meth:`Need.pair`) and checks the facts
for ``intent lint`` (:func:`problems`). It names no object, class or task itself.
"""
from __future__ import annotations

from dataclasses import dataclass

PREDICATE = ("second_object", 6)
PHRASE = ("role_phrase", 2)
ORDERS = ("pointed_first", "second_first")


@dataclass(frozen=True)
class SecondObject:
    """One ``second_object/6`` fact (see ``logic/second_object.pl``)."""

    task: str
    cls: str
    role: str
    second_cls: str
    order: str
    pair_task: str
    file: str = ""
    line: int = 0


@dataclass(frozen=True)
class Need:
    """A single-object yes that needs a second object: what for and how it completes."""

    rule: SecondObject
    pointed: str                 # the object the user pointed at
    phrase: str                  # the role in words ("to pour from")

    def request(self) -> str:
        """The robot's one sentence, e.g. ``To pourIn the mug I need a container to pour
        from: please point the laser at it.``"""
        return (f"To {self.rule.task} the {self.pointed} I need {_article(self.rule.second_cls)} "
                f"{self.rule.second_cls} {self.phrase}: please point the laser at it.")

    def fits(self, rulebase, obj: str) -> bool:
        """Whether ``obj`` can fill the role (another object of the second class)."""
        return obj != self.pointed and self.rule.second_cls in rulebase.classes_of(obj)

    def pair(self, second: str) -> tuple[str, str]:
        """The completed pair in the attention order the pair task reads."""
        return ((self.pointed, second) if self.rule.order == "pointed_first"
                else (second, self.pointed))

    def as_dict(self) -> dict:
        return {"task": self.rule.task, "pointed": self.pointed, "role": self.rule.role,
                "second_class": self.rule.second_cls, "order": self.rule.order,
                "pair_task": self.rule.pair_task, "request": self.request()}


def _article(word: str) -> str:
    return "an" if word[:1].lower() in "aeiou" else "a"


def _atom(term) -> str | None:
    """The name of a constant term (quotes stripped), else None (a variable)."""
    from problog.logic import Var
    if isinstance(term, Var) or getattr(term, "arity", 0):
        return None
    text = str(term)
    if len(text) > 1 and text[0] == text[-1] == "'":
        text = text[1:-1]
    return text


def ground_facts(rulebase, functor: str, arity: int):
    """(clause, argument names) of every plain fact ``functor/arity`` of the rule base."""
    from intent.rulebase import head_and_body
    for rc in rulebase.clauses():
        head, body = head_and_body(rc.term)
        if body is None and not isinstance(head, list) \
                and getattr(head, "functor", None) == functor and head.arity == arity \
                and head.probability is None:
            yield rc, [_atom(a) for a in head.args]


def second_objects(rulebase) -> tuple[SecondObject, ...]:
    """Every ``second_object/6`` fact, in file order."""
    return tuple(SecondObject(*args, file=rc.file, line=rc.line)
                 for rc, args in ground_facts(rulebase, *PREDICATE) if None not in args)


def phrases(rulebase) -> dict[str, str]:
    """``{role: phrase}`` from the ``role_phrase/2`` facts."""
    return {args[0]: args[1] for _, args in ground_facts(rulebase, *PHRASE) if None not in args}


def need_of(rulebase, task: str, objects) -> Need | None:
    """The second object a yes to ``task`` on ``objects`` needs, or None (a pair, or a task
    whose single-object sequence is complete)."""
    objects = tuple(objects)
    if len(objects) != 1:
        return None
    classes = rulebase.classes_of(objects[0])
    for rule in second_objects(rulebase):
        if rule.task == task and rule.cls in classes:
            return Need(rule, objects[0], phrases(rulebase).get(rule.role, f"as {rule.role}"))
    return None


def _completes(reasoner, need: Need, second: str) -> bool:
    pair = need.pair(second)
    return any(c["task"] == need.rule.pair_task and tuple(c["objects"]) == pair
               for c in reasoner.rank({"objects": [{"name": o} for o in pair]}))


def _distinct(rulebase, objects) -> list[str]:
    """One object per (classes, default parts) signature: objects of one signature derive
    the same tasks (as in RuleBase.lint's coverage check)."""
    seen, out = set(), []
    for o in objects:
        sig = (frozenset(rulebase.classes_of(o)), frozenset(rulebase.default_parts(o)))
        if sig not in seen:
            seen.add(sig)
            out.append(o)
    return out


def fitting(rulebase, need: Need, candidates) -> list[str]:
    """The objects among ``candidates`` that can fill ``need``'s role, in their order."""
    return [o for o in candidates if need.fits(rulebase, o)]


def unfitting(rulebase, need: Need, candidates) -> list[str]:
    """The objects among ``candidates`` that cannot fill ``need``'s role (the pointed object
    itself, and any the rule base does not know, among them), in their order: what the
    second pointing rules out."""
    return [o for o in candidates if not need.fits(rulebase, o)]


# --- lint ----------------------------------------------------------------------------------

def problems(rulebase, reasoner=None) -> list:
    """``intent lint``'s check of the ``second_object/6`` facts, as LintProblems:

    * every name is declared (tasks, classes), the order is one of :data:`ORDERS` and the
      role has a ``role_phrase/2``;
    * the single task is derivable for every object of the class;
    * some object of the second class completes it: the pair task has a fusion candidate
      for the completed pair (an object whose single task nothing completes, a bottle's
      insertIn, is the evaluation's "cannot" row, not a lint problem).
    """
    from intent.rulebase import LintProblem

    out = []
    known_tasks, known_classes = set(rulebase.tasks), set(rulebase.classes)
    roles = phrases(rulebase)
    for rc, args in ground_facts(rulebase, *PREDICATE):
        if None in args:
            out.append(LintProblem(rc.file, rc.line, "second_object/6 must be a ground fact"))
    checked = []
    for rule in second_objects(rulebase):
        bad = [f"unknown task {t!r}" for t in (rule.task, rule.pair_task) if t not in known_tasks]
        bad += [f"unknown class {c!r}" for c in (rule.cls, rule.second_cls)
                if c not in known_classes]
        if rule.order not in ORDERS:
            bad.append(f"order {rule.order!r} is not one of {', '.join(ORDERS)}")
        if rule.role not in roles:
            bad.append(f"role {rule.role!r} has no role_phrase({rule.role}, Phrase) fact")
        out += [LintProblem(rule.file, rule.line, f"second_object/6: {b}") for b in bad]
        if not bad:
            checked.append(rule)
    if not checked:
        return out
    from intent.reasoner import Reasoner
    reasoner = reasoner or Reasoner(rulebase)
    for rule in checked:
        firsts = [o for o in rulebase.objects if rule.cls in rulebase.classes_of(o)]
        if not firsts:
            out.append(LintProblem(rule.file, rule.line,
                                   f"second_object/6: no object of class {rule.cls}"))
            continue
        completed = False
        for obj in firsts:
            if rule.task not in reasoner.priors({"objects": [{"name": obj}]}):
                out.append(LintProblem(rule.file, rule.line,
                                       f"second_object/6: {rule.task} is not derivable for "
                                       f"{obj} alone"))
                continue
            need = Need(rule, obj, roles[rule.role])
            completed = completed or any(
                _completes(reasoner, need, o) for o in _distinct(rulebase, [
                    o for o in rulebase.objects if need.fits(rulebase, o)]))
        if not completed:
            out.append(LintProblem(rule.file, rule.line,
                                   f"second_object/6: no object of class {rule.second_cls} "
                                   f"completes {rule.task} as {rule.pair_task} (no fusion "
                                   f"candidate for any such pair)"))
    return out


__all__ = ["SecondObject", "Need", "second_objects", "phrases", "need_of", "fitting", "unfitting",
           "problems", "ground_facts", "ORDERS"]
