"""The yielding evidence policy (intent.reasoning.policy, intent.reasoning.fused), re-derived.

Every number is recomputed here from the formulas of docs/ds.md, written out without
intent.ds: Shafer's discounting of the rule base's p at ρ = κ/(κ + n), the imprecise
Dirichlet model of k yes / j no answers with strength s, Dempster's rule on {x, ¬x}, the
product of the choice contours normalised over the group's candidates, the detections as
antecedents, the rule's ⊙. And the policy's two limits: at the cold start it orders like the
paper's fusion with the class priors; after many feedbacks it orders like the habits.
"""
import random

import pytest
from hypothesis import given, settings, strategies as st

from intent.errors import IntentError
from intent.reasoning.fused import (EvidencePolicy, UserEvidence, fuse, fuse_all, is_unsure,
                                    rank_fused)
from intent.reasoning.policy import yielded
from test_fused import GRASP, KNIFE, MARG, PASS, USE, G, Instance, Marginals, Obj, Scene, Step

YIELD = EvidencePolicy(mode="yielding", affordance_half_count=10.0, acceptance_strength=2.0)
POINT = EvidencePolicy(mode="point")
PUSH = Instance("r17", "push", G, (("knife", "holdingPart"),),
                (("knife", "holdingPart", "push"),), (Step("push", "knife", "holdingPart"),))
ALL = [USE, GRASP, PASS, PUSH]
#: class priors (the habit-free marginals) and the OA marginals of the hand-made knife
PRIORS = Marginals(tasks={(G, "use"): 0.9, (G, "grasp"): 0.5, (G, "pass"): 0.6,
                          (G, "push"): 0.3},
                   actions={("knife", "holdingPart", "grasp"): 0.9,
                            ("knife", "cuttingPart", "cutWith"): 0.95,
                            ("knife", "cuttingPart", "grasp"): 0.3,
                            ("knife", "holdingPart", "push"): 0.2})


def dempster_binary(a, b):
    """(m(x), m(¬x), m(Θ)) of two binary mass functions combined by Dempster's rule."""
    (ta, fa, ha), (tb, fb, hb) = a, b
    k = ta * fb + fa * tb
    t = (ta * tb + ta * hb + ha * tb) / (1 - k)
    f = (fa * fb + fa * hb + ha * fb) / (1 - k)
    return t, f, 1 - t - f


def pl_yield(p, rho, yes=0, no=0, s=2.0):
    """Pl of (p discounted by rho) ⊕ (IDM of yes/no with strength s)."""
    n = yes + no + s
    _, f, _ = dempster_binary((rho * p, rho * (1 - p), 1 - rho), (yes / n, no / n, s / n))
    return 1 - f


def with_habits(habits):
    """Marginals whose task entries are the learned habits (OA unchanged)."""
    return Marginals(tasks={(G, t): p for t, p in habits.items()}, actions=PRIORS.actions)


def shares(candidates):
    return {c.instance.task: c.share for c in candidates}


def normalised(contour):
    total = sum(contour.values())
    return {t: v / total for t, v in contour.items()}


def ranked_tasks(marginals, policy, scene=KNIFE, **options):
    """The tasks of ``ALL`` as ranked under ``policy`` (ties broken by Random(0))."""
    return [c.instance.task for c in rank_fused(ALL, scene, marginals, rng=random.Random(0),
                                                policy=policy, **options)]


# --- the interval of one proposition ---------------------------------------------------

@settings(max_examples=200, deadline=None)
@given(p=st.floats(0, 1), rho=st.floats(0, 1), yes=st.integers(0, 50), no=st.integers(0, 50),
       s=st.floats(0.01, 20))
def test_yielded_is_discounting_then_dempster_with_the_answers(p, rho, yes, no, s):
    from intent import ds
    bel, pl = yielded(p, rho, yes, no, s)
    slow, _ = ds.fuse(ds.from_probability(p, rho), ds.from_counts(yes, no, s))
    assert (bel, pl) == pytest.approx((slow.bel, slow.pl), abs=1e-12)
    assert pl == pytest.approx(pl_yield(p, rho, yes, no, s), abs=1e-12)
    assert 0.0 <= bel <= pl <= 1.0


def test_yielded_by_hand():
    # p = 0.3, ρ = 1/2: rule base (0.15, 0.35, 0.5); 3 yes with s = 2: (0.6, 0, 0.4).
    # K = 0.35·0.6 = 0.21; m(¬x) = 0.35·0.4 / 0.79; Pl = 1 − 0.14/0.79.
    bel, pl = yielded(0.3, 0.5, 3, 0, 2.0)
    assert pl == pytest.approx(1 - 0.14 / 0.79)
    assert bel == pytest.approx((0.15 * 0.6 + 0.15 * 0.4 + 0.5 * 0.6) / 0.79)
    assert yielded(0.3, 1.0, 0, 0, 2.0) == pytest.approx((0.3, 0.3))   # no answers: p
    assert yielded(0.3, 0.0, 0, 0, 2.0) == pytest.approx((0.0, 1.0))   # no trust: vacuous
    assert yielded(0.3, 1.0, 0, 4, 2.0)[1] < 0.3                        # refusals: less


def test_rule_base_reliability_halves_after_kappa_feedbacks():
    assert YIELD.rule_base_reliability(0) == 1.0
    assert YIELD.rule_base_reliability(10) == pytest.approx(0.5)
    assert YIELD.rule_base_reliability(90) == pytest.approx(0.1)


# --- one group's candidates -----------------------------------------------------------

def test_cold_start_shares_are_the_paper_product_normalised():
    ranked = fuse_all(ALL, KNIFE, PRIORS, policy=YIELD, priors=PRIORS)
    a = PRIORS.actions
    contour = {"use": 0.9 * a[("knife", "holdingPart", "grasp")]
               * a[("knife", "cuttingPart", "cutWith")],
               "grasp": 0.5 * a[("knife", "holdingPart", "grasp")],
               "pass": 0.6 * a[("knife", "cuttingPart", "grasp")],
               "push": 0.3 * a[("knife", "holdingPart", "push")]}
    total = sum(contour.values())
    assert shares(ranked) == pytest.approx({t: v / total for t, v in contour.items()})
    detections = {"use": 0.9 * 0.8 * 0.7, "grasp": 0.9 * 0.8, "pass": 0.9 * 0.7,
                  "push": 0.9 * 0.8}
    for c in ranked:
        t = c.instance.task
        assert c.bel == pytest.approx(0.8 * detections[t] * contour[t] / total)
        assert c.pl == pytest.approx(1.0)
    assert sum(shares(ranked).values()) == pytest.approx(1.0)


def test_learned_group_by_hand():
    # n = 10 feedbacks: ρ = 1/2. Habits use 0.5, grasp 0.2, pass 0.25, push 0.05; the user
    # accepted use 6 times (grasp-holding and cutWith with it), pass 4 times.
    habits = {"use": 0.5, "grasp": 0.2, "pass": 0.25, "push": 0.05}
    user = UserEvidence(10, {"use": 6, "pass": 4},
                        {("knife", "holdingPart", "grasp"): (6, 0),
                         ("knife", "cuttingPart", "cutWith"): (6, 0),
                         ("knife", "cuttingPart", "grasp"): (4, 0)})
    learned = [(G, t) for t in habits]
    ranked = fuse_all(ALL, KNIFE, with_habits(habits), policy=YIELD, priors=PRIORS,
                      user=user, learned=learned)
    a = PRIORS.actions
    contour = {
        "use": 0.5 * pl_yield(0.9, 0.5, 6) * pl_yield(a[("knife", "holdingPart", "grasp")], 0.5, 6)
        * pl_yield(a[("knife", "cuttingPart", "cutWith")], 0.5, 6),
        "grasp": 0.2 * pl_yield(0.5, 0.5) * pl_yield(a[("knife", "holdingPart", "grasp")], 0.5, 6),
        "pass": 0.25 * pl_yield(0.6, 0.5, 4) * pl_yield(a[("knife", "cuttingPart", "grasp")], 0.5, 4),
        "push": 0.05 * pl_yield(0.3, 0.5) * pl_yield(a[("knife", "holdingPart", "push")], 0.5),
    }
    assert shares(ranked) == pytest.approx(normalised(contour))
    # the grasp of the blade was confirmed 4 times: pass now leads grasp, as the habits say
    assert ranked_tasks(with_habits(habits), YIELD, priors=PRIORS, user=user,
                        learned=learned) == ["use", "pass", "grasp", "push"]
    # the fixed 0.3 holds pass back
    assert ranked_tasks(with_habits(habits), POINT, learned=learned) == \
        ["use", "grasp", "pass", "push"]


unit = st.floats(0.0, 1.0, allow_nan=False)
positive = st.floats(0.05, 1.0, allow_nan=False)


@settings(max_examples=150, deadline=None)
@given(conf=positive, hold=positive, blade=positive,
       tasks=st.lists(unit, min_size=4, max_size=4),
       acts=st.lists(unit, min_size=4, max_size=4), seed=st.integers(0, 99))
def test_cold_start_orders_like_the_paper_fusion_with_the_class_priors(conf, hold, blade,
                                                                       tasks, acts, seed):
    scene = Scene((Obj("knife", conf, {"holdingPart": hold, "cuttingPart": blade}),))
    names = ("use", "grasp", "pass", "push")
    marg = Marginals(tasks={(G, t): p for t, p in zip(names, tasks)},
                     actions=dict(zip(PRIORS.actions, acts)))
    point = rank_fused(ALL, scene, marg, rng=random.Random(seed), policy=POINT)
    yielding = rank_fused(ALL, scene, marg, rng=random.Random(seed), policy=YIELD, priors=marg)
    key = {c.instance.rule: c.bel for c in point}
    # same order up to ties: Bel under yielding is the point Bel over one common constant
    ordered = [key[c.instance.rule] for c in yielding]
    assert ordered == sorted(ordered, reverse=True) or \
        all(abs(a - b) < 1e-9 for a, b in zip(ordered, sorted(ordered, reverse=True)))
    total = sum(c.share for c in yielding)
    assert total == pytest.approx(1.0) or total == 0.0


@settings(max_examples=150, deadline=None)
@given(habits=st.lists(st.floats(0.01, 1.0), min_size=4, max_size=4, unique=True),
       acts=st.lists(unit, min_size=4, max_size=4), answered=st.booleans(),
       seed=st.integers(0, 99))
def test_after_many_feedbacks_the_habits_rule(habits, acts, answered, seed):
    names = ("use", "grasp", "pass", "push")
    learned = {t: p for t, p in zip(names, habits)}
    priors = Marginals(tasks=PRIORS.tasks, actions=dict(zip(PRIORS.actions, acts)))
    marg = Marginals(tasks={(G, t): p for t, p in learned.items()}, actions=priors.actions)
    sure = Scene((Obj("knife", 1.0, {"holdingPart": 1.0, "cuttingPart": 1.0}),))
    answers = ({a: (50, 0) for a in priors.actions}, {t: 50 for t in names}) if answered \
        else ({}, {})
    user = UserEvidence(10 ** 9, answers[1], answers[0])
    ranked = rank_fused(ALL, sure, marg, rng=random.Random(seed), policy=YIELD, priors=priors,
                        user=user, learned=[(G, t) for t in names])
    by_habit = sorted(names, key=lambda t: -learned[t])
    close = min(abs(a - b) for a in habits for b in habits if a != b)
    if close > 1e-6:
        assert [c.instance.task for c in ranked] == by_habit
    for c in ranked:
        assert c.share == pytest.approx(learned[c.instance.task] / sum(habits), rel=1e-6)


def test_a_faint_object_lowers_every_candidate_and_is_not_normalised_away():
    faint = Scene((Obj("knife", 0.1, {"holdingPart": 0.8, "cuttingPart": 0.7}),))
    strong = {c.instance.task: c.bel for c in fuse_all(ALL, KNIFE, PRIORS, policy=YIELD,
                                                       priors=PRIORS)}
    weak = fuse_all(ALL, faint, PRIORS, policy=YIELD, priors=PRIORS)
    for c in weak:
        assert c.bel == pytest.approx(strong[c.instance.task] * 0.1 / 0.9)
    assert is_unsure(sorted(weak, key=lambda c: -c.direction))


def test_refusals_of_a_part_action_lower_its_sequence():
    user = UserEvidence(3, {}, {("knife", "cuttingPart", "grasp"): (0, 3)})
    before = shares(fuse_all(ALL, KNIFE, PRIORS, policy=YIELD, priors=PRIORS,
                             user=UserEvidence(3)))
    after = shares(fuse_all(ALL, KNIFE, PRIORS, policy=YIELD, priors=PRIORS, user=user))
    assert after["pass"] < before["pass"]
    assert all(after[t] > before[t] for t in ("use", "grasp", "push"))


# A second way to pass the hand-made knife: by its handle.
PASS_BY_HANDLE = Instance("r90", "pass", G, (("knife", "holdingPart"),),
                          (("knife", "holdingPart", "grasp"),),
                          (Step("grasp", "knife", "holdingPart"), Step("handOver", "knife", None)))


@pytest.mark.parametrize("mode", ["yielding", "shared", "frequencies"])
def test_a_ways_answers_order_the_ways_of_that_task_alone(mode):
    """Contours by hand: where the task has two ways in the frame, each part-action of a way
    has the IDM Pl 1 − j/(N_T + s), j = N_T − k of the task's N_T answers did without it, and
    it multiplies the contour of that task's candidates that use it, nothing else; the
    group's answers about the part-action (the handle grasp accepted 5 times) are apart."""
    policy = EvidencePolicy(mode=mode)
    s = policy.acceptance_strength
    instances = ALL + [PASS_BY_HANDLE]
    hold, blade = ("knife", "holdingPart", "grasp"), ("knife", "cuttingPart", "grasp")
    group = {hold: (5, 0), blade: (3, 0)}

    def user(ways=None, tasks=None, named=None):
        # pass by the handle once, by the blade 3 times, every answer naming its sequence
        return UserEvidence(8, tasks or {"grasp": 4, "pass": 4}, group, ways=ways or {},
                            way_answers=named or {"grasp": 4, "pass": 4})

    def by_rule(evidence, frame=instances):
        return {c.instance.rule: c.share for c in fuse_all(frame, KNIFE, PRIORS, policy=policy,
                                                           priors=PRIORS, user=evidence)}

    before = by_rule(user())
    ways = {"pass": {hold: (1, 0), blade: (3, 0)}, "grasp": {hold: (4, 0)}}
    after = by_rule(user(ways))
    contour = dict(before)
    contour["r90"] *= 1 - 3 / (4 + s)
    contour[PASS.rule] *= 1 - 1 / (4 + s)
    assert after == pytest.approx(normalised(contour))
    # the same whichever way was proposed first: the refusals counted at the answers
    # (the handle refused before each blade pass) add nothing to the answers that did without
    refused = {"pass": {hold: (1, 3), blade: (3, 0)}, "grasp": {hold: (4, 0)}}
    assert by_rule(user(refused)) == pytest.approx(after)
    # ... but are its floor: refusals the task's answers do not explain still count
    contour = dict(before)
    contour["r90"] *= 1 - 5 / (6 + s)
    contour[PASS.rule] *= 1 - 1 / (4 + s)
    assert by_rule(user({"pass": {hold: (1, 5), blade: (3, 0)}})) == pytest.approx(
        normalised(contour))
    # a yes given as a task name (a fifth pass, its way unknown) refuses no way: N_T is the
    # answers that named their sequence, not the task's acceptances
    five = {"grasp": 4, "pass": 5}
    contour = by_rule(user(tasks=five))
    contour["r90"] *= 1 - 3 / (4 + s)
    contour[PASS.rule] *= 1 - 1 / (4 + s)
    assert by_rule(user(ways, tasks=five)) == pytest.approx(normalised(contour))
    # a task with one way in the frame has no way to choose: its answers change nothing
    assert by_rule(user(ways), ALL) == by_rule(user(), ALL)
    handle = [c for c in fuse_all(instances, KNIFE, PRIORS, policy=policy, priors=PRIORS,
                                  user=user(ways)) if c.instance.rule == "r90"][0]
    way = [e for e in handle.evidence if e.kind == "way"][0]
    assert (way.label, way.interval.bel, way.interval.pl) == \
        ("pass by grasp(knife, holdingPart)", 1 / (4 + s), pytest.approx(1 - 3 / (4 + s)))
    assert "the user's 4 answers for pass: 1 took it, 3 did without" in "\n".join(
        handle.explain())
    # a way the task's answers always used lists no evidence
    fused = fuse_all(instances, KNIFE, PRIORS, policy=policy, priors=PRIORS,
                     user=user({"pass": {hold: (4, 0)}}))
    assert not any(e.kind == "way" and e.about[:3] == hold for c in fused for e in c.evidence)


def test_no_plausible_candidate_gives_zero_shares_not_nan():
    nothing = Marginals(tasks={(G, t): 0.0 for t in ("use", "grasp", "pass", "push")},
                        actions={a: 0.0 for a in PRIORS.actions})
    ranked = fuse_all(ALL, KNIFE, nothing, policy=YIELD, priors=nothing)
    assert [c.share for c in ranked] == [0.0] * 4
    assert all(c.bel == 0.0 and c.pl == 1.0 for c in ranked)


def test_without_priors_a_learned_task_has_no_class_prior_to_yield():
    learned = [(G, "use")]
    c = fuse(USE, KNIFE, with_habits({"use": 0.4}), policy=YIELD, learned=learned)
    afford = [e for e in c.evidence if e.kind == "afford"][0]
    assert (afford.interval.bel, afford.interval.pl) == (0.0, 1.0)
    assert c.share == 1.0                         # one candidate: a frame of one


def test_explain_shows_the_share_and_every_source():
    ranked = rank_fused(ALL, KNIFE, PRIORS, rng=random.Random(0), policy=YIELD, priors=PRIORS,
                        user=UserEvidence(10, {"use": 2}, {("knife", "holdingPart", "grasp"):
                                                           (2, 0)}))
    use = [c for c in ranked if c.instance.task == "use"][0]
    text = "\n".join(use.explain())
    for piece in ("share P =", "affords(use, knife)", "OT at reliability 0.500 ⊕ 2 yes",
                  "OA at reliability 0.500 ⊕ 2 yes", "no habit learned (vacuous)", "⊗ evidence"):
        assert piece in text


def test_policies_by_name_and_bad_settings():
    assert EvidencePolicy.named("point").mode == "point"
    assert EvidencePolicy.named(None) == EvidencePolicy()
    assert EvidencePolicy.named(YIELD) is YIELD
    with pytest.raises(IntentError, match="expected one of point, reliability, yielding"):
        EvidencePolicy.named("fuzzy")
    with pytest.raises(IntentError, match="expected a mode name"):
        EvidencePolicy.named(3)
    with pytest.raises(IntentError, match="affordance_half_count"):
        EvidencePolicy(affordance_half_count=0)
    with pytest.raises(IntentError, match="acceptance_strength"):
        EvidencePolicy(acceptance_strength=float("inf"))


def test_the_point_policy_is_untouched_by_user_evidence():
    user = UserEvidence(50, {"pass": 40}, {("knife", "cuttingPart", "grasp"): (40, 0)})
    a = [(c.instance.rule, c.bel) for c in fuse_all(ALL, KNIFE, MARG, policy=POINT)]
    b = [(c.instance.rule, c.bel) for c in fuse_all(ALL, KNIFE, MARG, policy=POINT, user=user,
                                                    priors=PRIORS)]
    assert a == b
