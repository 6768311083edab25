"""A user's learned action preferences: which part–actions they accept, per object group,
and which way they want each task done.

A fusion-rule candidate acts through part–actions ``(object, part, action)`` — "grasp the
knife's cutting part", "push the mug's containing part". Two propositions about a
part–action are kept apart, each with the user's yes/no answers as its evidence:

* **the user accepts it on the group** — a yes to any candidate counts one acceptance for
  every part–action of its sequence (whichever task it served). The rule base's OA marginal
  is this proposition's prior (``docs/ds.md``, the yielding evidence policy);
* **it is how the user wants task T done** (a *way* of T) — a yes to a candidate of T
  counts one acceptance of T's way for each of its part–actions; a no counts one refusal of
  T's way for the part–actions of a refused candidate that are not in the accepted sequence,
  but only when the refused candidate is of the *same task* as the accepted one: then the
  user refused how it was to be done, not what. A refusal of another task says nothing
  about its part–actions (the user wanted something else).

So a user who cuts with the knife held by its handle and hands it over by its blade
confirms the handle grasp on the knife, while the refusals of passing it by the handle
stay with passing. With one sequence per (group, task), as in the stock rule base, there
are no refusals, and every way has only acceptances. Only counts are kept (JSON-ready,
:meth:`to_dict`); what they mean for the ranking is the evidence policy's job
(:mod:`intent.reasoning.policy`). Like the habit learners, this module knows no object,
part or action name: it counts whatever the accepted candidates name.

A file of profile version 2 kept its refusals per group, not per task: :meth:`from_dict`
with ``version=2`` reads them so, and :meth:`count_ways` gives it its ways from its history
and leaves the group only the refusals the history does not explain.

Beside the counts, the number of each task's answers that named their sequence (the N_T of
its ways: an answer given as a task name, where the task had several ways, says nothing
about the way) is kept in memory and not written: a profile's history holds it, and
:meth:`count_answers` recounts it from there.
"""
from __future__ import annotations

from typing import Iterable, Mapping

from intent.errors import IntentError
from intent.habits import Group, as_group, group_key

Atom = tuple  # (object, part, action)


def as_atom(atom) -> Atom:
    """``(object, part, action)`` as a tuple of three non-empty names (IntentError if not)."""
    try:
        names = tuple(atom)
    except TypeError:
        names = ()
    if len(names) != 3 or not all(isinstance(n, str) and n for n in names):
        raise IntentError(f"part-action must be (object, part, action) names, got {atom!r}")
    return names


class ActionPreferences:
    """Per group and part–action: how often the user accepted it; per group, task and
    part–action: how often it was accepted and refused as the way of that task.

    ::

        prefs = ActionPreferences()
        prefs.update("knife", "pass", accepted=[("knife", "cuttingPart", "grasp")],
                     refused=[[("knife", "holdingPart", "grasp")]])
        prefs.counts("knife")        # {("knife", "cuttingPart", "grasp"): (1, 0)}
        prefs.ways("knife")["pass"]  # {(... "cuttingPart", "grasp"): (1, 0),
                                     #  (... "holdingPart", "grasp"): (0, 1)}
    """

    def __init__(self):
        # group -> atom -> [accepted, refused], atoms in the order first seen; refused is
        # non-zero only in counts read from a version-2 file (module docstring)
        self._counts: dict[Group, dict[Atom, list[int]]] = {}
        # group -> task -> atom -> [accepted, refused]: the ways of each task
        self._ways: dict[Group, dict[str, dict[Atom, list[int]]]] = {}
        # group -> task -> the accepted answers counted in its ways (module docstring)
        self._answers: dict[Group, dict[str, int]] = {}

    def update(self, group, task: str, accepted: Iterable,
               refused: Iterable[Iterable] = ()) -> None:
        """One yes to a candidate of ``task``: ``accepted`` are the part–actions of the
        accepted sequence; ``refused`` the part–action lists of candidates of the same task
        refused before it.

        Everything is checked before anything is counted (a bad atom, or one of an object
        not in the group, changes nothing).
        """
        group = as_group(group)
        if not isinstance(task, str) or not task:
            raise IntentError(f"task must be a name, got {task!r}")
        yes = list(dict.fromkeys(as_atom(a) for a in accepted))
        no: list[Atom] = []
        for sequence in refused:
            for atom in map(as_atom, sequence):
                if atom not in yes and atom not in no:
                    no.append(atom)
        foreign = _outside(group, yes + no)      # what from_dict refuses is never counted
        if foreign:
            raise IntentError(f"part-action {foreign} is not of group {group_key(group)}")
        counts = self._counts.setdefault(group, {})
        way = self._ways.setdefault(group, {}).setdefault(task, {})
        for atom in yes:
            counts.setdefault(atom, [0, 0])[0] += 1
            way.setdefault(atom, [0, 0])[0] += 1
        for atom in no:
            way.setdefault(atom, [0, 0])[1] += 1
        self._answered(group, task)

    def counts(self, group) -> dict[Atom, tuple[int, int]]:
        """``{(object, part, action): (accepted, refused)}`` of ``group`` ({} if none)."""
        return {a: (c[0], c[1]) for a, c in self._counts.get(as_group(group), {}).items()}

    def ways(self, group) -> dict[str, dict[Atom, tuple[int, int]]]:
        """``{task: {(object, part, action): (accepted, refused)}}`` of ``group``: the answers
        about each part–action as the way of each task ({} if none)."""
        return {task: {a: (c[0], c[1]) for a, c in atoms.items()}
                for task, atoms in self._ways.get(as_group(group), {}).items()}

    def answers(self, group) -> dict[str, int]:
        """``{task: accepted answers}`` of ``group`` that named their sequence: each task's
        N_T, of which its ways' acceptances are part ({} if none)."""
        return dict(self._answers.get(as_group(group), {}))

    def groups(self) -> tuple[Group, ...]:
        """The groups with counts, in the order first seen."""
        return tuple(dict.fromkeys((*self._counts, *self._ways)))

    def count_ways(self, history: Iterable[Mapping]) -> "ActionPreferences":
        """How a version-2 profile, which kept no ways, gets them: add the ways' acceptances
        of ``history``'s records (``group``, ``task`` and the accepted sequence's
        ``actions``; records without them count nothing) and their answers; and take from
        the group's refusals those the history explains. Version 2 counted a refusal of a
        part-action only at an answer of the same task that did without it, and the ranking
        counts each such answer as a refusal of the way (``docs/ds.md``), so the group keeps
        only the refusals beyond the answers that did without it (none, for a file its
        history wrote). Returns ``self``; IntentError naming the record
        (``history[i].actions``) for a part–action of another group."""
        self._answers = {}
        for group, task, atoms in _sequences(history):
            way = self._ways.setdefault(group, {}).setdefault(task, {})
            for atom in atoms:
                way.setdefault(atom, [0, 0])[0] += 1
            self._answered(group, task)
        for group, counts in self._counts.items():
            answers, ways = self._answers.get(group, {}), self._ways.get(group, {})
            for atom, count in counts.items():
                without = sum(n - ways.get(task, {}).get(atom, [0, 0])[0]
                              for task, n in answers.items())
                count[1] = max(0, count[1] - without)
        return self

    def count_answers(self, history: Iterable[Mapping]) -> "ActionPreferences":
        """Set each task's answers (:meth:`answers`) to those of ``history``'s records that
        name their sequence: how a loaded profile gets them. Returns ``self``."""
        self._answers = {}
        for group, task, _ in _sequences(history):
            self._answered(group, task)
        return self

    def _answered(self, group: Group, task: str) -> None:
        answers = self._answers.setdefault(group, {})
        answers[task] = answers.get(task, 0) + 1

    def copy(self) -> "ActionPreferences":
        copy = ActionPreferences.from_dict(self.to_dict())
        copy._answers = {g: dict(tasks) for g, tasks in self._answers.items()}
        return copy

    def __eq__(self, other) -> bool:
        # what a file holds: the answers are its history's (module docstring)
        return isinstance(other, ActionPreferences) and self.to_dict() == other.to_dict()

    # --- serialisation ------------------------------------------------------------------
    def to_dict(self) -> dict:
        """``{group key: [{"object", "part", "action", "accepted", "refused"}, ...]}``: the
        group's entries, then its ways' with a ``"task"`` first."""
        out = {}
        for g in self.groups():
            entries = [_entry(atom, c) for atom, c in self._counts.get(g, {}).items()]
            for task, atoms in self._ways.get(g, {}).items():
                entries += [{"task": task, **_entry(atom, c)} for atom, c in atoms.items()]
            out[group_key(g)] = entries
        return out

    @classmethod
    def from_dict(cls, d, where: str = "preferences", version: int = 3) -> "ActionPreferences":
        """The inverse of :meth:`to_dict`; IntentError naming the bad field (``where``...).

        ``version=2``: a version-2 profile's preferences, whose entries have no ``task``.
        """
        if not isinstance(d, Mapping):
            raise IntentError(f"{where}: expected an object {{group: [part-actions]}}")
        prefs = cls()
        for key, entries in d.items():
            try:
                group = as_group(key)
            except IntentError:
                raise IntentError(f"{where}: {key!r} is not an object group") from None
            if not isinstance(entries, list):
                raise IntentError(f"{where}.{key}: expected a list of part-actions")
            counts: dict[Atom, list[int]] = {}
            ways: dict[str, dict[Atom, list[int]]] = {}
            for i, e in enumerate(entries):
                at = f"{where}.{key}[{i}]"
                if not isinstance(e, Mapping):
                    raise IntentError(f"{at}: expected an object with object, part, action, "
                                      "accepted, refused")
                names = ("object", "part", "action") + (("task",) if "task" in e else ())
                if "task" in e and version < 3:
                    raise IntentError(f"{at}.task: not a field of a version-{version} profile")
                for name in names:
                    if not isinstance(e.get(name), str) or not e[name]:
                        raise IntentError(f"{at}.{name}: expected a name, got {e.get(name)!r}")
                for name in ("accepted", "refused"):
                    v = e.get(name)
                    if not isinstance(v, int) or isinstance(v, bool) or v < 0:
                        raise IntentError(f"{at}.{name}: expected a count, got {v!r}")
                atom = (e["object"], e["part"], e["action"])
                if atom[0] not in group:
                    raise IntentError(f"{at}.object: {atom[0]!r} is not in group {key}")
                into = ways.setdefault(e["task"], {}) if "task" in e else counts
                if atom in into:
                    of = f" for {e['task']}" if "task" in e else ""
                    raise IntentError(f"{at}: {atom[2]}({atom[0]}, {atom[1]}){of} listed twice")
                into[atom] = [e["accepted"], e["refused"]]
            if counts:
                prefs._counts[group] = counts
            if ways:
                prefs._ways[group] = ways
        return prefs


def _sequences(history: Iterable[Mapping]):
    """``(group, task, atoms)`` of each record of ``history`` that names its accepted
    sequence; IntentError naming the record for a part–action of another group."""
    for i, record in enumerate(history):
        if record.get("actions"):
            group = as_group(record["group"])
            atoms = list(dict.fromkeys(map(as_atom, record["actions"])))
            foreign = _outside(group, atoms)
            if foreign:
                raise IntentError(f"history[{i}].actions: {foreign} is not of group "
                                  f"{group_key(group)}")
            yield group, record["task"], atoms


def _outside(group: Group, atoms) -> str:
    """The first of ``atoms`` whose object is not in ``group``, as ``action(object, part)``;
    "" if every one is of the group."""
    for o, p, a in atoms:
        if o not in group:
            return f"{a}({o}, {p})"
    return ""


def _entry(atom: Atom, count: list[int]) -> dict:
    o, p, a = atom
    return {"object": o, "part": p, "action": a, "accepted": count[0], "refused": count[1]}


__all__ = ["ActionPreferences", "as_atom"]
