"""The one measuring loop: a variant's interaction counts on a learned stream (SPEC §6.2).

For every subject of the stream and every group, :func:`measure` counts

* ``test`` — the group's test records after the full training (``rounds`` rounds each);
* ``lived`` — the training records as the user lived them, each predicted from the state
  before it was learned;
* ``steps`` — the test records after each of the training lengths ``lengths`` (the
  paper's Fig. 9: 5, 15, 50; ``"full"`` = all of the group's training records),
* ``expected`` — per group, the test's count after each length in expectation under the
  oracle's distribution (:func:`intent.harness.experiments.protocol.expected`),

kept per kind (``single``: one-object groups, ``multi``: pairs), per group and per subject.
The ablation, the time-steps experiment and every seed of the replications read their
numbers from it, so they cannot count differently.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from intent.harness.experiments.protocol import SubjectRun, tested, training_interactions
from intent.harness.experiments.records import format_group

KINDS = ("single", "multi")
FULL = "full"


def kinds(run: SubjectRun):
    """``("single", one-object groups), ("multi", pairs)`` of one subject's run."""
    groups = list(run.groups.values())
    yield "single", [g for g in groups if g.single]
    yield "multi", [g for g in groups if not g.single]


@dataclass
class Measured:
    """One variant's counts on one stream (see the module docstring)."""

    name: str
    test: dict[str, list[int]] = field(default_factory=lambda: {k: [] for k in KINDS})
    lived: dict[str, list[int]] = field(default_factory=lambda: {k: [] for k in KINDS})
    per_group: dict[str, dict[str, list[int]]] = field(
        default_factory=lambda: {k: {} for k in KINDS})
    per_subject: dict[str, dict[str, list[int]]] = field(
        default_factory=lambda: {k: {} for k in KINDS})
    #: per subject of the stream, in order: kind -> length label -> counts
    steps: list[dict[str, dict[str, list[int]]]] = field(default_factory=list)
    #: per subject, in order: kind -> length label -> one expected count per group
    expected: list[dict[str, dict[str, list[float]]]] = field(default_factory=list)


def length_labels(lengths) -> list[str]:
    """``[5, 15, 50, "full"]`` -> ``["5", "15", "50", "full"]``."""
    return [str(n) for n in lengths]


def measure(ctx, variant, *, seed: int, lengths=(5, 15, 50, FULL)) -> Measured:
    """Every count of ``variant`` on ``ctx``'s stream, tie-breaking seeded by ``seed``."""
    rounds = ctx.config.rounds
    runs = ctx.runs(variant.learner, **variant.options)
    method, kb = variant.method, ctx.kb
    out = Measured(variant.name)
    for run in runs:
        subject_steps = {k: {label: [] for label in length_labels(lengths)} for k in KINDS}
        subject_expected = {k: {label: [] for label in length_labels(lengths)} for k in KINDS}
        for kind, groups in kinds(run):
            subject = []
            for g in groups:
                full = tested(method, kb, g, rounds=rounds, seed=seed)
                values = full[0]
                subject += values
                out.per_group[kind].setdefault(format_group(g.group), []).extend(values)
                out.lived[kind] += training_interactions(method, kb, g, seed=seed)
                for length in lengths:
                    counts, mean = full if length == FULL else \
                        tested(method, kb, g, length, rounds=rounds, seed=seed)
                    subject_steps[kind][str(length)] += counts
                    subject_expected[kind][str(length)].append(mean)
            out.test[kind] += subject
            out.per_subject[kind][run.name] = subject
        out.steps.append(subject_steps)
        out.expected.append(subject_expected)
    return out


__all__ = ["KINDS", "FULL", "kinds", "Measured", "length_labels", "measure"]
