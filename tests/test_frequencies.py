"""The user's frequencies (intent.frequencies), re-derived by brute force.

Changepoint detection over the whole answer stream has a closed form that needs no run-length
recursion: every set of change points (a change before answer i or not, prior H or 1 − H)
is a hypothesis whose likelihood is the product of each answer's Dirichlet predictive within
its segment. Summing over all 2^k sets gives the exact posterior, hence u_g and n̄_g; the
model's recursion must agree with it. Then the property the policy relies on: a change of
the user seen in the other groups' answers lowers n̄ of a group that has not shown it yet.
"""
import itertools
import math

import pytest

from intent.errors import IntentError
from intent.frequencies import UserFrequencies
from intent.habits import ChangepointLearner

A, B = ("knife",), ("mug",)
PRIORS = {A: {"use": 0.9, "pass": 0.6, "place": 0.5}, B: {"pourOut": 0.6, "place": 0.5}}


def normalised(priors):
    total = sum(priors.values())
    return {t: p / total for t, p in priors.items()}


def brute_force(answers, hazard, s, priors_of=PRIORS):
    """{group: u_g}, {group: n̄_g} by enumerating every set of change points (``priors_of``:
    each group's class priors)."""
    weights, predictive, current = 0.0, {}, {}
    for changes in itertools.product((0, 1), repeat=len(answers)):
        w, segment = 1.0, {}
        for (group, task), change in zip(answers, changes):
            w *= hazard if change else 1 - hazard
            if change:
                segment = {}
            pi = normalised(priors_of[group])
            counts = segment.setdefault(group, {})
            n = sum(counts.values())
            w *= (counts.get(task, 0) + s * pi[task]) / (n + s)
            counts[task] = counts.get(task, 0) + 1
        weights += w
        for group, priors in priors_of.items():
            pi = normalised(priors)
            counts = segment.get(group, {})
            n = sum(counts.values())
            u = predictive.setdefault(group, dict.fromkeys(pi, 0.0))
            for t in pi:
                u[t] += w * (counts.get(t, 0) + s * pi[t]) / (n + s)
            current[group] = current.get(group, 0.0) + w * n
    return ({g: {t: x / weights for t, x in u.items()} for g, u in predictive.items()},
            {g: n / weights for g, n in current.items()})


STREAM = [(A, "use"), (B, "pourOut"), (A, "use"), (A, "pass"), (B, "place"), (B, "place"),
          (A, "place"), (B, "place"), (A, "place"), (A, "place")]


@pytest.mark.parametrize("hazard,s", [(0.05, 2.0), (0.3, 10.0), (0.001, 10.0)])
def test_the_recursion_is_the_exact_posterior(hazard, s):
    model = UserFrequencies(hazard=hazard, prior_strength=s)
    for group, task in STREAM:
        model.update(group, PRIORS[group], task)
    u, current = brute_force(STREAM, hazard, s)
    for group in PRIORS:
        assert model.frequencies(group) == pytest.approx(u[group], abs=1e-7)
        assert model.current(group) == pytest.approx(current[group], abs=1e-6)
        assert sum(model.frequencies(group).values()) == pytest.approx(1.0)
    assert model.answers == len(STREAM)
    assert sum(w for _, w in model.change_weights()) == pytest.approx(1.0)


def test_with_no_answer_the_rule_base_orders():
    model = UserFrequencies()
    assert model.frequencies(A) == {}                     # tasks unknown: nothing to say
    assert model.frequencies(A, PRIORS[A]) == pytest.approx(normalised(PRIORS[A]))
    assert model.current(A) == 0.0


def test_a_change_seen_in_the_other_groups_lowers_the_current_evidence():
    """40 answers of a stable user in both groups, then the mug's answers change: the
    knife's n̄ falls although the knife has not been answered since, and a per-group
    learner of the knife cannot see it."""
    model, knife = UserFrequencies(), ChangepointLearner()
    for k in range(40):
        group, task = (A, "use") if k % 2 else (B, "pourOut")
        model.update(group, PRIORS[group], task)
        if group == A:
            knife.update(A, PRIORS[A], task)
    stable, habit = model.current(A), knife.probabilities(A)
    assert stable == pytest.approx(20, abs=0.5)
    for _ in range(8):
        model.update(B, PRIORS[B], "place")
    assert model.current(A) < 0.5 * stable
    assert model.frequencies(A)["use"] < 0.8 * knife.probabilities(A)["use"]
    assert knife.probabilities(A) == habit
    # the mug's own frequencies follow its new habit
    assert model.frequencies(B)["place"] > 0.5


def test_from_history_replays_a_profile_history():
    records = [{"step": k + 1, "group": "+".join(g), "task": t, "priors": PRIORS[g]}
               for k, (g, t) in enumerate(STREAM)]
    replayed = UserFrequencies.from_history(records)
    live = UserFrequencies()
    for group, task in STREAM:
        live.update(group, PRIORS[group], task)
    for group in PRIORS:
        assert replayed.frequencies(group) == live.frequencies(group)
        assert replayed.current(group) == live.current(group)


def test_the_hypotheses_are_bounded():
    model = UserFrequencies(hazard=0.2, max_runs=5)
    for group, task in STREAM * 3:
        model.update(group, PRIORS[group], task)
    assert len(model.change_weights()) <= 5
    assert sum(model.frequencies(A).values()) == pytest.approx(1.0)


@pytest.mark.parametrize("options,message", [
    ({"hazard": 1.5}, "frequencies hazard must be in [0, 1], got 1.5"),
    ({"prior_strength": 0}, "frequencies prior_strength must be > 0, got 0"),
    ({"prior_strength": math.inf}, "frequencies prior_strength must be > 0, got inf"),
    ({"max_runs": 0}, "frequencies max_runs must be a count >= 1, got 0"),
])
def test_bad_settings_are_refused(options, message):
    with pytest.raises(IntentError, match=message.replace("[", r"\[").replace("]", r"\]")):
        UserFrequencies(**options)


def test_bad_answers_are_refused_and_change_nothing():
    model = UserFrequencies()
    model.update(A, PRIORS[A], "use")
    before = (model.frequencies(A), model.current(A), model.answers)
    with pytest.raises(IntentError, match="accepted task 'cut' is not one of its tasks"):
        model.update(A, PRIORS[A], "cut")
    with pytest.raises(IntentError, match="prior of 'use' must be in \\[0, 1\\], got 1.5"):
        model.update(A, {"use": 1.5}, "use")
    with pytest.raises(IntentError, match="object group must be"):
        model.update("", PRIORS[A], "use")
    assert (model.frequencies(A), model.current(A), model.answers) == before
