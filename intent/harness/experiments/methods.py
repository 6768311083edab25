"""The rankers compared in the experiments (SPEC §6.3, §6.4; paper Table 12).

Each method scores a group's candidates from the group's knowledge and the user state at
that time-step; the protocol (:mod:`intent.harness.experiments.protocol`) turns the scores into a
proposal order, breaking exact ties uniformly at random, and counts the proposals until the
candidate matching the record (``target``) comes up.

=========  =====================================================  ======================
method     candidates and score                                    target of a record
=========  =====================================================  ======================
E1         OA only, no learning: every (action, object, part)      the task's "E1 target"
           atom OA affords on each object, plus the atoms of its   (SPEC §4)
           tasks' E1 targets; a tuple of one atom per object,
           scored by the product of the OA marginals (0 where OA
           does not afford the atom)
E2         OT only: the group's tasks by the engine's task         the task
           marginal with the learned habits as weights
E3         OT + OA + D-S: the fusion-rule instances by signed μ    the task's rule
           (``intent.reasoning.fused``)
oracle     the tasks by the subject's true distribution (SPEC      the task
           §6.4) — the best any ranking can do in expectation
random     the tasks in a uniformly random order                   the task
frequency  the tasks by how often the user accepted them so far    the task
=========  =====================================================  ======================

For one group tasks, rules and E1 targets correspond one to one except that two tasks may
share an E1 target (e.g. pass and grasp both grasp the holding part of a remote): E1 can
then not tell them apart, and both records count the same proposal as right — the paper's
Table 9 consistency rule.
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from typing import Mapping

from intent.harness.experiments.knowledge import GroupKnowledge


@dataclass(frozen=True)
class State:
    """What a method may know at one time-step of one group.

    ``habits``: the learner's probabilities {task: p} (the engine's OT weights; {} = the
    class priors). ``counts``: how often each task was accepted so far. ``feedbacks``: the
    number of time-steps learned. ``actions``: the learned action preferences,
    {(object, part, action): (accepted, refused)} (:mod:`intent.preferences`).
    ``frequencies``, ``current``: the user's frequencies of the group's tasks and the user's
    current evidence n̄ (:mod:`intent.frequencies`). ``truth``: the subject's true
    distribution (oracle only).
    """

    habits: Mapping[str, float] = field(default_factory=dict)
    counts: Mapping[str, int] = field(default_factory=dict)
    feedbacks: int = 0
    truth: Mapping[str, float] | None = None
    actions: Mapping[tuple, tuple] = field(default_factory=dict)
    frequencies: Mapping[str, float] | None = None
    current: float = 0.0


class Method:
    """A ranker: ``scores(knowledge, state)`` and ``target(knowledge, task)``."""

    name = "?"
    learns = False            # True: its scores depend on the habit learner

    def scores(self, know: GroupKnowledge, state: State) -> dict:
        raise NotImplementedError

    def target(self, know: GroupKnowledge, task: str):
        return task


class ActionOnly(Method):
    """E1: OA only, no learning (SPEC §6.3)."""

    name = "E1"

    def __init__(self):
        self._cache: dict[tuple, dict] = {}

    def scores(self, know, state):
        scores = self._cache.get(know.group)
        if scores is None:
            scores = self._cache[know.group] = self._atom_tuples(know)
        return scores

    @staticmethod
    def _atom_tuples(know: GroupKnowledge) -> dict:
        oa = know.marginals(None).actions          # {(object, part, action): p}
        per_object: dict[str, dict] = {name: {} for name in know.group}
        for (obj, part, action), p in oa.items():
            if obj in per_object and p > 0.0:
                per_object[obj][(action, obj, part)] = float(p)
        for inst in know.instances:                # the E1 targets are candidates too
            for action, obj, part in inst.e1_target:
                per_object[obj].setdefault((action, obj, part),
                                           float(oa.get((obj, part, action), 0.0)))
        scores = {}
        for combo in itertools.product(*(per_object[name].items() for name in know.group)):
            atoms = tuple(atom for atom, _ in combo)
            score = 1.0
            for _, p in combo:
                score *= p
            scores[atoms] = score
        return scores

    def target(self, know, task):
        return tuple(tuple(atom) for atom in know.instance_of[task].e1_target)


class TaskOnly(Method):
    """E2: OT only: the group's tasks by their marginal with the learned habits."""

    name = "E2"
    learns = True

    def scores(self, know, state):
        tasks = know.marginals(state.habits).tasks
        return {t: float(tasks.get((know.group, t), 0.0)) for t in know.tasks}


class Fused(Method):
    """E3: OT + OA through D-S: fusion-rule instances by signed μ (the project's ranking).

    ``policy`` is an :class:`intent.reasoning.fused.EvidencePolicy` or a mode name (default:
    the reasoning's default policy); the D-S math is ``intent.reasoning.fused``'s. This
    class only feeds it the group's marginals, the rule base's priors and the user's state.
    The score is the candidate's direction d = 2q − 1, which orders exactly like signed μ
    without rounding weak candidates into false ties.
    """

    name = "E3"
    learns = True

    def __init__(self, policy=None, mp_form: str | None = None):
        from intent.reasoning import fused
        self._fused = fused
        self.policy = fused.EvidencePolicy.named(policy)
        self._options = {} if mp_form is None else {"mp_form": mp_form}

    def scores(self, know, state):
        fused = self._fused
        # Habits the learner actually learned (not its untouched initial value) count as
        # user-confirmed evidence (the reliability policy's n, the yielding policy's habit).
        learned = frozenset((know.group, t) for t in state.habits) if state.feedbacks \
            else frozenset()
        user = fused.UserEvidence(state.feedbacks, state.counts, state.actions,
                                  state.frequencies, state.current)
        candidates = fused.fuse_all(know.instances, know.scene, know.marginals(state.habits),
                                    policy=self.policy,
                                    feedback_counts={know.group: state.feedbacks},
                                    learned=learned, priors=know.marginals(None), user=user,
                                    **self._options)
        return {c.instance.rule: c.direction for c in candidates}

    def target(self, know, task):
        return know.instance_of[task].rule


class Oracle(Method):
    """The bound of SPEC §6.4: the tasks in the order of the subject's true distribution."""

    name = "oracle"

    def scores(self, know, state):
        truth = state.truth or {}
        return {t: float(truth.get(t, 0.0)) for t in know.tasks}


class RandomOrder(Method):
    """Baseline: every task ties, so the protocol proposes them in a random order."""

    name = "random"

    def scores(self, know, state):
        return {t: 0.0 for t in know.tasks}


class Frequency(Method):
    """Baseline: the tasks by how often this user accepted them so far (plain counts)."""

    name = "frequency"

    def scores(self, know, state):
        return {t: float(state.counts.get(t, 0)) for t in know.tasks}


#: The methods of the ablation, in report order: the paper's three, then the bound and
#: the two baselines a reviewer asks for.
def standard_methods() -> dict[str, Method]:
    return {m.name: m for m in (ActionOnly(), TaskOnly(), Fused(), Oracle(), RandomOrder(),
                                Frequency())}


__all__ = ["State", "Method", "ActionOnly", "TaskOnly", "Fused", "Oracle", "RandomOrder",
           "Frequency", "standard_methods"]
