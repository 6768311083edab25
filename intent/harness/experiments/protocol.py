"""The interaction protocol (SPEC §6.2) and the training / test loop of the experiments.

**Interaction count.** For one record the system proposes its candidates in ranked order
and the simulated user rejects each until the one matching the record comes up; the number
of proposals is the record's count (1 = right first time). Candidates whose scores tie are
proposed in a uniformly random order. With ``h`` candidates scoring strictly higher than
the target and ``k`` others tying with it, the target's position in a uniformly random
order of the tie is uniform on ``1 … k+1``, so

    interactions = 1 + h + U,   U ~ uniform{0, …, k}

which is what :func:`interactions` draws (from a seeded RNG), without sorting anything.

**Training.** Records are lived in step order (the groups interleaved as in the file).
Whatever the ranking, the user ends by accepting the record's task, so the habit update of
SPEC §5 (the accepted task 1, every other task of the group 0) and the user's frequencies
(:mod:`intent.frequencies`) depend on the records only: :func:`learn` runs the learner once
over a stream of subjects and keeps, for every group, the learner's state after each of that
group's training steps. Several subjects in a stream are *habit switching* (the paper's
Figs. 7 and 8): the learner carries over from one subject to the next, and so do the
frequency baseline's counts and the user's frequencies.

**Test.** At a chosen training step ``t`` the state is frozen and each of the group's test
records (its last ``test_size``) is predicted; this is repeated for ``rounds`` rounds
(5 in the paper) that differ only in the seeded tie-breaking. Every RNG is seeded from the
run seed and the names of what it serves (method, subject, group, step, round), so one
number never depends on which other numbers were computed before it.
"""
from __future__ import annotations

import math
import random
from collections import Counter
from dataclasses import dataclass, field
from typing import Callable, Iterable, Mapping, Sequence

from intent.errors import IntentError
from intent.harness.experiments.knowledge import KnowledgeBase
from intent.harness.experiments.methods import Method, State
from intent.harness.experiments.records import Record, by_group, format_group, split

Group = tuple[str, ...]

#: Scores equal to this many decimals are one tie (float noise is no evidence).
TIE_DECIMALS = 12


def placed(scores: Mapping, target) -> tuple[int, int]:
    """``(h, k)``: the candidates scoring strictly higher than ``target``, and tying with it."""
    if target not in scores:
        raise IntentError(f"target {target!r} is not among the {len(scores)} candidates")
    t = round(scores[target], TIE_DECIMALS)
    higher = ties = 0
    for key, score in scores.items():
        if key == target:
            continue
        s = round(score, TIE_DECIMALS)
        if s > t:
            higher += 1
        elif s == t:
            ties += 1
    return higher, ties


def interactions(scores: Mapping, target, rng: random.Random) -> int:
    """Proposals until ``target`` comes up, ranking by ``scores``, ties uniformly at random."""
    higher, ties = placed(scores, target)
    return 1 + higher + (rng.randrange(ties + 1) if ties else 0)


def expected_interactions(scores: Mapping, target) -> float:
    """The mean of :func:`interactions` over the tie's random order: ``1 + h + k/2``."""
    higher, ties = placed(scores, target)
    return 1 + higher + ties / 2


def tie_rng(seed: int, *labels) -> random.Random:
    """An RNG seeded by the run seed and labels (a string seed: stable across processes)."""
    return random.Random("|".join([str(seed), *map(str, labels)]))


@dataclass
class SubjectData:
    """One records file of a stream: its name, records and (if known) true distributions."""

    name: str
    records: Sequence[Record]
    truth: Mapping[Group, Mapping[str, float]] | None = None


@dataclass
class GroupRun:
    """One group of one subject: its split, its oracle's distribution, its learned states.

    ``states[t]`` is the state after ``t`` training steps of this group (``t = 0`` is what
    the learner brought from the previous subject, or its initial state).
    ``truth_source`` says where the oracle's distribution came from: ``"generator"`` or
    ``"test records"`` (SPEC §8: a file's own test frequencies when the truth is unknown).
    """

    subject: str
    group: Group
    train: list[Record]
    test: list[Record]
    truth: dict[str, float]
    truth_source: str
    states: list[State] = field(default_factory=list)

    @property
    def single(self) -> bool:
        return len(self.group) == 1


@dataclass
class SubjectRun:
    name: str
    groups: dict[Group, GroupRun]


def learner_habits(learner, know) -> dict[str, float]:
    """The learner's probabilities for the group, as OT weights for the engine.

    Before its first update a learner knows no task of the group ({}); when it has a
    numeric ``initial`` (the paper's 0.1 for every task), that is what it believes, so
    every task of the group gets it — the paper's "all equal, ties broken at random".
    Otherwise {} leaves the class priors in place.
    """
    learned = dict(learner.probabilities(know.group))
    if learned:
        return learned
    initial = getattr(learner, "initial", None)
    if isinstance(initial, (int, float)) and not isinstance(initial, bool):
        return {t: float(initial) for t in know.tasks}
    return {}


def learn(kb: KnowledgeBase, stream: Sequence[SubjectData], learner, *,
          test_size: int = 10, progress: Callable[[int], None] | None = None,
          users: dict | None = None) -> list[SubjectRun]:
    """Run ``learner`` over the subjects' training records in order (habit switching).

    Checks every record against the rule base first (RecordsError naming file:line).
    ``progress(n)`` is called with the number of training steps just done. ``users``: a dict
    shared by the runs of several learners over one stream — the user's frequencies depend
    on the records only, so an empty one is filled with them and a filled one is read.
    """
    from intent.frequencies import UserFrequencies
    from intent.preferences import ActionPreferences

    runs = []
    counts: dict[Group, Counter] = {}
    feedbacks: dict[Group, int] = {}
    preferences = ActionPreferences()
    users = {} if users is None else users
    frequencies = None if users else UserFrequencies()

    def user(key, group):
        """(u_g, n̄_g) at ``key`` of the stream: computed on the first run, then read."""
        if frequencies is not None:
            know = kb.group(group)
            users[key] = (frequencies.frequencies(group, know.priors),
                          frequencies.current(group))
        return users[key]

    for index, subject in enumerate(stream):
        kb.check_records(subject.records)
        groups: dict[Group, GroupRun] = {}
        train_steps: list[Record] = []
        grouped = by_group(subject.records)
        if subject.truth is not None:        # the generator's (the paper's) group order
            order = [g for g in subject.truth if g in grouped]
            grouped = {g: grouped[g] for g in order + [g for g in grouped if g not in order]}
        for group, records in grouped.items():
            know = kb.group(group)
            train, test = split(records, test_size)
            if subject.truth is not None and group in subject.truth:
                truth, source = dict(subject.truth[group]), "generator"
            else:
                freq = Counter(r.task for r in test)
                truth = {t: freq[t] / len(test) for t in know.tasks}
                source = "test records"
            run = GroupRun(subject.name, group, train, test, truth, source)
            run.states.append(_state(learner, know, counts, feedbacks, truth, preferences,
                                     user((index, group), group)))
            groups[group] = run
            train_steps.extend(train)
        train_steps.sort(key=lambda r: r.step)
        for k, record in enumerate(train_steps, start=1):
            know = kb.group(record.group)
            learner.update(record.group, dict(know.priors), record.task)
            # the yes to the record's sequence: its part-actions accepted (one sequence per
            # task, so no same-task refusals)
            preferences.update(record.group, record.task, know.instance_of[record.task].actions)
            if frequencies is not None:
                frequencies.update(record.group, know.priors, record.task)
            counts.setdefault(record.group, Counter())[record.task] += 1
            feedbacks[record.group] = feedbacks.get(record.group, 0) + 1
            groups[record.group].states.append(
                _state(learner, know, counts, feedbacks, groups[record.group].truth,
                       preferences, user((index, k), record.group)))
            if progress is not None and (k % 50 == 0 or k == len(train_steps)):
                progress(50 if k % 50 == 0 else k % 50)
        runs.append(SubjectRun(subject.name, groups))
    return runs


def _state(learner, know, counts, feedbacks, truth, preferences, user) -> State:
    return State(habits=learner_habits(learner, know),
                 counts=dict(counts.get(know.group, {})),
                 feedbacks=feedbacks.get(know.group, 0),
                 truth=truth, actions=preferences.counts(know.group),
                 frequencies=user[0], current=user[1])


def tested(method: Method, kb: KnowledgeBase, run: GroupRun, step: int | None = None,
           *, rounds: int = 5, seed: int = 0) -> tuple[list[int], float]:
    """The test at training step ``step`` (None = after the full training), the state scored
    once: its interaction counts, ``rounds`` × ``len(run.test)`` round by round, and their
    expectation under the oracle's distribution ``run.truth`` (each task weighted by its
    true probability, ties by their mean: what the counts average to over test records
    drawn from the truth and every tie-breaking, without the noise of the records actually
    drawn). A state is frozen during the test: test records teach nothing."""
    t = len(run.train) if step is None else min(int(step), len(run.train))
    know = kb.group(run.group)
    scores = method.scores(know, run.states[t])
    targets = [method.target(know, r.task) for r in run.test]
    counts = []
    for rnd in range(rounds):
        rng = tie_rng(seed, method.name, run.subject, format_group(run.group), t, rnd)
        counts.extend(interactions(scores, target, rng) for target in targets)
    mean = math.fsum(p * expected_interactions(scores, method.target(know, task))
                     for task, p in run.truth.items() if p > 0)
    return counts, mean


def evaluate(method: Method, kb: KnowledgeBase, run: GroupRun, step: int | None = None,
             *, rounds: int = 5, seed: int = 0) -> list[int]:
    """Interaction counts of the group's test records at training step ``step``
    (:func:`tested`)."""
    return tested(method, kb, run, step, rounds=rounds, seed=seed)[0]


def expected(method: Method, kb: KnowledgeBase, run: GroupRun,
             step: int | None = None) -> float:
    """The test's count in expectation at training step ``step`` (:func:`tested`)."""
    return tested(method, kb, run, step, rounds=0)[1]


def training_interactions(method: Method, kb: KnowledgeBase, run: GroupRun, *,
                          seed: int = 0) -> list[int]:
    """The count of each training record, predicted from the state before it was learned."""
    know = kb.group(run.group)
    rng = tie_rng(seed, method.name, run.subject, format_group(run.group), "train")
    return [interactions(method.scores(know, run.states[t]), method.target(know, r.task), rng)
            for t, r in enumerate(run.train)]


def summary(values: Iterable[float]) -> dict:
    """``{"mean", "std", "n"}`` (population std, as a spread of counts; None when empty)."""
    values = [float(v) for v in values]
    n = len(values)
    if n == 0:
        return {"mean": None, "std": None, "n": 0}
    mean = sum(values) / n
    std = math.sqrt(sum((v - mean) ** 2 for v in values) / n)
    return {"mean": mean, "std": std, "n": n}


__all__ = ["TIE_DECIMALS", "placed", "interactions", "expected_interactions", "tie_rng",
           "SubjectData", "GroupRun", "SubjectRun", "learner_habits", "learn", "tested",
           "evaluate", "expected", "training_interactions", "summary"]
