r"""Evidence policies: how the numbers of one ranking become belief intervals (SPEC §7).

A fused candidate's antecedents (detections, the task, its part–actions) are binary
propositions, each an interval [Bel, Pl]. :class:`EvidencePolicy` says how each number
becomes one, and how the conjoined antecedents become the candidate's interval. Five
policies (``MODES``); the math and its sources are in ``docs/ds.md``.

``"point"`` — the paper's fixed-interval fusion: every probability p is [p, p]; the task is
the engine's task marginal (the class prior, or the user's learned habit where there is
one). The candidate is ``E ⊙ R`` with E the ⊗ of its antecedents.

``"reliability"`` — the same with each source discounted by a reliability r, [r·p, 1 − r(1 − p)]
(Shafer's discounting); a habit's r grows with its feedbacks.

``"yielding"`` — the rule base's affordances give way to the user's own evidence. For the
focus group g with n feedbacks the rule base is a source of reliability

.. math::  \rho(n) = \kappa / (\kappa + n)   \qquad (\kappa = \text{affordance\_half\_count})

and its OT class prior p of the task and OA marginal p of each part–action are discounted by
ρ, then combined (Dempster's rule on {x, ¬x}) with what the user said about that
proposition: k acceptances and j refusals as the imprecise Dirichlet model's interval
[k/(N+s), 1 − j/(N+s)] (s = ``acceptance_strength``). Where the candidate's task has several
ways in the scene, each part–action is also, as the way of that task, a proposition whose
only evidence is the user's answers in the task: the same interval, k_T of the task's N_T
acceptances having used it and j_T = N_T − k_T not (its Pl 1 if every one did). The learned habit
of the task is a point [p, p] (vacuous [0, 1] while nothing is learned for the group). The
candidates of the group are then one frame Θ_g: by Dempster's rule the combination's
contour is the product of the sources' contours, so candidate c gets the plausibility
transform

.. math::  P(c) = \mathrm{Pl}_E(c) \,/\, \sum_{c'} \mathrm{Pl}_E(c'),
           \qquad \mathrm{Pl}_E(c) = \prod_i \mathrm{Pl}_i(c)

(Cobb & Shenoy 2006), and the rule's ⊙ turns [P(c), P(c)] into the candidate's interval.
At the cold start (n = 0, no answers) P orders like the paper's fusion with the class
priors; as n grows ρ → 0, every part–action the user confirmed has Pl → 1, and P orders
like the learned habits.

``"shared"`` — the yielding policy with the learned habit discounted too, by the reliability
the rule base has lost: the habit's p becomes [(1 − ρ)p, 1 − (1 − ρ)(1 − p)].
The two sources share one unit of trust, ρ(n) to the rule base and 1 − ρ(n) to what n
answers taught the learner, so that a habit learned from a handful of answers only reorders
what the affordances hold nearly equal, and after many the affordances only break the
habit's ties.

``"frequencies"`` — the default: the user's own frequencies since the user last changed
(:class:`intent.frequencies.UserFrequencies`: changepoint detection over all of the user's
answers, the rule base's class priors its Dirichlet mean) are a Bayesian source on the
group's frame, contour u_g(c's task). The rule base's OA marginals are discounted by the
reliability the user's current evidence n̄_g leaves them,

.. math::  \rho_c(\bar n_g) = \kappa_c / (\kappa_c + \bar n_g)
           \qquad (\kappa_c = \text{current\_half\_count})

each ⊕ the user's answers about it, and with its way of the task, as under ``yielding``;
the learned habit of the task is a source of reliability ``habit_share`` r,
[r·p, 1 − r(1 − p)]. The candidate's share is the
plausibility transform of the product of these contours. At the cold start u_g is the
normalised OT prior and ρ_c = 1 (the paper's fusion with the class priors); with a stable
user n̄_g grows, ρ_c → 0 and the user's frequencies rule; after a change found in the other
groups' answers n̄_g falls, and the affordances count again for what the user has not shown
since.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Mapping

from intent import ds
from intent.errors import IntentError

#: The policies, the paper's first.
MODES = ("point", "reliability", "yielding", "shared", "frequencies")
#: What ``EvidencePolicy()`` is.
DEFAULT_MODE = "frequencies"


@dataclass(frozen=True)
class UserEvidence:
    """What the user has said about the focus group, for the yielding and frequencies policies.

    ``feedbacks``: the group's time-steps (the habit evidence n); ``tasks``: {task: times
    accepted}; ``actions``: the learned action preferences of the group, {(object, part,
    action): (accepted, refused)} (:class:`intent.preferences.ActionPreferences`).
    For the frequencies policy: ``frequencies`` u_g {task: p} and ``current`` n̄_g
    (:class:`intent.frequencies.UserFrequencies`); None: the normalised class priors, n̄ = 0.
    ``ways``: the answers about each part–action as the way of each task, {task: {(object,
    part, action): (accepted, refused)}} (:meth:`intent.preferences.ActionPreferences.ways`),
    and ``way_answers`` {task: N_T}, the task's accepted answers that named their sequence
    (:meth:`~intent.preferences.ActionPreferences.answers`).
    """

    feedbacks: int = 0
    tasks: Mapping[str, int] = field(default_factory=dict)
    actions: Mapping[tuple, tuple] = field(default_factory=dict)
    frequencies: Mapping[str, float] | None = None
    current: float = 0.0
    ways: Mapping[str, Mapping[tuple, tuple]] = field(default_factory=dict)
    way_answers: Mapping[str, int] = field(default_factory=dict)


NO_USER = UserEvidence()


@dataclass(frozen=True)
class EvidencePolicy:
    """Turns the numbers of one ranking into belief intervals (module docstring).

    ``mode``: one of :data:`MODES` (default :data:`DEFAULT_MODE`).

    ``reliability`` mode's reliabilities: detections ``detection_reliability``; OA action
    marginals ``action_reliability``; an OT class prior no user confirmed
    ``prior_reliability``; a habit learned from n feedbacks
    ``r(n) = r_0 + (1 − r_0) · n / (n + habit_half_count)``.

    ``yielding`` and ``shared`` modes: the rule base's reliability ``κ / (κ + n)`` with κ =
    ``affordance_half_count`` (halved after κ feedbacks of the group); ``acceptance_strength``
    s: how many answers the ignorance of the imprecise Dirichlet model is worth. ``shared``
    gives the learned habit the rest, ``n / (κ + n)``.

    ``frequencies`` mode: the OA marginals' reliability ``κ_c / (κ_c + n̄)`` with κ_c =
    ``current_half_count``; the learned habit's reliability ``habit_share``.
    """

    mode: str = DEFAULT_MODE
    detection_reliability: float = 1.0
    action_reliability: float = 0.9
    prior_reliability: float = 0.8
    habit_half_count: float = 5.0
    affordance_half_count: float = 10.0
    acceptance_strength: float = 2.0
    current_half_count: float = 30.0
    habit_share: float = 0.3

    def __post_init__(self):
        if self.mode not in MODES:
            raise IntentError(f"evidence mode {self.mode!r}: expected one of {', '.join(MODES)}")
        for name in ("detection_reliability", "action_reliability", "prior_reliability",
                     "habit_share"):
            value = getattr(self, name)
            if not 0.0 <= value <= 1.0:
                raise IntentError(f"evidence policy {name}={value}: must be in [0, 1]")
        for name in ("habit_half_count", "affordance_half_count", "acceptance_strength",
                     "current_half_count"):
            value = getattr(self, name)
            if not (value > 0 and math.isfinite(value)):
                raise IntentError(f"evidence policy {name}={value}: must be > 0")

    @classmethod
    def named(cls, policy) -> "EvidencePolicy":
        """``policy`` itself, or the policy of that mode name (``"yielding"``), or the default."""
        if policy is None:
            return cls()
        if isinstance(policy, EvidencePolicy):
            return policy
        if isinstance(policy, str):
            return cls(mode=policy)
        raise IntentError(f"evidence policy: expected a mode name ({', '.join(MODES)}) or an "
                          f"EvidencePolicy, got {type(policy).__name__}")

    @property
    def yields(self) -> bool:
        """True for the policies whose candidates share the group's frame (``yielding``,
        ``shared``, ``frequencies``)."""
        return self.mode in ("yielding", "shared", "frequencies")

    def habit_reliability(self, n_feedbacks: int) -> float:
        """r(n) for a task probability learned from ``n_feedbacks`` (r(0) = prior)."""
        r0 = self.prior_reliability
        n = max(0, int(n_feedbacks))
        return r0 + (1.0 - r0) * n / (n + self.habit_half_count)

    def habit_trust(self, n_feedbacks: int) -> float:
        """The learned habit's reliability on the group's frame: 1 − ρ(n) under ``shared``,
        1 (a point) under ``yielding``."""
        return 1.0 - self.rule_base_reliability(n_feedbacks) if self.mode == "shared" else 1.0

    def rule_base_reliability(self, n_feedbacks: int) -> float:
        """ρ(n) = κ / (κ + n): the yielding policy's trust in the rule base's affordances."""
        k = self.affordance_half_count
        return k / (k + max(0, int(n_feedbacks)))

    def current_reliability(self, current: float) -> float:
        """ρ_c(n̄) = κ_c / (κ_c + n̄): the frequencies policy's trust in the OA affordances."""
        k = self.current_half_count
        return k / (k + max(0.0, float(current)))

    # The reliability each kind of evidence gets; 1.0 in point mode ([p, p]).
    def detection_r(self) -> float:
        return self.detection_reliability if self.mode == "reliability" else 1.0

    def action_r(self) -> float:
        return self.action_reliability if self.mode == "reliability" else 1.0

    def task_r(self, n_feedbacks: int = 0) -> float:
        return self.habit_reliability(n_feedbacks) if self.mode == "reliability" else 1.0

    def detection(self, confidence: float) -> "ds.Interval":
        return ds.from_probability(confidence, self.detection_r())

    def action(self, p: float) -> "ds.Interval":
        return ds.from_probability(p, self.action_r())

    def task(self, p: float, n_feedbacks: int = 0) -> "ds.Interval":
        return ds.from_probability(p, self.task_r(n_feedbacks))


def yielded(p: float, reliability: float, accepted: int, refused: int,
            strength: float) -> tuple[float, float]:
    """[Bel, Pl] of the rule base's p at ``reliability`` ⊕ the user's answers (Dempster).

    The same numbers as ``ds.fuse(ds.from_probability(p, r), ds.from_counts(k, j, s))`` (a
    test checks it), on floats because a warm re-rank computes one per antecedent. The
    conflict K < 1 always: the answers keep s/(N+s) > 0 on ignorance.
    """
    ta, fa = reliability * p, reliability * (1.0 - p)
    if not accepted and not refused:      # no answers: the vacuous source, the discount alone
        return ta, 1.0 - fa
    tha = 1.0 - ta - fa
    total = accepted + refused + strength
    tb, fb = accepted / total, refused / total
    thb = strength / total
    m_true = ta * tb + ta * thb + tha * tb
    m_false = fa * fb + fa * thb + tha * fb
    keep = m_true + m_false + tha * thb
    bel, pl = m_true / keep, 1.0 - m_false / keep
    return min(bel, pl), pl


#: What each policy does once the user's habits are learned, in one sentence (reports).
MECHANISMS = {
    "point": "ranks by Bel = Bel(rule) · p(task) · Π p(action) · Π confidences, the "
             "learned habit times a fixed affordance factor per task",
    "reliability": "discounts every source by its reliability, a habit's growing with its "
                   "feedbacks, so the fixed affordance factors weaken but stay",
    "yielding": "discounts the rule base's OT prior and OA marginals by κ/(κ + n) as the "
                "group's feedbacks n grow, so the learned habit orders the tasks and every "
                "part-action the user confirmed no longer counts against its sequence",
    "shared": "splits one unit of trust between the rule base, κ/(κ + n), and the learned "
              "habit, the rest, so a habit from few answers only reorders near-ties",
    "frequencies": "ranks by the user's own frequencies since the user last changed, the "
                   "rule base's affordances discounted by κ_c/(κ_c + n̄) as the user's "
                   "current evidence n̄ about the group grows and every part-action the "
                   "user confirmed no longer counting against its sequence; the Eq. 2 habit "
                   f"at reliability {EvidencePolicy.habit_share} reorders only what the "
                   "frequencies hold nearly equal",
}


__all__ = ["MODES", "DEFAULT_MODE", "MECHANISMS", "EvidencePolicy", "UserEvidence", "NO_USER",
           "yielded"]
