"""The frequencies evidence policy (the default), re-derived from docs/ds.md's formulas.

A candidate's contour on the group's frame is the user's frequency u of its task, times the
Pl of the learned habit at reliability r ([r·p, 1 − r(1 − p)]), times the Pl of each OA
marginal discounted by ρ_c = κ_c/(κ_c + n̄) ⊕ the user's answers about it; the shares are
the contours normalised. The limits: with no answers it orders like the paper's fusion with
the class priors; with a large current evidence it orders like the user's frequencies; the
same frequencies with a small current evidence (after a change of the user) give the
affordances their weight back.
"""
import random

import pytest
from hypothesis import given, settings, strategies as st

from intent.errors import IntentError
from intent.reasoning.fused import EvidencePolicy, UserEvidence, fuse_all, rank_fused
from test_fused import KNIFE, G, Marginals, Obj, Scene
from test_fused_yielding import (ALL, POINT, PRIORS, normalised, pl_yield, ranked_tasks, shares,
                                 with_habits)

FREQ = EvidencePolicy(mode="frequencies", current_half_count=30.0, habit_share=0.3,
                      acceptance_strength=2.0)
NAMES = ("use", "grasp", "pass", "push")
SURE = Scene((Obj("knife", 1.0, {"holdingPart": 1.0, "cuttingPart": 1.0}),))


def test_frequencies_is_the_default_policy():
    assert EvidencePolicy().mode == "frequencies" and EvidencePolicy() == FREQ


def test_cold_start_shares_are_the_normalised_prior_times_the_oa_marginals():
    ranked = fuse_all(ALL, KNIFE, PRIORS, policy=FREQ, priors=PRIORS)
    a = PRIORS.actions
    pi = {t: PRIORS.tasks[(G, t)] / sum(PRIORS.tasks.values()) for t in NAMES}
    contour = {"use": pi["use"] * a[("knife", "holdingPart", "grasp")]
               * a[("knife", "cuttingPart", "cutWith")],
               "grasp": pi["grasp"] * a[("knife", "holdingPart", "grasp")],
               "pass": pi["pass"] * a[("knife", "cuttingPart", "grasp")],
               "push": pi["push"] * a[("knife", "holdingPart", "push")]}
    assert shares(ranked) == pytest.approx(normalised(contour))
    # the same shares as the yielding policy's cold start: both are the paper's product
    yielding = fuse_all(ALL, KNIFE, PRIORS, policy=EvidencePolicy(mode="yielding"),
                        priors=PRIORS)
    assert shares(ranked) == pytest.approx(shares(yielding))


def test_learned_group_by_hand():
    # u after the user's answers: use .5, grasp .1, pass .3, push .1; n̄ = 10 (ρ_c = 3/4);
    # Eq. 2 habits use .4, grasp .2, pass .3, push .1; the blade grasped 3 times for pass.
    u = {"use": 0.5, "grasp": 0.1, "pass": 0.3, "push": 0.1}
    habits = {"use": 0.4, "grasp": 0.2, "pass": 0.3, "push": 0.1}
    answers = {("knife", "holdingPart", "grasp"): (5, 0), ("knife", "cuttingPart", "cutWith"): (5, 0),
               ("knife", "cuttingPart", "grasp"): (3, 0)}
    user = UserEvidence(12, {"use": 5, "pass": 3}, answers, u, 10.0)
    learned = [(G, t) for t in habits]
    ranked = fuse_all(ALL, KNIFE, with_habits(habits), policy=FREQ, priors=PRIORS, user=user,
                      learned=learned)
    a, rho = PRIORS.actions, 30 / 40

    def oa(atom):
        return pl_yield(a[atom], rho, answers.get(atom, (0, 0))[0])

    contour = {t: u[t] * (1 - 0.3 * (1 - habits[t])) for t in NAMES}
    contour["use"] *= oa(("knife", "holdingPart", "grasp")) * oa(("knife", "cuttingPart", "cutWith"))
    contour["grasp"] *= oa(("knife", "holdingPart", "grasp"))
    contour["pass"] *= oa(("knife", "cuttingPart", "grasp"))
    contour["push"] *= oa(("knife", "holdingPart", "push"))
    assert shares(ranked) == pytest.approx(normalised(contour))
    assert ranked_tasks(with_habits(habits), FREQ, priors=PRIORS, user=user,
                        learned=learned) == ["use", "pass", "grasp", "push"]


@settings(max_examples=150, deadline=None)
@given(u=st.lists(st.floats(0.01, 1.0), min_size=4, max_size=4, unique=True),
       acts=st.lists(st.floats(0.0, 1.0), min_size=4, max_size=4), seed=st.integers(0, 99))
def test_with_much_current_evidence_the_users_frequencies_rule(u, acts, seed):
    freq = dict(zip(NAMES, u))
    priors = Marginals(tasks=PRIORS.tasks, actions=dict(zip(PRIORS.actions, acts)))
    user = UserEvidence(10 ** 9, {}, {}, freq, 10.0 ** 9)
    ranked = rank_fused(ALL, SURE, priors, rng=random.Random(seed), policy=FREQ, priors=priors,
                        user=user)                        # no habit learned: vacuous
    close = min(abs(a - b) for a in u for b in u if a != b)
    if close > 1e-6:
        assert [c.instance.task for c in ranked] == sorted(NAMES, key=lambda t: -freq[t])
    for c in ranked:
        assert c.share == pytest.approx(freq[c.instance.task] / sum(u), rel=1e-6)


def test_after_a_change_of_the_user_the_affordances_count_again():
    """The same frequencies: with n̄ = 200 they rule; with n̄ = 1 (the user changed) the
    OA marginals hold back the sequence they afford least (pass: the blade grasped)."""
    u = {"use": 0.2, "grasp": 0.2, "pass": 0.45, "push": 0.15}
    stable = UserEvidence(200, {}, {}, u, 200.0)
    changed = UserEvidence(200, {}, {}, u, 1.0)
    assert ranked_tasks(PRIORS, FREQ, SURE, priors=PRIORS, user=stable)[0] == "pass"
    after = shares(fuse_all(ALL, SURE, PRIORS, policy=FREQ, priors=PRIORS, user=changed))
    # ρ_c = 30/31: grasp 0.2 · 0.90, use 0.2 · 0.90 · 0.95, pass 0.45 · 0.32, push 0.15 · 0.23
    assert sorted(after, key=lambda t: -after[t]) == ["grasp", "use", "pass", "push"]
    assert after["pass"] < shares(fuse_all(ALL, SURE, PRIORS, policy=FREQ, priors=PRIORS,
                                           user=stable))["pass"]


def test_the_habit_reorders_only_what_the_frequencies_hold_equal():
    u = {"use": 0.3, "grasp": 0.3, "pass": 0.2, "push": 0.2}
    user = UserEvidence(40, {}, {}, u, 10.0 ** 6)
    habits = {"use": 0.1, "grasp": 0.6, "pass": 0.9, "push": 0.1}
    order = ranked_tasks(with_habits(habits), FREQ, SURE, priors=PRIORS, user=user,
                         learned=[(G, t) for t in habits])
    # grasp beats use (equal u, better habit); pass beats push likewise; but the habit's
    # 0.9 for pass does not lift it over use: 0.2 · 0.97 < 0.3 · 0.73
    assert order == ["grasp", "use", "pass", "push"]


def test_explain_names_the_users_frequency():
    user = UserEvidence(4, {"use": 4}, {}, {"use": 0.7, "grasp": 0.1, "pass": 0.1,
                                            "push": 0.1}, 4.0)
    ranked = rank_fused(ALL, KNIFE, PRIORS, rng=random.Random(0), policy=FREQ, priors=PRIORS,
                        user=user)
    text = "\n".join(ranked[0].explain())
    for piece in ("chosen(use, knife)", "the user's frequencies since the user last changed",
                  "OA at reliability 0.882", "share P ="):
        assert piece in text


def test_bad_settings_are_refused():
    with pytest.raises(IntentError, match="current_half_count=0: must be > 0"):
        EvidencePolicy(current_half_count=0)
    with pytest.raises(IntentError, match=r"habit_share=1.5: must be in \[0, 1\]"):
        EvidencePolicy(habit_share=1.5)
    assert EvidencePolicy(mode="frequencies").current_reliability(30) == 0.5


def test_the_point_policy_ignores_the_frequencies():
    user = UserEvidence(50, {}, {}, {"use": 0.01, "grasp": 0.01, "pass": 0.97, "push": 0.01},
                        50.0)
    a = [(c.instance.rule, c.bel) for c in fuse_all(ALL, KNIFE, PRIORS, policy=POINT)]
    b = [(c.instance.rule, c.bel) for c in fuse_all(ALL, KNIFE, PRIORS, policy=POINT, user=user,
                                                    priors=PRIORS)]
    assert a == b
