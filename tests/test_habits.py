"""Habit learners: the paper's Eq. 2 checked by hand, the better learners, serialisation."""
import json
import random
from fractions import Fraction as F

import pytest

from intent.errors import IntentError
from intent.habits import (LEARNERS, ChangepointLearner, DirichletLearner, DirichletMixtureLearner,
                           Eq2Learner, Learner, as_group, group_key, make_learner)

PRIORS = {"use": 0.9, "pass": 0.8, "grasp": 0.6}


def eq2_by_hand(feedback, order, alpha=F(1, 10), p=F(1, 10)):
    """p after each step, in exact fractions, written out from Eq. 2 for short sequences."""
    out = []
    for n in range(1, len(feedback) + 1):
        seen = feedback[:n]  # oldest first
        ranked = list(reversed(seen)) if order == "recent-first" else seen
        num = sum(F(f, i + 1) for i, f in enumerate(ranked, start=1))
        den = sum(F(1, i + 1) for i in range(1, n + 1))
        p = (1 - alpha) * p + alpha * num / den
        out.append(p)
    return out


def test_eq2_numbers_by_hand_in_both_orders():
    # use accepted, then pass, then use: F(use) = 1, 0, 1 and F(pass) = 0, 1, 0
    sequence = ["use", "pass", "use"]
    # the values written out (α = 0.1, p0 = 0.1):
    #   step 1: 0.9·0.1 + 0.1·1 = 0.19 (both orders)
    #   step 2: recent-first avg = (1/3)/(1/2+1/3) = 0.4 -> 0.211; oldest-first 0.6 -> 0.231
    #   step 3: avg = (1/2+1/4)/(1/2+1/3+1/4) = 9/13 in both orders (symmetric history)
    expected_use = {"recent-first": [0.19, 0.211, 0.9 * 0.211 + 0.9 / 13],
                    "oldest-first": [0.19, 0.231, 0.9 * 0.231 + 0.9 / 13]}
    for order in ("recent-first", "oldest-first"):
        learner = Eq2Learner(order=order)
        got_use, got_pass = [], []
        for task in sequence:
            p = learner.update("knife", PRIORS, task)
            got_use.append(p["use"])
            got_pass.append(p["pass"])
        assert got_use == pytest.approx(expected_use[order], abs=1e-12)
        assert got_use == pytest.approx([float(x) for x in eq2_by_hand([1, 0, 1], order)])
        assert got_pass == pytest.approx([float(x) for x in eq2_by_hand([0, 1, 0], order)])
        # grasp never accepted: its average stays 0, p decays by (1 - α) per step
        assert learner.probabilities("knife")["grasp"] == pytest.approx(0.1 * 0.9 ** 3)
        assert learner.history("knife", "use") == (1, 0, 1)
        assert learner.feedback_count("knife") == 3


def test_eq2_longer_random_sequence_matches_the_formula():
    rng = random.Random(7)
    for order in Eq2Learner.ORDERS:
        learner = Eq2Learner(alpha=0.3, initial=0.2, order=order)
        accepted = [rng.choice(list(PRIORS)) for _ in range(25)]
        for task in accepted:
            learner.update(("bottle", "mug"), PRIORS, task)
        for task in PRIORS:
            feedback = [1 if a == task else 0 for a in accepted]
            expected = eq2_by_hand(feedback, order, F(3, 10), F(2, 10))[-1]
            assert learner.probabilities(("bottle", "mug"))[task] == pytest.approx(float(expected))


def test_eq2_initial_prior_starts_from_the_class_prior():
    learner = Eq2Learner(initial="prior")
    p = learner.update("knife", PRIORS, "pass")
    assert p["use"] == pytest.approx(0.9 * 0.9)
    assert p["pass"] == pytest.approx(0.9 * 0.8 + 0.1)


def test_nothing_learned_is_an_empty_dict_and_groups_are_separate():
    learner = Eq2Learner()
    assert learner.probabilities("knife") == {}
    learner.update(("knife", "table"), {"use": 0.5, "place": 0.5}, "place")
    assert learner.probabilities("knife") == {}
    assert set(learner.probabilities("knife+table")) == {"use", "place"}
    assert learner.habits() == {(("knife", "table"), "use"): pytest.approx(0.09),
                                (("knife", "table"), "place"): pytest.approx(0.19)}
    assert learner.feedback_counts() == {("knife", "table"): 1}


def test_group_spellings():
    assert as_group("knife") == ("knife",)
    assert as_group("knife+table") == ("knife", "table") == as_group(["knife", "table"])
    assert group_key(("bottle", "mug")) == "bottle+mug"
    for bad in ("", (), ("a", ""), 3, ("a+b",)):
        with pytest.raises(IntentError):
            as_group(bad)


@pytest.mark.parametrize("name", sorted(LEARNERS))
def test_bad_updates_are_refused_and_change_nothing(name):
    learner = make_learner(name)
    learner.update("knife", PRIORS, "use")
    before = learner.to_dict()
    with pytest.raises(IntentError, match="not one of its tasks"):
        learner.update("knife", PRIORS, "pour")
    with pytest.raises(IntentError, match="prior of 'use'"):
        learner.update("knife", {"use": 1.5, "pass": 0.2}, "use")
    with pytest.raises(IntentError, match="non-empty"):
        learner.update("knife", {}, "use")
    assert learner.to_dict() == before


@pytest.mark.parametrize("name, options", [
    ("eq2", {"alpha": 1.5}), ("eq2", {"order": "sideways"}), ("eq2", {"initial": "uniform"}),
    ("dirichlet", {"decay": -0.1}), ("dirichlet", {"prior_strength": 0}),
    ("dirichlet-mix", {"decays": []}), ("dirichlet-mix", {"share": 2}),
    ("changepoint", {"hazard": 1.5}), ("changepoint", {"max_runs": 0}),
    ("changepoint", {"prior_strength": -1}), ("changepoint", {"max_runs": 2.5}),
    ("eq2", {"beta": 1}), ("bandit", {}),
])
def test_bad_learner_options_are_clear_errors(name, options):
    with pytest.raises(IntentError) as info:
        make_learner(name, **options)
    assert "\n" not in str(info.value)


@pytest.mark.parametrize("name, options", [
    ("eq2", {}), ("eq2", {"order": "oldest-first", "initial": "prior", "alpha": 0.4}),
    ("dirichlet", {"decay": 0.9, "prior_strength": 2.0}), ("dirichlet-mix", {}),
    ("changepoint", {}), ("changepoint", {"hazard": 0.2, "max_runs": 3}),
])
def test_serialisation_round_trip_through_json(name, options):
    rng = random.Random(3)
    learner = make_learner(name, **options)
    for _ in range(40):
        group = rng.choice(["knife", ("bottle", "mug")])
        learner.update(group, PRIORS, rng.choice(list(PRIORS)))
    d = json.loads(json.dumps(learner.to_dict()))
    again = Learner.from_dict(d)
    assert type(again) is type(learner) and again.options() == learner.options()
    assert again.habits() == learner.habits()
    # and it keeps learning identically
    learner.update("knife", PRIORS, "grasp")
    again.update("knife", PRIORS, "grasp")
    assert again.to_dict() == learner.to_dict()


def test_from_dict_names_the_bad_field():
    d = make_learner("eq2").to_dict()
    d["groups"] = {"knife": {"steps": 1, "tasks": {"use": {"history": "12", "p": 0.1}}}}
    with pytest.raises(IntentError, match=r"groups\.knife\.tasks\.use\.history"):
        Learner.from_dict(d)
    with pytest.raises(IntentError, match="unknown learner"):
        Learner.from_dict({"name": "magic"})
    d = make_learner("dirichlet-mix").to_dict()
    d["groups"] = {"knife": {"steps": 1, "tasks": {"use": {"history": "1", "counts": [1],
                                                          "mean": 1.0}}, "weights": [1.0]}}
    with pytest.raises(IntentError, match=r"groups\.knife"):
        Learner.from_dict(d)
    for runs in ([[1.5, {"use": 1}]], [[1.0, {"pour": 1}]], [[1.0, {"use": -1}]], []):
        d = make_learner("changepoint").to_dict()
        d["groups"] = {"knife": {"steps": 1, "tasks": {"use": {"history": "1", "mean": 1.0}},
                                 "runs": runs}}
        with pytest.raises(IntentError, match=r"groups\.knife"):
            Learner.from_dict(d)


def test_dirichlet_ranks_by_prior_then_by_counts():
    learner = DirichletLearner(decay=1.0, prior_strength=1.0)
    p = learner.update("knife", PRIORS, "grasp")
    # (count + s·π) / (N + s), π = prior / Σ prior = prior / 2.3
    assert p["grasp"] == pytest.approx((1 + 0.6 / 2.3) / 2)
    assert p["use"] == pytest.approx((0.9 / 2.3) / 2)
    assert sum(p.values()) == pytest.approx(1.0)
    for _ in range(3):
        learner.update("knife", PRIORS, "pass")
    p = learner.probabilities("knife")
    assert p["pass"] > p["grasp"] > p["use"]


def test_mixture_shifts_weight_to_fast_forgetting_after_a_change_of_habit():
    learner = DirichletMixtureLearner(decays=(1.0, 0.8))
    for _ in range(60):
        learner.update("mug", PRIORS, "use")
    slow, fast = learner.expert_weights("mug")
    for _ in range(6):
        learner.update("mug", PRIORS, "pass")
    slow2, fast2 = learner.expert_weights("mug")
    assert fast2 > fast and fast2 > slow2
    p = learner.probabilities("mug")
    assert p["pass"] > p["use"]  # after six answers the new habit leads
    eq2 = Eq2Learner()
    for task in ["use"] * 60 + ["pass"] * 6:
        eq2.update("mug", PRIORS, task)
    assert eq2.probabilities("mug")["pass"] < eq2.probabilities("mug")["use"]  # Eq. 2 lags


def test_changepoint_two_steps_by_hand():
    h = 0.1
    learner = ChangepointLearner(hazard=h, prior_strength=1.0)
    pi = {t: v / 2.3 for t, v in PRIORS.items()}
    p = learner.update("knife", PRIORS, "use")
    # one segment, {use: 1}: (c + s·π) / (N + s) with s = 1
    assert p == pytest.approx({t: ((t == "use") + pi[t]) / 2 for t in PRIORS})
    p = learner.update("knife", PRIORS, "grasp")
    # the segment grows with probability (1 − H)·P(grasp | {use: 1}) = (1 − H)·π_g / 2; a
    # new one starts at this step with probability H·π_g: weights 2H/(1 + H), (1 − H)/(1 + H)
    w_new, w_old = 2 * h / (1 + h), (1 - h) / (1 + h)
    (l1, w1), (l2, w2) = learner.segment_weights("knife")
    assert (l1, l2) == (1, 2) and (w1, w2) == pytest.approx((w_new, w_old))
    expected = {t: w_new * ((t == "grasp") + pi[t]) / 2
                + w_old * ((t == "grasp") + (t == "use") + pi[t]) / 3 for t in PRIORS}
    assert p == pytest.approx(expected)
    assert sum(p.values()) == pytest.approx(1.0)


def test_changepoint_follows_a_change_of_habit_and_keeps_a_stable_one():
    learner, counts = ChangepointLearner(), DirichletLearner(decay=1.0)
    for _ in range(60):
        for l in (learner, counts):
            l.update("mug", PRIORS, "use")
    for _ in range(6):
        for l in (learner, counts):
            l.update("mug", PRIORS, "pass")
    p = learner.probabilities("mug")
    assert p["pass"] > p["use"]                               # the new habit leads
    assert counts.probabilities("mug")["pass"] < counts.probabilities("mug")["use"]  # lags
    length, weight = max(learner.segment_weights("mug"), key=lambda lw: lw[1])
    assert length <= 7                                        # the segment began at the change
    # a stable habit: no forgetting, the learned p is the frequency of all its records
    rng = random.Random(5)
    stable = ChangepointLearner()
    seen = {t: 0 for t in PRIORS}
    for _ in range(300):
        task = rng.choices(list(PRIORS), weights=[0.6, 0.3, 0.1])[0]
        seen[task] += 1
        stable.update("knife", PRIORS, task)
    p = stable.probabilities("knife")
    assert all(abs(p[t] - seen[t] / 300) < 0.03 for t in PRIORS), (p, seen)
