"""Fused intention candidates: OT and OA affordances through Dempster–Shafer (paper §3.3.6).

For the focus group of a scene every fusion-rule instance (``FusionInstance`` from the
engine) becomes one candidate action sequence A.  Its antecedents are binary propositions,
each carried as a belief interval [Bel, Pl] (SPEC §7):

* ``object(o)``         — the detector's object confidence c_o      (architecture decision 2)
* ``part(o, p)``        — the segmenter's part confidence c_{o,p}
* ``task(T, group)``    — the engine's OT marginal (class prior or the user's learned habit)
* ``action(o, p, a)``   — the engine's OA marginal of action a on part p of o

They are conjoined with ⊗ (Dempster's rule on the product frame of independent
propositions), ``E = ⊗_i [α_i, β_i] = [∏ α_i, ∏ β_i]``, and the rule ``E → A`` with interval
[α_R, β_R] gives the candidate by modus ponens ⊙:

    A = [α_E · α_R,  1 − β_E · (1 − β_R)]          (the default, material-implication form)

Candidates are ordered by the signed confidence ``sign(q − ½)·μ(Bel, Pl)`` with
``q = Pl / (1 + Pl − Bel)`` (paper Eq. 3); with the paper's rules (β_R = 1) that orders like
Bel.  The sort key is signed μ's monotone argument ``d = 2q − 1`` (``ds.direction``): the
same order, but μ ≈ d²/(2 ln 2) near 0 would round distinct weak candidates (Bel ≲ 1e-6)
into false ties.  Exact ties are broken uniformly at random by the caller's seeded RNG
(SPEC §6.2).

How a probability becomes an interval is the evidence policy's job
(:mod:`intent.reasoning.policy`): the paper's point intervals, discounted sources, or the
yielding and shared policies, under which the rule base's affordances give way to the user's
answers and the group's candidates share one frame (their intervals come from the plausibility
transform on it). The choices are written down in ``docs/reasoning.md`` and ``docs/ds.md``.

This module knows no object, part, task or action name: every name comes from the rule
base through the engine's fusion instances and the scene.
"""
from __future__ import annotations

import math
import random
from dataclasses import dataclass
from functools import partial
from typing import Iterable, Mapping, NamedTuple, Sequence

from intent import ds
from intent.engine.fusion import Step
from intent.habits import _prior_mean
from intent.reasoning.policy import NO_USER, EvidencePolicy, UserEvidence, yielded

#: Below this μ of the best candidate the system says it is unsure (see docs/reasoning.md).
#: With β_R = 1, μ = 1 − H2(1 / (2 − Bel)); μ = 0.01 is reached at Bel ≈ 0.21: the best
#: sequence has less than about a quarter of the support a certain one gets from a [0.8, 1]
#: rule (e.g. a task of p ≈ 0.3 on perfectly detected parts).
UNSURE_MU = 0.01

#: Ties: directions d equal to this many decimals are one tie (float noise is no evidence).
_TIE_DECIMALS = 12


class Evidence(NamedTuple):
    """One antecedent of a fusion rule: what it is about, the number it came from and the
    reliability its source gets, hence its interval ``[r·p, 1 − r·(1 − p)]``; under the
    yielding policy also the user's answers about it (``strength`` > 0), combined with that
    by Dempster's rule (:func:`intent.reasoning.policy.yielded`).

    A NamedTuple, and its label and interval computed on demand, because a warm re-rank
    makes one per antecedent of every candidate (SPEC §11) and ``--explain`` is rare.
    """

    kind: str           # "object", "part", "task", "afford" (OT), "action" (OA),
    #                     "chosen" (the user's frequency of the task, a point on the frame)
    #                     or "way" (a part-action as the way of a task: answers only)
    about: tuple        # (obj,), (obj, part), (group, task), (obj, part, action) or
    #                     (obj, part, action, task)
    value: float        # the confidence or marginal it was made from
    reliability: float  # 1.0: the point interval [p, p]; 0.0: vacuous
    feedbacks: int = -1  # for a task: -1 a class prior, n >= 0 a habit learned from n
    accepted: int = 0   # yielding: the user's yes answers about it
    refused: int = 0    # yielding: the user's no answers about it
    strength: float = 0.0  # yielding: the answers' prior strength s (0: no answers used)

    @property
    def label(self) -> str:
        """``knife``, ``cuttingPart(knife)``, ``task(use, knife)``, ``cutWith(knife,
        cuttingPart)``, ``pass by grasp(knife, holdingPart)``."""
        a = self.about
        if self.kind == "object":
            return a[0]
        if self.kind == "part":
            return f"{a[1]}({a[0]})"
        if self.kind == "task":
            return f"task({a[1]}, {'+'.join(a[0])})"
        if self.kind == "afford":
            return f"affords({a[1]}, {'+'.join(a[0])})"
        if self.kind == "chosen":
            return f"chosen({a[1]}, {'+'.join(a[0])})"
        if self.kind == "way":
            return f"{a[3]} by {a[2]}({a[0]}, {a[1]})"
        return f"{a[2]}({a[0]}, {a[1]})"

    @property
    def source(self) -> str:
        if self.kind in ("object", "part"):
            return "detector"
        if self.kind == "chosen":
            return "the user's frequencies since the user last changed"
        if self.kind == "way":
            return f"the user's {self.accepted + self.refused} answers for {self.about[3]}: " \
                   f"{self.accepted} took it, {self.refused} did without"
        if self.strength > 0:
            what = "OT" if self.kind == "afford" else "OA"
            answers = f"{self.accepted} yes" + (f", {self.refused} no" if self.refused else "")
            return f"{what} at reliability {self.reliability:.3f} ⊕ {answers}"
        if self.kind == "action":
            return "OA"
        if self.kind == "task" and self.reliability == 0.0:
            return "no habit learned (vacuous)"
        return "prior" if self.feedbacks < 0 else f"habit (n={self.feedbacks})"

    @property
    def interval(self) -> "ds.Interval":
        prior = ds.from_probability(self.value, self.reliability)
        if self.strength <= 0:
            return prior
        return ds.fuse(prior, ds.from_counts(self.accepted, self.refused, self.strength))[0]


@dataclass(slots=True)
class FusedCandidate:
    """A fusion-rule instance with its evidence, its [Bel, Pl] and its confidence.

    ``share`` is the yielding (or shared) policy's plausibility transform P(c) on the group's
    frame (None under the other policies, where the antecedent itself meets the rule).

    (Not frozen: a frozen dataclass's ``__init__`` costs several µs, paid per candidate on
    every warm re-rank; treat it as read-only.)
    """

    instance: object     # intent.engine.FusionInstance
    evidence: tuple[Evidence, ...]
    antecedent: "ds.Interval"
    bel: float
    pl: float
    mu: float
    signed_mu: float
    direction: float     # d = 2q − 1 in [−1, 1]: orders exactly like signed_mu
    share: float | None = None

    def to_dict(self, rank: int) -> dict:
        """The SPEC §8 candidate: rank, rule, task, objects, steps, bel, pl, mu."""
        inst = self.instance
        return {
            "rank": rank,
            "rule": inst.rule,
            "task": inst.task,
            "objects": list(inst.objects),
            "steps": [step_dict(s) for s in inst.steps],
            "bel": self.bel,
            "pl": self.pl,
            "mu": self.mu,
        }

    def explain(self) -> list[str]:
        """Human-readable lines: the rule, each evidence interval, ⊗, ⊙ and μ."""
        inst = self.instance
        rb, rp = inst.interval
        lines = [f"{inst.rule} [{_f(rb)}, {_f(rp)}]: {describe_steps(inst.steps)}"
                 f"   (task {inst.task} on {'+'.join(inst.objects)})"]
        for ev in self.evidence:
            iv = ev.interval
            src = f"  {ev.source}" if ev.source else ""
            value = f"p={_f(ev.value)}" if ev.kind != "way" else " " * 8   # answers only
            lines.append(f"    {ev.kind:<6} {ev.label:<34} {value} -> "
                         f"[{_f(iv.bel)}, {_f(iv.pl)}]{src}")
        if self.share is None:
            lines.append(f"    ⊗ evidence = [{_f(self.antecedent.bel)}, "
                         f"{_f(self.antecedent.pl)}]")
        else:
            lines.append(f"    ⊗ evidence = detections ⊗ share P = {_f(self.share)} of the "
                         f"group's frame (its sources' Pl, normalised) = "
                         f"[{_f(self.antecedent.bel)}, {_f(self.antecedent.pl)}]")
        lines.append(f"    ⊙ rule -> [Bel, Pl] = [{_f(self.bel)}, {_f(self.pl)}]"
                     f"   μ = {_f(self.mu)}")
        return lines


def _f(x: float) -> str:
    return f"{x:.4f}"


def _target_of(step) -> tuple | None:
    target = getattr(step, "target", None)
    if target is None:
        return None
    obj, part = target
    return obj, part


def step_dict(step) -> dict:
    """SPEC §8 step: ``{action, object, part, target: {object, part} | null}``."""
    return Step(step.action, step.object, step.part, _target_of(step)).to_dict()


def describe_step(step) -> str:
    """``grasp holdingPart(knife)``, ``placeOn → supportingPart(table)``."""
    text = step.action
    if step.part is not None:
        text += f" {step.part}({step.object})"
    target = _target_of(step)
    if target is not None:
        obj, part = target
        text += f" → {part}({obj})" if part is not None else f" → {obj}"
    return text


def describe_steps(steps: Iterable) -> str:
    return ", ".join(describe_step(s) for s in steps)


def _conjoin(evidence: Sequence[Evidence]) -> tuple[float, float]:
    """⊗ of the evidence intervals, ``[∏ Bel_i, ∏ Pl_i]``, on floats.

    The same numbers as ``ds.conjunction(ev.interval for ev in evidence)`` (a test checks
    it); computed without building one validated Interval per antecedent because this is
    the hot path of every warm re-rank (SPEC §11).  The values were range-checked where they
    came from (scene validation, ProbLog marginals, the profile) and the result is validated
    once, by the caller.
    """
    bel = pl = 1.0
    for ev in evidence:
        r, p = ev.reliability, ev.value
        if ev.strength > 0:
            b, q = yielded(p, r, ev.accepted, ev.refused, ev.strength)
            bel *= b
            pl *= q
        else:
            bel *= r * p
            pl *= 1.0 - r * (1.0 - p)
    return bel, pl


def _detections(instance, objects: Mapping, reliability: float) -> list | None:
    """The object and part evidence of ``instance``, or None if a part was not detected."""
    evidence: list[Evidence] = []
    for name in instance.objects:
        obj = objects.get(name)
        if obj is None:
            return None
        evidence.append(Evidence("object", (name,), obj.confidence, reliability))
    for name, part in instance.parts:
        obj = objects.get(name)
        if obj is None or part not in obj.parts:
            return None  # the rule needs a part that was not detected: not applicable
        evidence.append(Evidence("part", (name, part), obj.parts[part], reliability))
    return evidence


def _evidence(instance, objects: Mapping, marginals, policy: EvidencePolicy,
              feedback_counts: Mapping[tuple, int], learned: frozenset) -> list | None:
    """Point and reliability policies: detections, the task marginal, the OA marginals."""
    evidence = _detections(instance, objects, policy.detection_r())
    if evidence is None:
        return None
    key = (tuple(instance.objects), instance.task)
    p_task = marginals.tasks.get(key, 0.0)
    if key in learned:
        n = feedback_counts.get(key[0], 0)
        evidence.append(Evidence("task", key, p_task, policy.task_r(n), n))
    else:
        evidence.append(Evidence("task", key, p_task, policy.task_r(0)))
    action_r = policy.action_r()
    actions = marginals.actions
    for about in instance.actions:
        evidence.append(Evidence("action", about, actions.get(about, 0.0), action_r))
    return evidence


def _yielding_evidence(instance, objects: Mapping, marginals, priors, rho: float, s: float,
                       user: UserEvidence, learned: frozenset, h: float = 1.0,
                       several: frozenset = frozenset()) -> tuple | None:
    """Yielding and shared policies: detections; the learned habit at reliability ``h`` (1 − ρ
    under ``shared``, a point under ``yielding``; vacuous if none); the rule base's OT prior
    and OA marginals at reliability ρ, each ⊕ the user's answers.

    Returns ``(evidence, seen, choice_pl)``: ``seen`` the ⊗ of the detections as (Bel, Pl),
    ``choice_pl`` the product of the other antecedents' Pl (the candidate's contour on the
    group's frame) — the numbers of :func:`_conjoin` on those parts, computed on the way.
    """
    evidence = _detections(instance, objects, 1.0)
    if evidence is None:
        return None
    seen = math.prod(ev.value for ev in evidence)
    key = (tuple(instance.objects), instance.task)
    p_task = marginals.tasks.get(key, 0.0)
    if key in learned:
        evidence.append(Evidence("task", key, p_task, h, user.feedbacks))
        choice = p_task if h >= 1.0 else 1.0 - h * (1.0 - p_task)  # Pl of [h·p, 1 − h(1 − p)]
    else:
        evidence.append(Evidence("task", key, p_task, 0.0))
        choice = 1.0
    # the class prior: from the habit-free marginals; without them it is known only for a
    # task that has no habit yet (then the marginal is the prior), else left vacuous
    if priors is not None:
        prior, prior_rho = priors.tasks.get(key, 0.0), rho
    else:
        prior, prior_rho = p_task, (0.0 if key in learned else rho)
    yes = int(user.tasks.get(instance.task, 0))
    evidence.append(Evidence("afford", key, prior, prior_rho, -1, yes, 0, s))
    choice *= yielded(prior, prior_rho, yes, 0, s)[1]
    choice = _part_actions(instance, marginals, user, rho, s, evidence, choice, several)
    return evidence, (seen, seen), choice


def _part_actions(instance, marginals, user: UserEvidence, rho: float, s: float,
                  evidence: list, choice: float, several: frozenset = frozenset()) -> float:
    """The candidate's OA marginals at reliability ``rho``, each ⊕ the user's answers about
    it on the group, and — when its task has ``several`` ways in the frame — each
    part–action as the way of the task: the user's answers in that task alone, an IDM
    interval whose refusals are the task's answers that did not use it (listed only when
    there are some). Appended to ``evidence``; returns ``choice`` times their Pl,
    multiplied in turn."""
    actions, answers = marginals.actions, user.actions
    way = user.ways.get(instance.task, {}) if instance.task in several else {}
    answered = int(user.way_answers.get(instance.task, 0))
    for about in instance.actions:
        yes, no = answers.get(about, (0, 0))
        p = actions.get(about, 0.0)
        evidence.append(Evidence("action", about, p, rho, -1, int(yes), int(no), s))
        choice *= yielded(p, rho, yes, no, s)[1]
        if not way:
            continue
        yes, no = way.get(about, (0, 0))
        # every answer in the task that did without the part-action refused it as the way,
        # whichever candidates were proposed before (the refusals counted at the answers
        # are the floor)
        no = max(int(no), answered - int(yes))
        if no:
            evidence.append(Evidence("way", (*about, instance.task), 0.0, 0.0, -1,
                                     int(yes), no, s))
            choice *= yielded(0.0, 0.0, yes, no, s)[1]    # the answers alone: the IDM's Pl
    return choice


def _several_ways(instances: Sequence, objects: Mapping) -> frozenset:
    """The tasks with more than one applicable candidate among ``instances``: the tasks whose
    way the user chooses in this scene."""
    tasks = [i.task for i in instances]
    if len(set(tasks)) == len(tasks):          # one rule per task: nothing to check
        return frozenset()
    tasks = [i.task for i in instances if _detections(i, objects, 1.0) is not None]
    return frozenset(t for t in tasks if tasks.count(t) > 1)


def _frequencies_evidence(instance, objects: Mapping, marginals, rho: float, s: float,
                          user: UserEvidence, learned: frozenset, r: float,
                          frequencies: Mapping[str, float],
                          several: frozenset = frozenset()) -> tuple | None:
    """Frequencies policy: detections; the user's frequency u_g of the task (a Bayesian source
    on the group's frame); the learned habit at reliability ``r`` (vacuous if none); the OA
    marginals at reliability ρ_c, each ⊕ the user's answers. Returns what
    :func:`_yielding_evidence` returns."""
    evidence = _detections(instance, objects, 1.0)
    if evidence is None:
        return None
    seen = math.prod(ev.value for ev in evidence)
    key = (tuple(instance.objects), instance.task)
    u = float(frequencies.get(instance.task, 0.0))
    evidence.append(Evidence("chosen", key, u, 1.0))
    choice = u
    p_task = marginals.tasks.get(key, 0.0)
    if key in learned:
        evidence.append(Evidence("task", key, p_task, r, user.feedbacks))
        choice *= 1.0 - r * (1.0 - p_task)               # Pl of [r·p, 1 − r(1 − p)]
    else:
        evidence.append(Evidence("task", key, p_task, 0.0))
    choice = _part_actions(instance, marginals, user, rho, s, evidence, choice, several)
    return evidence, (seen, seen), choice


def _class_frequencies(instances: Sequence, group: tuple, priors, marginals) -> dict:
    """u_g with no answers: the group's class priors normalised over its candidates' tasks
    (what :class:`intent.frequencies.UserFrequencies` gives a group never answered)."""
    tasks = (priors if priors is not None else marginals).tasks
    return _prior_mean({i.task: float(tasks.get((group, i.task), 0.0)) for i in instances})


def _rule_interval(interval: tuple) -> "ds.Interval":
    return _RULES.get(interval) or _RULES.setdefault(interval, ds.Interval(*interval))


_RULES: dict[tuple, "ds.Interval"] = {}


def _candidate(instance, evidence, antecedent, result, share=None) -> FusedCandidate:
    bel, pl = float(result.bel), float(result.pl)
    signed = float(ds.signed_confidence(result))
    return FusedCandidate(instance, tuple(evidence), antecedent, bel, pl, abs(signed), signed,
                          float(ds.direction(result)), share)


def fuse_all(instances: Sequence, scene, marginals, *,
             policy: EvidencePolicy | None = None,
             feedback_counts: Mapping[tuple, int] | None = None,
             learned: Iterable[tuple] = (), mp_form: str = "material",
             priors=None, user: UserEvidence | None = None) -> list[FusedCandidate]:
    """The applicable candidates of ``instances`` (in their order), each with its interval.

    ``marginals`` has ``.tasks {(group, task): p}`` and ``.actions {(obj, part, action): p}``;
    an entry the engine does not have is 0 (OT/OA does not afford it).  ``learned`` lists the
    (group, task) pairs whose probability is a learned habit (not a class prior);
    ``feedback_counts`` gives the number of feedbacks per group, for the habit reliability.

    Under the yielding and shared policies the instances are the group's frame: ``priors``
    are the marginals without habits (the rule base's class priors), ``user`` what the user said
    about the group (its feedbacks, accepted tasks and action preferences; without it the
    feedbacks come from ``feedback_counts`` and there are no answers), and each candidate's
    interval is the rule's ⊙ of its plausibility transform on that frame.
    """
    policy = policy if policy is not None else EvidencePolicy()
    objects = {o.name: o for o in scene.objects}
    learned = learned if isinstance(learned, frozenset) else frozenset(learned)
    feedback_counts = feedback_counts or {}
    if not policy.yields:
        out = []
        for inst in instances:
            evidence = _evidence(inst, objects, marginals, policy, feedback_counts, learned)
            if evidence is None:
                continue
            antecedent = ds.Interval(*_conjoin(evidence))
            result = ds.modus_ponens(antecedent, _rule_interval(tuple(inst.interval)),
                                     form=mp_form)
            out.append(_candidate(inst, evidence, antecedent, result))
        return out
    if user is None:
        group = tuple(scene.group)
        user = UserEvidence(feedbacks=int(feedback_counts.get(group, 0))) \
            if feedback_counts else NO_USER
    s = policy.acceptance_strength
    several = _several_ways(instances, objects)
    if policy.mode == "frequencies":
        frequencies = user.frequencies
        if frequencies is None:
            frequencies = _class_frequencies(instances, tuple(scene.group), priors, marginals)
        evidence_of = partial(_frequencies_evidence, objects=objects, marginals=marginals,
                              rho=policy.current_reliability(user.current), s=s, user=user,
                              learned=learned, r=policy.habit_share, frequencies=frequencies,
                              several=several)
    else:
        evidence_of = partial(_yielding_evidence, objects=objects, marginals=marginals,
                              priors=priors, rho=policy.rule_base_reliability(user.feedbacks),
                              s=s, user=user, learned=learned,
                              h=policy.habit_trust(user.feedbacks), several=several)
    applicable = []
    for inst in instances:
        made = evidence_of(inst)
        if made is not None:
            applicable.append((inst, *made))
    # Which candidate the user means: Dempster's rule on the group's frame, whose contour is
    # the product of the choice sources' contours (Pl of the frequency, habit, OT and OA),
    # normalised over the candidates (the plausibility transform). The detections say
    # whether the scene is as seen, not which candidate: they stay antecedents of the
    # candidate, outside the normalisation (else a faint object would look certain).
    total = sum(choice for _, _, _, choice in applicable)
    out = []
    for inst, evidence, seen, choice in applicable:
        share = choice / total if total > 0 else 0.0
        antecedent = ds.Interval(seen[0] * share, seen[1] * share)
        result = ds.modus_ponens(antecedent, _rule_interval(tuple(inst.interval)),
                                 form=mp_form)
        out.append(_candidate(inst, evidence, antecedent, result, share))
    return out


def fuse(instance, scene, marginals, *, policy: EvidencePolicy | None = None,
         feedback_counts: Mapping[tuple, int] | None = None,
         learned: Iterable[tuple] = (), mp_form: str = "material", priors=None,
         user: UserEvidence | None = None) -> FusedCandidate | None:
    """One candidate from one fusion-rule instance, or None if the scene lacks a part it needs.

    The arguments are :func:`fuse_all`'s.  Under the yielding and shared policies the frame
    is this one candidate, so its share is 1: rank a group with :func:`rank_fused` /
    :func:`fuse_all`.
    """
    fused = fuse_all([instance], scene, marginals, policy=policy,
                     feedback_counts=feedback_counts, learned=learned, mp_form=mp_form,
                     priors=priors, user=user)
    return fused[0] if fused else None


def rank_fused(instances: Sequence, scene, marginals, *, rng: random.Random,
               policy: EvidencePolicy | None = None,
               feedback_counts: Mapping[tuple, int] | None = None,
               learned: Iterable[tuple] = (),
               mp_form: str = "material", priors=None,
               user: UserEvidence | None = None) -> list[FusedCandidate]:
    """All applicable candidates, best first: signed μ descending, exact ties at random.

    The arguments are :func:`fuse_all`'s.  One random key is drawn per candidate, in the
    instances' order, so a given RNG state always gives the same ordering.
    """
    fused = fuse_all(instances, scene, marginals, policy=policy,
                     feedback_counts=feedback_counts, learned=learned, mp_form=mp_form,
                     priors=priors, user=user)
    keys = [rng.random() for _ in fused]
    order = sorted(range(len(fused)),
                   key=lambda k: (-round(fused[k].direction, _TIE_DECIMALS), keys[k]))
    return [fused[k] for k in order]


def candidate_dicts(ranked: Sequence[FusedCandidate]) -> list[dict]:
    """SPEC §8 dicts, ranks from 1."""
    return [c.to_dict(k) for k, c in enumerate(ranked, start=1)]


def is_unsure(ranked: Sequence, threshold: float = UNSURE_MU) -> bool:
    """True when there is no candidate or the best one's signed μ is below ``threshold``.

    Signed μ, so that a best candidate that is more likely false than true (q < ½) is
    "unsure" however confident μ itself is about it being false.
    """
    if not ranked:
        return True
    best = ranked[0]
    signed = best.signed_mu if isinstance(best, FusedCandidate) else _signed_from_dict(best)
    return signed < threshold


def _signed_from_dict(candidate: Mapping) -> float:
    return float(ds.signed_confidence(candidate["bel"], candidate["pl"]))


__all__ = ["UNSURE_MU", "EvidencePolicy", "UserEvidence", "Evidence", "FusedCandidate", "fuse",
           "fuse_all", "rank_fused", "candidate_dicts", "is_unsure", "step_dict",
           "describe_step", "describe_steps"]
